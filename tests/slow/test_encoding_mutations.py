"""Mutated encodings must fail the formal checks (issue 10, section 3; docs/RELIABILITY.md).

For every check that proofs/manifest.json records as ``proved`` or ``verified-bounded``, one
operator of the rule it encodes is flipped (an AST edit of the encoding function's own
source, compiled in that function's module, patched in where the check looks it up), and
the check is run again: it must no longer prove.  A check that still proves a wrong rule
checks nothing, so the rows where a flip is harmless are asserted too (``SURVIVES``) and
explained in docs/RELIABILITY.md; they are mutations the claim does not depend on.

The slow checks run with smaller bounds than the registry's (the same check function,
fewer sites or steps); each row first runs the unmutated check at those bounds and
requires it to prove, so a refutation can only come from the mutation.
"""

from __future__ import annotations

import ast
import inspect
import tempfile
import textwrap
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

pytest.importorskip("z3")
pytest.importorskip("sympy")

from blank_traffic.paper.claims import GRID_A  # noqa: E402
from blank_traffic.proofs import algebra, automata, dynamics, lifetimes  # noqa: E402
from blank_traffic.proofs import certificate as cert  # noqa: E402
from blank_traffic.proofs import encode as enc  # noqa: E402
from blank_traffic.proofs.checks import BY_ID  # noqa: E402
from blank_traffic.proofs.verdicts import (  # noqa: E402
    BOUNDED,
    PROVED,
    REFUTED,
    UNKNOWN,
    Budget,
    Outcome,
    search,
)

FAILS = {REFUTED, UNKNOWN}  # not proved: what a mutated rule must give
SURVIVES = "survives"  # still proves: asserted, and explained in docs/RELIABILITY.md
CONTROL_BUDGET = 120.0
MUTANT_BUDGET = 60.0


