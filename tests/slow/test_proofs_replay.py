"""Every counterexample is replayed by the spec: those recorded in proofs/manifest.json,
those the quick checks find afresh, and the minimal witnesses of docs/ERRATA.md.
Mutants show that the checks can fail."""

from __future__ import annotations

import json
from fractions import Fraction
from importlib import resources

import pytest
import z3
from blank_traffic.proofs import dynamics, lifetimes
from blank_traffic.proofs import encode as enc
from blank_traffic.proofs.checks import BY_ID
from blank_traffic.proofs.replay import REPLAYS, replay
from blank_traffic.proofs.verdicts import BOUNDED, PROVED, REFUTED, UNKNOWN, Budget, search

from blank_traffic import spec

MANIFEST = [
    dict(e, id=e["check"])
    for e in json.loads(
        resources.files("blank_traffic.proofs").joinpath("manifest.json").read_text()
    )["entries"]
    if e["engine"] == "symbolic"
]
REFUTED_IN_MANIFEST = [e for e in MANIFEST if e["verdict"] == REFUTED]
QUICK_REFUTED = [
    "signed-adm-preservation:literal",
    "signed-collision:literal",
    "vel-lim",
    "thm-2.1",
    "thm-2.1:a<1",
    "thm-2.1:a<1/2",
    "thm-2.1-shifted-cond:a<1/2",
    "thm-4.1-count",
]


@pytest.mark.parametrize("entry", REFUTED_IN_MANIFEST, ids=lambda e: e["id"])
def test_recorded_counterexamples_replay(entry: dict) -> None:
    assert entry["counterexample"] is not None
    assert replay(entry["id"], entry["counterexample"])


@pytest.mark.parametrize("check_id", QUICK_REFUTED)
def test_fresh_counterexamples_replay(check_id: str) -> None:
    outcome = BY_ID[check_id].run(Budget(60))
    assert outcome.verdict == REFUTED
    assert outcome.counterexample is not None
    assert replay(check_id, outcome.counterexample)


def test_every_refuted_check_has_a_replay() -> None:
    assert {e["id"] for e in REFUTED_IN_MANIFEST} <= set(REPLAYS)
    assert set(QUICK_REFUTED) <= {e["id"] for e in REFUTED_IN_MANIFEST}


# --- the minimal witnesses of docs/ERRATA.md --------------------------------------------------

THEOREM_2_1_WITNESSES = [
    # (config, a, jam, life-time, what basin_by_theorem gives)
    ("0 . 0", "1", (2, 2), 1, None),  # a = 1: (eq:life-cond), i = 2, is impossible, BA = tail
    ("0 . a", "1/2", (2, 2), 1, -1),  # 1/2 <= a < 1: (eq:life-cond) rejects k = 2
    ("2/3 . 2/3", "1/3", (2, 2), 1, -2),  # a < 1/2: (eq:life-cond) rejects k = 2
    ("0 . 0", "1/3", (2, 2), 3, -4),  # a < 1/2: (eq:life-time-h) fails at every k near m
]


@pytest.mark.parametrize("config, a, jam, life, k", THEOREM_2_1_WITNESSES)
def test_theorem_2_1_witnesses(config: str, a: str, jam: tuple, life: int, k: int | None) -> None:
    x = spec.parse(config, a)
    n, m = jam
    assert spec.lifetime(x, n, m, a) == life
    assert spec.basin_by_theorem(x, n, m, a) == k
    cx = {"config": config, "a": a, "v": "1", "boundary": "line", "jam": [n, m]}
    assert replay("thm-2.1", cx)
    assert not replay("thm-2.1-corrected", cx)
    assert spec.lifetime_by_theorem(x, n, m, a, "corrected") == life


def test_signed_literal_witnesses() -> None:
    """Floor makes (0, 0), (1, -1/2) collide; (e:adm-cor2) as printed speeds a particle of
    Fig. 2's first row up to 2 > v."""
    pair = {"config": [[0, "0"], [1, "-1/2"]], "a": "1/2", "v": "1", "boundary": "line"}
    assert replay("signed-collision:literal", pair)
    assert not replay("signed-collision:figure", pair)
    row = spec.parse_signed("1 . . . . . -1 . 1 . 0 0 0 . 0 0", "1/2")
    after = spec.signed_step(row, "1/2", 1, "literal")
    assert max(x for _, x in after) == 2
    cx = {"config": [[i, str(x)] for i, x in row], "a": "1/2", "v": "1", "boundary": "line"}
    assert replay("signed-adm-preservation:literal", cx)
    assert not replay("signed-adm-preservation:figure", cx)


def test_signed_rule_variants() -> None:
    """docs/ERRATA.md, E4: truncation and the minus sign of (e:adm-cor2) are both needed."""
    no_minus = spec.Rules(truncate=True, correct_always=True, negate_cor2=False)
    after = spec.signed_step(((0, 1), (6, -1)), "1/2", 1, no_minus)
    assert after == ((1, 1), (5, 2))
    assert not spec.signed_admissible(after, 1)


