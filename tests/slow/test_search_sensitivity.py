"""Checks that can fail, by construction (issue 18, section 3): the ring facts the Section 3
claims are written with, against the spec; Theorem 3.1 (b) and Theorem 4.1 testing what the
paper says; every claim's nonvacuous count and sensitivity variant, and that a vacuous claim
or a surviving variant makes the quick tier's check fail."""

from __future__ import annotations

import dataclasses
import json
from fractions import Fraction as F
from pathlib import Path

import pytest
from blank_traffic.paper import registry
from blank_traffic.paper.claims import Claim, Domain, Instance, Variant
from blank_traffic.paper.registry import common, section4
from blank_traffic.search import enumerate as en
from blank_traffic.search import sensitivity
from blank_traffic.search.engines import run
from blank_traffic.search.registry import BY_ID, CLAIMS

from blank_traffic import spec
from blank_traffic.cli import main

HALF, THIRD = F(1, 2), F(1, 3)


def ring(text: str, a: F) -> Instance:
    return Instance(spec.parse(text, a), a, F(1), "ring")


def rings(a: F, sites: int) -> list[Instance]:
    """Every ring of 1..sites sites with a particle, one per rotation, the engine's grid."""
    grid = en.make_grid(a, F(1), en.grid_q(a, (F(1),)))
    out = []
    for size in range(1, sites + 1):
        lay = en.layer("ring", size, grid)
        for rank in range(lay.count):
            entries = en.unrank(lay, rank)
            if en.least_rotation(entries) and any(e >= 0 for e in entries):
                out.append(Instance(en.as_config(entries, grid.q), a, F(1), "ring"))
    return out


SMALL = [(a, inst) for a in (HALF, THIRD, F(1)) for inst in rings(a, 5 if a == THIRD else 6)]


# --- the ring facts against the spec -----------------------------------------------------------


def test_ring_velocity_is_the_specs_time_average_velocity() -> None:
    for a, inst in SMALL:
        assert common.ring_velocity(inst) == spec.time_average_velocity(inst.config, a)


def test_ring_lifetime_is_the_line_lifetime_of_the_unrolled_ring() -> None:
    """A jam of the ring tracked on the ring lives as long as its copy in the middle of a
    line of 2K + 1 periods (holes beyond): the right end's influence moves left by at most
    one particle a step, and at most one particle joins a jam a step (jam-one-change), so
    for K N > t the copy's first t steps are the ring's; a jam that lives forever on the
    ring outlives every such horizon on the line."""
    checked = forever = 0
    for a, inst in SMALL:
        x = inst.config
        count = spec.n_particles(x, 0, len(x) - 1)
        if count == len(x):
            continue
        for (n, m), life in common.facts(inst).lifetimes:
            horizon = 30 if life is None else life
            half = horizon // count + 2
            line = x * (2 * half + 1)
            shift = half * len(x)
            got = spec.lifetime(line, n + shift, m + shift, a, 1, horizon=horizon + 1)
            if life is None:
                forever += 1
                assert got is None  # it outlives the horizon on the line too
            else:
                checked += 1
                assert got == life, (spec.render(x, a), n, m)
    assert checked > 100 and forever > 100


def test_ultimately_jammed_agrees_with_a_jam_in_the_cycle_and_with_v_below_1() -> None:
    """On v = 1 rings the paper's definition (a jam of x with an infinite life-time) agrees
    with "some state of the eventual cycle has a jam" and with V < 1 (the package docstring of
    paper/registry/__init__.py); decided separately, so Theorem 3.1 (b) compares two things."""
    full = 0
    for _, inst in SMALL:
        facts = common.facts(inst)
        jammed = common.ultimately_jammed(inst)
        if not common.has_holes_and_particles(inst):  # the full ring: no jam, V = 0 (E16)
            full += 1
            assert not jammed and not facts.jam_in_cycle and common.ring_velocity(inst) == 0
            continue
        assert jammed == facts.jam_in_cycle == (common.ring_velocity(inst) < 1)
    assert full > 0


def test_a_ring_whose_jams_all_dissolve_is_a_real_test_of_theorem_3_1_b() -> None:
    """The least such ring at a = 1/2 has rho > gamma_1 and jams at t = 0, every one of
    them with a finite life-time: (b) says V = 1, which the cycle confirms."""
    found = None
    claim = BY_ID["thm-3.1b:holes"]
    for a, inst in SMALL:
        if a == HALF and claim.domain.instance_ok(inst) and claim.nonvacuous(inst):  # type: ignore[misc]
            found = inst
            break
    assert found is not None
    assert all(life is not None for _, life in common.facts(found).lifetimes)
    assert common.facts(found).lifetimes  # it has jams at t = 0
    assert spec.time_average_velocity(found.config, HALF) == 1
    assert spec.density(found.config) > spec.gamma1(HALF)
    assert claim.holds(found)
    assert not claim.variant.holds(found)  # type: ignore[union-attr]