def flip(func: Callable[..., Any], op: type[ast.AST], index: int, new: type[ast.AST]):
    """``func`` with the ``index``-th (post-order) ``op`` of its source replaced by ``new``:
    a binary operator (ast.Sub, ast.Add) or a comparison (ast.Lt, ast.GtE, ...)."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    seen = 0

    class Flip(ast.NodeTransformer):
        def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
            nonlocal seen
            self.generic_visit(node)
            if isinstance(node.op, op):
                if seen == index:
                    node.op = new()  # type: ignore[assignment]
                seen += 1
            return node

        def visit_Compare(self, node: ast.Compare) -> ast.AST:
            nonlocal seen
            self.generic_visit(node)
            for k, each in enumerate(node.ops):
                if isinstance(each, op):
                    if seen == index:
                        node.ops[k] = new()  # type: ignore[call-overload]
                    seen += 1
            return node

    Flip().visit(tree)
    assert seen > index, f"{func.__name__} has only {seen} {op.__name__}"
    namespace: dict[str, Any] = {}
    code = compile(tree, inspect.getsourcefile(func) or "<mutant>", "exec")
    exec(code, func.__globals__, namespace)  # noqa: S102 - the project's own source, edited
    return namespace[func.__name__]


@dataclass(frozen=True)
class Mutation:
    module: ModuleType  # where the check looks the function up
    name: str
    op: type[ast.AST]
    index: int
    new: type[ast.AST]
    what: str  # the rule as mutated, for the table

    def apply(self, monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(
            self.module,
            self.name,
            flip(getattr(self.module, self.name), self.op, self.index, self.new),
        )


def signed_adm_small(budget: Budget) -> Outcome:
    """signed-adm-preservation:figure on windows of 1-3 particles (the registry: 1-4)."""
    return search(
        budget,
        dynamics.signed_cases(3),
        dynamics.signed_query("figure", "adm"),
        dynamics.signed_witness,
        PROVED,
    )


def grid(check_id: str) -> Callable[[Budget], Outcome]:
    """An every-length check run with its certificates written to a fresh directory, so
    that a mutated rule builds (and is judged by) its own certificate and never touches the
    committed ones."""

    def run(budget: Budget) -> Outcome:
        committed = automata.CERTIFICATES
        with tempfile.TemporaryDirectory(prefix="bt-cert-") as fresh:
            automata.CERTIFICATES = Path(fresh)
            try:
                return BY_ID[check_id].run(budget)
            finally:
                automata.CERTIFICATES = committed

    return run


GRID = [
    f"{claim}:grid-a={a}" for a in GRID_A for claim in ("ba-weight:corrected", "thm-2.1-corrected")
]

#: check id -> (how it is run here, the verdict the unmutated check gives at that bound).
RUNS: dict[str, tuple[Callable[[Budget], Outcome], str, str]] = {
    "adm-preservation": (BY_ID["adm-preservation"].run, PROVED, "registry bound"),
    "order-and-collision": (BY_ID["order-and-collision"].run, PROVED, "registry bound"),
    "signed-adm-preservation:figure": (signed_adm_small, PROVED, "windows of 1-3 particles"),
    "signed-collision:figure": (BY_ID["signed-collision:figure"].run, PROVED, "registry bound"),
    "mass-conservation": (BY_ID["mass-conservation"].run, PROVED, "registry bound"),
    "mass-conservation:sharp": (BY_ID["mass-conservation:sharp"].run, PROVED, "registry bound"),
    "mass-conservation:signed": (BY_ID["mass-conservation:signed"].run, BOUNDED, "registry bound"),
    "vel-lim:v=1": (
        dynamics.vel_lim((1,), corrected=False, sizes=2, steps=3, w_max=2),
        BOUNDED,
        "2 particles, t <= 3, ceil(1/a) <= 2",
    ),
    "vel-lim-corrected": (
        dynamics.vel_lim((1, 2), corrected=True, sizes=2, steps=3, w_max=2),
        BOUNDED,
        "2 particles, t <= 3, v in {1, 2}, ceil(v/a) <= 2",
    ),
    "thm-2.1-corrected": (
        lifetimes.theorem_2_1({1: 3, 2: 3}, claim="corrected", nice=False),
        BOUNDED,
        "windows <= 3 sites, ceil(1/a) in 1..2",
    ),
    "thm-2.1-shifted-cond": (
        lifetimes.theorem_2_1({1: 3, 2: 3}, claim="shifted", nice=False),
        BOUNDED,
        "windows <= 3 sites, ceil(1/a) in 1..2",
    ),
    "num-part": (lambda budget: algebra.num_part(budget), PROVED, "registry (symbolic)"),
    "fd-branches": (BY_ID["fd-branches"].run, PROVED, "registry (symbolic)"),
    **{c: (grid(c), PROVED, "every length (automaton)") for c in GRID},
}

ROOM = Mutation(enc, "accelerate_window", ast.Sub, 1, ast.Add, "A: room i_+ - i - 1 -> i_+ - i + 1")
PLUS_A = Mutation(enc, "accelerate_window", ast.Add, 1, ast.Sub, "A: x_i + a -> x_i - a")
SIGMA = Mutation(enc, "sigma_sites", ast.Add, 0, ast.Sub, "sigma: i + [x_i] -> i - [x_i]")
FLOOR_GE = Mutation(
    enc, "floor_bounded", ast.GtE, 0, ast.LtE, "[z]: #{j : z >= j} -> #{j : z <= j}"
)
FLOOR_SUB = Mutation(
    enc, "floor_bounded", ast.Sub, 0, ast.Add, "[z]: count(up) - count(down) -> + count(down)"
)
COR1 = Mutation(
    enc, "correct_forward", ast.Sub, 1, ast.Add, "(e:adm-cor1): i_+ - i - 1 -> i_+ - i + 1"
)
COR2 = Mutation(
    enc, "correct_backward", ast.Sub, 1, ast.Add, "(e:adm-cor2): room i - i_- - 1 -> + 1"
)
SIGNED_SITE = Mutation(
    enc, "signed_step_window", ast.Add, 0, ast.Sub, "(e:dyn-adm1): i + [x_i] -> i - [x_i]"
)
TRUNC_GE = Mutation(enc, "trunc_bounded", ast.GtE, 0, ast.LtE, "trunc: #{j : z >= j} -> z <= j")
LATE = Mutation(lifetimes, "corrected_basin_weight", ast.Gt, 0, ast.GtE, "late arrival: > -> >=")
LEAD = Mutation(lifetimes, "lifetime_terms", ast.Sub, 0, ast.Add, "J(t): lead - 1 -> lead + 1")
CEIL_W = Mutation(lifetimes, "ceil_weight", ast.LtE, 0, ast.Lt, "w(z): 1 - z <= j a -> <")
COND = Mutation(
    lifetimes, "theorem_basin_weight", ast.Sub, 0, ast.Add, "(eq:life-cond): 1 - i a -> 1 + i a"
)
LIFE_H = Mutation(
    lifetimes, "theorem_basin_weight", ast.Eq, 0, ast.NotEq, "(eq:life-time-h): == -> !="
)
NUM_X = Mutation(algebra, "num_part", ast.Lt, 0, ast.LtE, "premise x_m < 1 -> x_m <= 1")
NUM_C = Mutation(algebra, "num_part", ast.Add, 0, ast.Sub, "W = w N + c -> w N - c")
FD_LOWER = Mutation(
    algebra, "fd_expressions", ast.Sub, 0, ast.Add, "(e:00) lower: 1/rho - 1 -> 1/rho + 1"
)
CERT_LATE = Mutation(cert, "late", ast.Gt, 0, ast.GtE, "late arrival: R + w > 0 -> >= 0")
FD_G1 = Mutation(algebra, "fd_expressions", ast.Add, 1, ast.Sub, "gamma_1: 1 + w v -> 1 - w v")

#: (check id, mutation, expected): FAILS (refuted or unknown) or SURVIVES.
TABLE: list[tuple[str, Mutation, str]] = [
    ("adm-preservation", ROOM, REFUTED),
    ("adm-preservation", FLOOR_GE, REFUTED),
    ("adm-preservation", FLOOR_SUB, SURVIVES),
    ("order-and-collision", SIGMA, REFUTED),
    ("order-and-collision", FLOOR_GE, REFUTED),
    ("order-and-collision", ROOM, SURVIVES),
    ("signed-adm-preservation:figure", COR1, REFUTED),
    ("signed-adm-preservation:figure", COR2, REFUTED),
    ("signed-adm-preservation:figure", SIGNED_SITE, REFUTED),
    ("signed-collision:figure", SIGNED_SITE, REFUTED),
    ("signed-collision:figure", TRUNC_GE, REFUTED),
    ("signed-collision:figure", COR2, SURVIVES),
    ("mass-conservation", SIGMA, REFUTED),
    ("mass-conservation", FLOOR_GE, REFUTED),
    ("mass-conservation", PLUS_A, SURVIVES),
    ("mass-conservation:sharp", FLOOR_GE, REFUTED),
    ("mass-conservation:sharp", SIGMA, REFUTED),
    ("mass-conservation:signed", SIGNED_SITE, UNKNOWN),
    ("mass-conservation:signed", TRUNC_GE, UNKNOWN),
    ("mass-conservation:signed", COR1, SURVIVES),
    ("vel-lim:v=1", SIGMA, REFUTED),
    ("vel-lim:v=1", PLUS_A, REFUTED),
    ("vel-lim:v=1", ROOM, SURVIVES),
    ("vel-lim-corrected", PLUS_A, REFUTED),
    ("vel-lim-corrected", SIGMA, REFUTED),
    ("vel-lim-corrected", ROOM, SURVIVES),
    ("thm-2.1-corrected", LATE, REFUTED),
    ("thm-2.1-corrected", LEAD, REFUTED),
    ("thm-2.1-corrected", CEIL_W, REFUTED),
    ("thm-2.1-shifted-cond", COND, REFUTED),
    ("thm-2.1-shifted-cond", LIFE_H, REFUTED),
    ("thm-2.1-shifted-cond", CEIL_W, REFUTED),
    ("num-part", NUM_X, UNKNOWN),
    ("num-part", NUM_C, UNKNOWN),
    ("fd-branches", FD_LOWER, UNKNOWN),
    ("fd-branches", FD_G1, UNKNOWN),
    *[(c, CERT_LATE, UNKNOWN) for c in GRID],
]

_controls: dict[str, str] = {}


def control(check: str) -> str:
    """The unmutated check's verdict at the bound used here (run once per check)."""
    if check not in _controls:
        _controls[check] = RUNS[check][0](Budget(CONTROL_BUDGET)).verdict
    return _controls[check]