def test_signed_mass_constant_two_is_attained() -> None:
    x = ((-1, Fraction(-1)), (0, Fraction(1)))
    after = spec.signed_step(x, 1, 1, "figure")
    inside = [sum(1 for i, _ in c if -1 <= i <= 0) for c in (x, after)]
    assert inside == [2, 0]


def test_num_part_needs_a_jam_leader() -> None:
    x = spec.parse("1", "1/2")
    assert spec.n_particles(x, 0, 0) == 1 and spec.weight(x, 0, 0, "1/2") == 0


def test_vel_lim_witness_v2() -> None:
    """0 . . . . 2 with a = 1, v = 2: the gap grows from 5 to 8 > 5 + w v = 7."""
    cx = {"config": "0 . . . . 2", "a": "1", "v": "2", "boundary": "line", "steps": 3}
    assert replay("vel-lim", cx)
    assert spec.travel(spec.parse("0 . . . . 2", 1), 1, 2, 3, "line") == (3, 6)


def test_theorem_4_1_count_witness() -> None:
    x = spec.parse(". 0", "1/2")
    assert spec.basin_by_theorem(x, 1, 1, "1/2") == 0
    assert spec.lifetime(x, 1, 1, "1/2") == spec.weight(x, 0, 1, "1/2") == 2
    # N = 2 sites, M = 1 particle, w = 2: w M + M = 3
    cx = {"config": ". 0", "a": "1/2", "v": "1", "boundary": "line", "jam": [1, 1]}
    assert replay("thm-4.1-count", cx)


# --- the checks can fail -----------------------------------------------------------------------


def test_a_mutant_of_A_is_refuted() -> None:
    """With the room i_+ - i in place of i_+ - i - 1, T no longer preserves (e:adm-pos)."""

    def mutant(window: enc.Window, a: z3.ArithRef, v: int) -> enc.Window:
        moved = list(zip(enc.sigma_sites(window, v), [x for _, x in window], strict=True))
        out = []
        for k, (i, x) in enumerate(moved):
            room = z3.ToReal(moved[k + 1][0] - i) if k + 1 < len(moved) else enc.real(v)
            out.append((i, enc.zmin(x + a, room, enc.real(v))))
        return out

    def query(size: int) -> list[z3.BoolRef]:
        win, a = enc.fresh_window(size), z3.Real("a")
        return [a > 0, enc.adm_pos(win, 1), z3.Not(enc.adm_pos(mutant(win, a, 1), 1))]

    assert search(Budget(30), [2], query, lambda c, m: {}, PROVED).verdict == REFUTED


def test_replays_of_the_proved_claims_reject_good_inputs() -> None:
    """A proved check has nothing to replay; its replay says no on admissible inputs."""
    for config in ["0 1 . . 1 .", "1 . a 0 . 1", "0 0 0 a"]:
        cx = {"config": config, "a": "1/2", "v": "1", "boundary": "line"}
        assert not replay("adm-preservation", cx)
        assert not replay("order-and-collision", cx)


def test_figure_without_the_minus_sign_is_refuted() -> None:
    variant = spec.Rules(truncate=True, correct_always=True, negate_cor2=False)
    outcome = dynamics.signed_adm_preservation(variant)(Budget(30))  # type: ignore[arg-type]
    assert outcome.verdict == REFUTED
    assert outcome.counterexample is not None
    x = tuple((i, Fraction(s)) for i, s in outcome.counterexample["config"])
    a, v = outcome.counterexample["a"], outcome.counterexample["v"]
    assert not spec.signed_admissible(spec.signed_step(x, a, v, variant), v)


def test_a_false_lifetime_claim_is_refuted() -> None:
    """The corrected check with the paper's basin is the paper's check: it fails."""
    assert lifetimes.theorem_2_1({2: 3})(Budget(30)).verdict == REFUTED
    assert lifetimes.theorem_2_1({2: 3}, claim="corrected")(Budget(60)).verdict == BOUNDED


def test_out_of_time_is_unknown() -> None:
    assert BY_ID["thm-2.1-corrected"].run(Budget(0.001)).verdict == UNKNOWN


def test_signed_mass_witness_is_replayed_by_the_spec() -> None:
    """The "2 attained" part of mass-conservation:signed: the spec replays z3's witness."""
    from blank_traffic.proofs.checks import signed_mass_change_exceeds_one

    found = dynamics.signed_mass_conservation("figure", 1, 2)(Budget(60))
    assert found.verdict == REFUTED
    assert signed_mass_change_exceeds_one(found.counterexample)
    still = {"config": [[0, "0"], [3, "1"]], "a": "1", "v": "1", "segment": [0, 3]}
    assert not signed_mass_change_exceeds_one(still)