def test_theorem_3_1_b_as_printed_is_refuted_by_the_full_ring() -> None:
    """E16: the full ring '0' has rho = 1 > gamma_1, no jam at all, and V = 0 != v."""
    full = ring("0", HALF)
    assert not common.ultimately_jammed(full) and common.ring_velocity(full) == 0
    assert not BY_ID["thm-3.1b"].holds(full)
    result = run(BY_ID["thm-3.1b"], "exhaustive")
    assert result.verdict == "counterexample"
    assert result.counterexample is not None and result.counterexample.config == (F(0),)
    assert BY_ID["thm-3.1b:holes"].domain.instance_ok(full) is False


def test_full_rings_are_searched_or_excluded_with_a_reason() -> None:
    full = ring("0", HALF)
    for c in CLAIMS:
        if c.domain.boundaries == ("ring",) and c.domain.construction is None:
            if not c.domain.instance_ok(full):
                assert "full ring" in c.domain.excluded, c.id


SECTION_3_4_RINGS = [
    "fd",
    "ub-free",
    "vel-jammed",
    "nec-in-many-jams",
    "thm-3.1a",
    "thm-3.1b",
    "thm-3.1b:holes",
    "thm-3.1c",
    "thm-3.1d",
]


@pytest.mark.parametrize("claim_id", SECTION_3_4_RINGS)
def test_quick_ring_domains_meet_three_densities_in_the_coexistence_interval(
    claim_id: str,
) -> None:
    dom = BY_ID[claim_id].domain
    for a in dom.a_values:
        if a >= 1:
            continue  # w = 1: gamma_1 = gamma_2, the interval is empty
        sites = dom.sites_for(a, dom.max_sites)
        inside = {
            F(m, size)
            for size in range(1, sites + 1)
            for m in range(size + 1)
            if spec.gamma1(a) < F(m, size) < spec.gamma2()
        }
        assert len(inside) >= 3, (claim_id, a, sorted(inside))


# --- Theorem 4.1 --------------------------------------------------------------------------------


def test_theorem_4_1_windows_start_anywhere_and_are_free() -> None:
    listed = section4.free_windows(HALF, F(1), 16)
    fib = [0, 1, 1]  # free strings of n sites ending with a particle: Fibonacci F(n)
    while len(fib) <= 16:
        fib.append(fib[-1] + fib[-2])
    assert len(listed) == sum(fib[1:17])
    assert all(all(z in (spec.HOLE, 1) for z in i.config) for i in listed)
    assert any(i.config[0] < 0 for i in listed)
    assert max(len(i.config) for i in listed) == 16
    assert max(len(i.config) for i in section4.free_windows(THIRD, F(1), 16)) == 14


def test_theorem_4_1_construction_on_a_window() -> None:
    """'. . 1 . 1 . 1': S_{k,0} = 1/3, 2/5, 3/7 at the particles, a rise above gamma_1 = 1/3
    peaking at the last one, so n~_1 = paper site 7 (window index 6), and its jam's basin
    holds the three particles."""
    inst = Instance(spec.parse(". . 1 . 1 . 1", HALF), HALF, F(1), "line")
    built = section4.instability_construction(inst.config, HALF, F(1))
    assert built.picks == (6,)
    assert built.segments == (frozenset({2, 4, 6}),)
    assert built.basins == (frozenset({2, 4, 6}),)
    assert BY_ID["thm-4.1"].holds(inst) and BY_ID["thm-4.1"].nonvacuous(inst)  # type: ignore[misc]


def test_theorem_4_1_check_can_fail(monkeypatch: pytest.MonkeyPatch) -> None:
    """A basin that misses a particle of its segment, or a n~_i that leads no jam, is a
    failure; the variant (segment one site wider) fails on '1 . 1'."""
    inst = Instance(spec.parse(". . 1 . 1 . 1", HALF), HALF, F(1), "line")
    built = section4.instability_construction(inst.config, HALF, F(1))
    for basins in ((frozenset({4, 6}),), (None,)):
        broken = section4.Instability(built.picks, built.y, built.segments, basins)
        monkeypatch.setattr(section4, "instability_construction", lambda *_, b=broken: b)
        assert not BY_ID["thm-4.1"].holds(inst)
    monkeypatch.undo()
    assert not BY_ID["thm-4.1"].variant.holds(  # type: ignore[union-attr]
        Instance(spec.parse("1 . 1", HALF), HALF, F(1), "line")
    )


# --- nonvacuous and sensitivity ------------------------------------------------------------------


def test_every_registry_claim_declares_how_to_count_and_a_variant() -> None:
    for c in CLAIMS:
        assert c.nonvacuous is not None, c.id
        assert c.variant is not None and c.variant.name and c.variant.kind, c.id


def test_nonvacuous_counts_the_instances_by_brute_force() -> None:
    claim = BY_ID["thm-3.1a"]
    result = run(claim, "exhaustive", max_sites=5, a_values=[HALF])
    counted = sensitivity.count_nonvacuous(claim, result, 5, (HALF,), (F(1),))
    brute = [i for i in rings(HALF, 5) if claim.nonvacuous(i)]  # type: ignore[misc]
    assert counted == len(brute) > 0
    assert all(spec.density(i.config) < spec.gamma1(HALF) for i in brute)


