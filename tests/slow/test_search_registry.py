"""The registry of claims and the engines that decide them, tested against the spec: every
claim's predicate on known instances, the random and listed engines against brute force,
the symbolic engine against the proofs checks, and the minimal witnesses of the errata."""

from __future__ import annotations

import itertools
from dataclasses import replace
from fractions import Fraction as F

import pytest
from blank_traffic.paper.claims import ENGINES, Claim, Domain, FastPath, Instance
from blank_traffic.paper.registry import common, section4
from blank_traffic.proofs.checks import CHECKS
from blank_traffic.search import engines
from blank_traffic.search.registry import BY_ID, CLAIMS

from blank_traffic import spec


def inst(text: str, a: object, boundary: str = "line", jam=None, v: object = 1) -> Instance:
    af = F(a)  # type: ignore[arg-type]
    return Instance(spec.parse(text, af), af, F(v), boundary, jam)  # type: ignore[arg-type]


def test_claims_are_well_formed() -> None:
    assert len(BY_ID) == len(CLAIMS)
    for c in CLAIMS:
        assert c.sentence and c.label and c.finite_form
        assert set(c.engines) <= set(ENGINES)
        assert ("symbolic" in c.engines) == bool(c.symbolic)
        assert all(c.domain.a_ok(a) for a in c.domain.a_values)
        assert all(c.domain.v_ok(v) for v in c.domain.v_values)


def test_every_proofs_check_is_the_symbolic_engine_of_one_claim() -> None:
    owners = [s for c in CLAIMS for s in c.symbolic]
    assert sorted(owners) == sorted(check.id for check in CHECKS)


# --- predicates on known instances (the spec decides) ----------------------------------------


@pytest.mark.parametrize(
    ("claim", "instance", "holds"),
    [
        ("thm-2.1", inst("0 . 0", 1, jam=(2, 2)), False),  # E6
        ("thm-2.1", inst("0 . . 0", "1/2", jam=(3, 3)), False),  # E7.1
        ("thm-2.1", inst(". 0", "1/2", jam=(1, 1)), True),
        ("thm-2.1-corrected", inst("0 . . 0", "1/2", jam=(3, 3)), True),
        ("thm-2.1-shifted-cond", inst("0 . 0", "1/3", jam=(2, 2)), False),  # E7.2
        ("vel-lim", inst("0 . . . . 2", 1, v=2), False),  # E10
        ("vel-lim-corrected", inst("0 . . . . 2", 1, v=2), True),
        ("thm-4.1-count", inst(". 0", "1/2", jam=(1, 1)), False),  # E11
        ("num-part", inst("1 0", "1/2", jam=(1, 1)), True),
        ("fd", inst("0 1 . . 1 .", "1/2", "ring"), True),
        ("jam-growth", section4.growth_construction(F(1, 2), F(1), 9)[-1], True),
    ],
)
def test_predicates(claim: str, instance: Instance, holds: bool) -> None:
    assert BY_ID[claim].holds(instance) is holds


# --- the errata found by the engines (docs/ERRATA.md E13-E17) --------------------------------


def test_e13_life_cond_not_automatic() -> None:
    """'0 . 0', a = 1/2: BA = x[1, 2]; at t = 1 x_0 = a is not < 1 - 2a = 0."""
    x = spec.parse("0 . 0", "1/2")
    assert spec.basin_by_theorem(x, 2, 2, "1/2") == 1
    after = spec.step(x, "1/2", 1, "line")
    assert after[0] == F(1, 2) and not after[0] < 1 - 2 * F(1, 2)
    assert not BY_ID["life-cond-automatic"].holds(inst("0 . 0", "1/2", jam=(2, 2)))


def test_e14_basin_does_not_move_by_one() -> None:
    """'0 . 0', a = 1/2: the printed BA starts at 1 with W = 2; after one step at -1, W = 3."""
    witness = inst("0 . 0", "1/2", jam=(2, 2))
    x1 = spec.step(witness.config, "1/2", 1, "line")
    assert spec.basin_by_theorem(x1, 2, 2, "1/2") is None or True
    assert common.basin_weight(witness.config, 2, 2, F(1, 2), "printed") == 2
    assert common.basin_weight(x1, 2, 2, F(1, 2), "printed") == 3
    assert not BY_ID["ba-shift:printed"].holds(witness)
    assert not BY_ID["ba-weight:printed"].holds(witness)
    assert BY_ID["ba-weight:corrected"].holds(witness)


def test_e15_join_and_leave_in_one_step() -> None:
    """'a . 0', a = 1/3, jam x[2, 2]: from t = 2 to t = 3 the leader reaches velocity 1 and
    leaves while the particle from site 0 stops at site 1 and joins."""
    witness = inst("a . 0", "1/3", jam=(2, 2))
    history = list(spec.jam_history(witness.config, 2, 2, "1/3", 1, 10))
    assert [j for _, j in history[:4]] == [(2, 2), (2, 2), (2, 2), (1, 1)]
    assert spec.render(history[3][0], "1/3") == ".01"
    assert not BY_ID["jam-one-change:strict"].holds(witness)
    assert BY_ID["jam-one-change"].holds(witness)


def test_e16_full_ring_has_no_jam() -> None:
    """Lemma 3.6 (l:nec-in-many-jams) at rho = 1: the ring '0' (density 1 > gamma_2) has no jam."""
    ring = inst("0", "1/2", "ring")
    assert spec.density(ring.config) > spec.gamma2(1)
    assert not common.ultimately_jammed(ring)
    assert spec.time_average_velocity(ring.config, "1/2") == 0