def test_every_proved_or_bounded_check_has_a_failing_mutation() -> None:
    import json
    from pathlib import Path

    manifest = json.loads((Path(enc.__file__).parent / "manifest.json").read_text())
    holding = {
        e["check"]
        for e in manifest["entries"]
        if e["engine"] == "symbolic" and e["verdict"] in (PROVED, BOUNDED)
    }
    assert holding, "the manifest records no proved or bounded check"
    killed = {check for check, _, expected in TABLE if expected != SURVIVES}
    assert holding - set(RUNS) == set(), "a proved/bounded check without encoding mutations"
    assert holding - killed == set(), "a proved/bounded check that no mutation makes fail"


@pytest.mark.parametrize(
    ("check", "mutation", "expected"),
    TABLE,
    ids=[f"{c}|{m.name}:{m.what}" for c, m, _ in TABLE],
)
def test_a_mutated_encoding_fails_the_check(
    check: str, mutation: Mutation, expected: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    run, holds, _ = RUNS[check]
    assert control(check) == holds, f"{check} unmutated at the test bound: {control(check)}"
    mutation.apply(monkeypatch)
    verdict = run(Budget(MUTANT_BUDGET)).verdict
    if expected == SURVIVES:
        assert verdict == holds, f"{mutation.what} now fails {check}: update the table"
    else:
        assert verdict == expected, f"{check} with {mutation.what}: {verdict}"