def test_annotate_reports_both_and_user_claims_have_no_variant() -> None:
    claim = BY_ID["mass-conservation:sharp"]
    result = sensitivity.annotate(claim, run(claim, "exhaustive", max_sites=3), 3)
    assert result.nonvacuous is not None and 0 < result.nonvacuous < result.instances
    assert result.sensitivity is not None and result.sensitivity["verdict"] == "counterexample"
    user = Claim(
        "me", "", "", "", Domain(("ring",), (HALF,), (F(1),), 3), lambda i: True, ("exhaustive",)
    )
    mine = sensitivity.annotate(user, run(user, "exhaustive"), None)
    assert mine.nonvacuous == mine.instances and mine.sensitivity is None
    assert sensitivity.problems("me", mine.nonvacuous, None) == [
        "me: the claim has no sensitivity variant (paper/registry/)"
    ]
    # ... but the quick tier's check looks only at registry claims
    assert sensitivity.entry_problems([{"claim": "me", "engine": "exhaustive"}]) == []


def test_a_domain_beyond_the_limit_says_neither_was_computed(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """The spec evaluates every instance again for nonvacuous and the variant: a result of
    more than ANNOTATE_MAX instances (thm-2.1-corrected at 16 sites: 6.5 x 10^8, days on the
    spec) says so instead of running for days; at the limit both are computed."""
    claim = BY_ID["mass-conservation:sharp"]
    found = run(claim, "exhaustive", max_sites=3)
    monkeypatch.setattr(sensitivity, "ANNOTATE_MAX", found.instances)
    at = sensitivity.annotate(claim, found, 3)
    assert at.unannotated is None and at.nonvacuous is not None and at.sensitivity is not None
    monkeypatch.setattr(sensitivity, "ANNOTATE_MAX", found.instances - 1)
    over = sensitivity.annotate(claim, found, 3)
    assert over.nonvacuous is None and over.sensitivity is None
    assert over.unannotated is not None and f"{found.instances} instances" in over.unannotated
    out = tmp_path / "r.json"
    args = ["search", claim.id, "--engine", "exhaustive", "--max-sites", "3", "--json", str(out)]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert "nonvacuous and sensitivity  not computed" in printed and "sensitivity  " in printed
    assert "not computed" in json.loads(out.read_text())["result"]["unannotated"]


def test_a_vacuous_claim_or_a_surviving_variant_fails_the_check() -> None:
    base = BY_ID["mass-conservation:sharp"]
    never = Claim(
        base.id,
        base.label,
        base.sentence,
        base.finite_form,
        base.domain,
        base.holds,
        ("exhaustive",),
        nonvacuous=lambda i: False,
        variant=Variant("same", "none", "the claim itself", base.holds),
    )
    result = sensitivity.annotate(never, run(never, "exhaustive", max_sites=3), 3)
    assert result.nonvacuous == 0
    assert result.sensitivity is not None and result.sensitivity["verdict"] == "no-counterexample"
    found = sensitivity.problems(never.id, result.nonvacuous, result.sensitivity)
    assert len(found) == 2 and "nonvacuous 0" in found[0] and "not refuted" in found[1]


def test_every_manifest_entry_is_nonvacuous_with_its_variant_refuted() -> None:
    from blank_traffic.search.manifest import load

    mine = registry.SENSITIVITY  # the paper's claims (paper/registry/), not the ring laws
    entries = [e for e in load()["entries"] if e["engine"] == "exhaustive" and e["claim"] in mine]
    assert {e["claim"] for e in entries} == {c.id for c in CLAIMS if c.id in mine}
    assert sensitivity.entry_problems(entries) == []
    for e in entries:
        assert e["nonvacuous"] >= 1 and e["sensitivity"]["verdict"] == "counterexample"


@pytest.mark.parametrize("claim_id", SECTION_3_4_RINGS)
def test_ring_variants_needed_no_larger_domain(claim_id: str) -> None:
    """docs/CLAIMS.md: every ring variant is refuted within the 5 sites the claims had."""
    claim = BY_ID[claim_id]
    variant = claim.variant
    assert variant is not None
    old = dataclasses.replace(claim.domain, fewer_sites=())  # every a at 5 sites, as before
    mutant = Claim(claim.id, "", "", "", old, variant.holds, ("exhaustive",))
    assert run(mutant, "exhaustive", max_sites=5).verdict == "counterexample"


def test_search_json_reports_nonvacuous_and_sensitivity(tmp_path: Path) -> None:
    out = tmp_path / "r.json"
    code = main(["search", "mass-conservation:sharp", "--max-sites", "3", "--json", str(out)])
    assert code == 0
    result = json.loads(out.read_text())["result"]
    assert result["nonvacuous"] > 0
    assert result["sensitivity"]["variant"] == "bound-0"
    assert result["sensitivity"]["verdict"] == "counterexample"
    assert result["sensitivity"]["counterexample"]["config"]
