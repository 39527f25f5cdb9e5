"""Verdicts of formal checks (docs/DESIGN.md): the record of one check, and z3 queries run under
a time budget.  A timeout or a solver that gives up is ``unknown``, never a success."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import z3

PROVED = "proved"
BOUNDED = "verified-bounded"
REFUTED = "refuted"
UNKNOWN = "unknown"
VERDICTS = (PROVED, BOUNDED, REFUTED, UNKNOWN)

Counterexample = dict[str, Any]


@dataclass(frozen=True)
class Outcome:
    """What a check found: its verdict and, when refuted, a counterexample for the spec."""

    verdict: str
    counterexample: Counterexample | None = None


@dataclass(frozen=True)
class Check:
    """One claim of the paper: ``run(budget)`` decides it within ``budget`` seconds."""

    id: str
    label: str
    domain: str
    bound: str
    run: Callable[[Budget], Outcome] = field(repr=False)


class Budget:
    """The seconds left for one check; every z3 query gets at most what remains."""

    def __init__(self, seconds: float) -> None:
        self.deadline = time.monotonic() + seconds

    def remaining_ms(self) -> int:
        return max(1, int((self.deadline - time.monotonic()) * 1000))

    def expired(self) -> bool:
        return time.monotonic() >= self.deadline


def solve(
    budget: Budget, facts: Iterable[z3.BoolRef]
) -> tuple[z3.CheckSatResult, z3.ModelRef | None]:
    """Check ``facts`` for satisfiability: (sat, model), (unsat, None) or (unknown, None)."""
    if budget.expired():
        return z3.unknown, None
    solver = z3.Solver()
    solver.set(timeout=budget.remaining_ms())
    solver.add(*facts)
    result = solver.check()
    return result, solver.model() if result == z3.sat else None


def search(
    budget: Budget,
    cases: Iterable[Any],
    query: Callable[[Any], list[z3.BoolRef]],
    witness: Callable[[Any, z3.ModelRef], Counterexample],
    holds: str,
) -> Outcome:
    """Refute the claim with the first case (in order) whose ``query`` (premises and the
    negated claim) is satisfiable; ``holds`` if every case is unsat; else ``unknown``."""
    unknown = False
    for case in cases:
        if budget.expired():
            return Outcome(UNKNOWN)
        result, model = solve(budget, query(case))
        if result == z3.sat and model is not None:
            return Outcome(REFUTED, witness(case, model))
        if result != z3.unsat:
            unknown = True
    return Outcome(UNKNOWN if unknown else holds)