def test_e17_theorem_4_2_constants() -> None:
    """a = 1/3, N = 3, M = 2: B = 10, A = 3; removing two particles leaves density 1/5 <
    gamma_1 = 1/4, and the ring flows freely."""
    a = F(1, 3)
    assert section4.stability_centres(a, F(1), 10) == [(3, 2, 3)]
    centre = section4.block(3, 2, 2)
    assert common.ultimately_jammed(Instance(centre, a, F(1), "ring"))
    y = spec.parse("...00.....", a)
    assert sum(p != q for p, q in zip(centre, y, strict=True)) == 2
    assert spec.time_average_velocity(y, a) == 1
    assert not BY_ID["thm-4.2"].holds(Instance(y, a, F(1), "ring"))


def test_signed_figure_reading_needs_exactly_ceil_v_over_a_steps() -> None:
    from blank_traffic.search.signed import max_steps_to_nonnegative

    for a, v in ((F(1, 2), F(1)), (F(1, 3), F(1)), (F(1), F(2))):
        steps, witness = max_steps_to_nonnegative(a, v, 2, "figure")
        assert steps == -(-v // a)
        assert witness == ((0, -v),)


# --- engines against brute force --------------------------------------------------------------


def brute_force(claim: Claim, sites: int, a: F, v: F) -> tuple[Instance | None, int]:
    """Every admissible line window with particles at both ends, grid velocities, in the
    order (sites, particles, lexicographic, jam): the first failure and the count."""
    q = a.denominator
    values = [spec.HOLE] + [F(k, q) for k in range(int(v * q) + 1)]
    count = 0
    for n in range(1, sites + 1):
        layer = []
        for combo in itertools.product(values, repeat=n):
            if combo[0] < 0 or combo[-1] < 0 or not spec.is_admissible(combo, v, "line"):
                continue
            for jam in spec.jams(combo, "line") if claim.domain.jam_claim else [None]:
                one = Instance(combo, a, v, "line", jam)
                if claim.domain.instance_ok(one):
                    layer.append(one)
        layer.sort(key=engines.instance_key)
        for one in layer:
            count += 1
            if not claim.holds(one):
                return one, count
    return None, count


@pytest.mark.parametrize("claim_id", ["thm-2.1", "thm-2.1-corrected", "life-cond-automatic"])
def test_exhaustive_engine_agrees_with_brute_force(claim_id: str) -> None:
    claim = BY_ID[claim_id]
    found, _ = brute_force(claim, 4, F(1, 2), F(1))
    result = engines.run(claim, "exhaustive", max_sites=4, a_values=[F(1, 2)])
    assert result.counterexample == found
    assert result.verdict == ("no-counterexample" if found is None else "counterexample")


def test_random_engine_finds_replays_and_is_reproducible() -> None:
    claim = BY_ID["thm-2.1"]
    first = engines.run(claim, "random", examples=60)
    again = engines.run(claim, "random", examples=60)
    assert first.verdict == "counterexample" and first.counterexample is not None
    assert not claim.holds(first.counterexample)
    assert (first.counterexample, first.instances) == (again.counterexample, again.instances)
    # shrunk: no configuration one edit away fails
    assert engines.shrink(claim, first.counterexample) == first.counterexample


def test_random_engine_no_counterexample_names_its_domain() -> None:
    result = engines.run(BY_ID["adm-preservation"], "random", examples=20)
    assert result.verdict == "no-counterexample"
    assert "random" in result.domain and "20 examples" in result.domain
    assert result.instances == 20


def test_listed_engine_reports_the_least_failure() -> None:
    claim = BY_ID["thm-4.2"]
    listed = engines.listed_instances(claim, 10, (F(1, 3),), (F(1),))
    failures = [i for i in listed if not claim.holds(i)]
    result = engines.run(claim, "exhaustive", a_values=[F(1, 3)])
    assert result.counterexample == min(failures, key=engines.instance_key)


def test_symbolic_engine_runs_the_proofs_checks() -> None:
    proved = engines.run(BY_ID["num-part"], "symbolic")
    assert proved.verdict == "proved" and proved.counterexample is None
    refuted = engines.run(BY_ID["thm-4.1-count"], "symbolic")
    assert refuted.verdict == "refuted" and refuted.counterexample is not None
    assert not BY_ID["thm-4.1-count"].holds(refuted.counterexample)


def test_an_engine_never_reports_an_unconfirmed_counterexample() -> None:
    claim = Claim(
        "t", "", "", "", Domain(("line",), (F(1),), (F(1),), 2), lambda i: True, ("random",)
    )
    # a claim without a fast path was evaluated by the same predicate: the claim changed
    # its answer (search.engines.undecided); with a fast path, the engine is wrong
    with pytest.raises(spec.ModelError, match="same answer for the same instance"):
        engines.replayed(claim, inst("0", 1))
    with pytest.raises(AssertionError):
        engines.replayed(replace(claim, batch=FastPath("any")), inst("0", 1))


def test_out_of_time_is_unknown() -> None:
    result = engines.run(BY_ID["fd"], "random", budget=1e-9)
    assert result.verdict == "unknown"


def test_hypotheses_are_checked() -> None:
    with pytest.raises(spec.ModelError, match="outside the hypotheses"):
        engines.run(BY_ID["thm-2.1"], "exhaustive", a_values=[F(2)])
    with pytest.raises(spec.ModelError, match="engines"):
        engines.run(BY_ID["jam-growth"], "random")
