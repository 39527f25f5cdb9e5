"""The every-length automata of Theorem 2.1 (t:life-time) and its one-step lemma
(proofs/automata.py, proofs/certificate.py, docs/PROOFS.md) against the spec: the
transducer is spec.step, the readers compute the spec's basins (Theorem 2.1 as printed,
shifted and corrected, docs/ERRATA.md E7) and J(1) (spec.jam_history), the abstraction is
sound on windows long enough to use it, and wrong statements are refuted by the same
exploration.  The real-velocity corollary (docs/PROOFS.md) is checked against the spec."""

from __future__ import annotations

import random
from fractions import Fraction
from math import ceil

import pytest
from blank_traffic.proofs import automata as au
from blank_traffic.proofs import certificate as cert
from blank_traffic.spec import (
    HOLE,
    basin_by_theorem,
    jams,
    lifetime,
    lifetime_by_theorem,
    parse,
    step,
    w,
)

F = Fraction
#: (a, window sites) of the exhaustive comparisons: every admissible window of the grid.
SIZES = [(F(1), 8), (F(1, 2), 6), (F(1, 3), 5), (F(2, 3), 5), (F(1, 4), 4)]


def machines(a: Fraction) -> list[cert.Machine]:
    """The lemma under the three readings and Theorem 2.1 printed and shifted."""
    return [
        au.lemma_machine(a),
        au.lemma_machine(a, "printed"),
        au.lemma_machine(a, "shifted"),
        au.theorem_machine(a),
        au.theorem_machine(a, "shifted"),
    ]


@pytest.mark.parametrize(("a", "sites"), SIZES)
def test_the_transducer_is_spec_step(a: Fraction, sites: int) -> None:
    """(e:maps) (T x)_j read off three sites is spec.step on every admissible window."""
    m = au.lemma_machine(a)
    seen = 0
    for size in range(1, sites + 1):
        for config, _, _ in au.windows(m, size):
            codes = [-1, -1, *(-1 if z < 0 else int(z * m.q) for z in config), -1, -1]
            after = step(config, a, 1, "line")
            local = [cert.tstep(a, m.q, *codes[j + 1 : j + 4]) for j in range(len(config) + 1)]
            padded = [*after, HOLE][: len(config) + 1]
            assert [cert.value(m, k) for k in local] == padded, config
            seen += 1
    assert seen > 0


@pytest.mark.parametrize(("a", "sites"), SIZES)
def test_the_readers_compute_the_spec_basins(a: Fraction, sites: int) -> None:
    """The exact automaton's W(BA(J)), W(BA(J(1))) - W(BA(J)) and "J(1) empty" equal the
    spec's on every jam of every window, for every reading; and the abstract automaton
    (the one explored) flags exactly the jams where the spec says the statement fails."""
    failing = dict.fromkeys(range(5), 0)
    for size in range(1, sites + 1):
        for config, n, lead in au.windows(au.lemma_machine(a), size):
            for i, m in enumerate(machines(a)):
                assert au.audit(m, config, lead) == au.spec_values(m, config, n, lead)
                bad = au.spec_violates(m, config, n, lead)
                assert au.accepts(m, au.marked_word(m, config, lead)) == bad, (config, i)
                failing[i] += bad
    assert failing[0] == 0  # the corrected lemma holds on every window
    assert failing[1] > 0 and failing[3] > 0  # the printed readings fail on some
    assert (failing[2] > 0) == (a < F(1, 2))  # the shifted condition fails for a < 1/2


def long_windows(a: Fraction, count: int, seed: int) -> list[tuple[tuple[Fraction, ...], int]]:
    """Windows of 10-24 sites with long jams (the counters leave the exact range)."""
    rng = random.Random(seed)
    q = a.denominator
    out = []
    while len(out) < count:
        size = rng.randint(10, 24)
        dense = rng.random()
        cells = [F(rng.randint(0, q), q) if rng.random() < dense else HOLE for _ in range(size - 1)]
        cells.append(F(rng.randint(0, q - 1), q) if q > 1 else F(0))
        for i in range(len(cells) - 1):
            if cells[i] == 1 and cells[i + 1] >= 0:
                cells[i] = F(q - 1, q) if q > 1 else F(0)
        config = tuple(cells)
        out += [(config, lead) for _, lead in jams(config, "line")][:2]
    return out


@pytest.mark.parametrize("a", [F(1, 2), F(1, 3), F(1)])
def test_the_abstraction_is_sound_on_long_windows(a: Fraction) -> None:
    """Past the exact range (LOW and HIGH reached) every violation the spec finds is still
    flagged, and the proved lemma is never flagged."""
    lemma, printed = au.lemma_machine(a), au.lemma_machine(a, "printed")
    low = 0
    for config, lead in long_windows(a, 60, seed=19):
        n = next(n for n, mm in jams(config, "line") if mm == lead)
        word = au.marked_word(lemma, config, lead)
        assert not au.accepts(lemma, word)
        if au.spec_violates(printed, config, n, lead):
            assert au.accepts(printed, au.marked_word(printed, config, lead))
        low += any(s[0] == 0 and s[4] < -lemma.low for s in au.run(lemma, word))
    assert low > 0  # the abstraction was used


@pytest.mark.parametrize("a", ["1", "1/2", "1/3"])
def test_the_corrected_lemma_is_proved(a: str) -> None:
    ex = au.explore(au.lemma_machine(F(a)))
    assert ex.violation is None and len(ex.states) > 100
    assert all(s not in (cert.VIOLATION, cert.OVERFLOW) for s in ex.states)


@pytest.mark.parametrize(
    ("a", "expected"),
    [("1", "0 . 0"), ("1/2", "0 . a"), ("1/3", "0 . 0"), ("1/4", "0 . 0"), ("2/3", "0 . 1/3")],
)
def test_printed_theorem_refuted_by_the_least_shortest_word(a: str, expected: str) -> None:
    """Theorem 2.1 as printed: the violation automaton's shortest words have 3 sites and
    the least is the exhaustive engine's minimal witness (docs/ERRATA.md E6, E7)."""
    m = au.theorem_machine(F(a))
    ex = au.explore(m)
    assert ex.violation is not None and len(ex.violation) == 3
    cx = au.minimal_violation(m, len(ex.violation))
    assert cx == {"config": expected, "a": a, "v": "1", "boundary": "line", "jam": [2, 2]}
    x = parse(expected, a)
    assert lifetime(x, 2, 2, a) != lifetime_by_theorem(x, 2, 2, a, "printed")
    # the spec alone: no violation on fewer sites, none smaller in the engine's order
    smaller = [
        (c, n)
        for size in (1, 2, 3)
        for c, n, lead in au.windows(m, size)
        if lifetime(c, n, lead, a) != lifetime_by_theorem(c, n, lead, a, "printed")
    ]
    assert min(au.order_key(c, n) for c, n in smaller) == au.order_key(x, 2)


@pytest.mark.parametrize(
    ("machine", "a", "expected"),
    [
        (lambda a: au.lemma_machine(a, "printed"), "1/2", "0 . 0"),  # ba-weight:printed, E14
        (lambda a: au.lemma_machine(a, "printed"), "1/3", "0 . 0"),
        (lambda a: au.lemma_machine(a, "shifted"), "1/3", "0 . 0"),
        (lambda a: au.theorem_machine(a, "shifted"), "1/4", "0 . 0"),  # E7.2
        (lambda a: au.lemma_machine(a, allowed=(0,)), "1/2", None),  # W stays
        (lambda a: au.lemma_machine(a, allowed=(-2,)), "1/2", None),  # drops by 2
        (lambda a: au.lemma_machine(a, allowed=(0, -2)), "1/2", None),  # never by exactly 1
        (lambda a: au.lemma_machine(a, base=(2,)), "1/2", None),  # dies at W = 2
    ],
)
def test_wrong_statements_are_refuted_by_the_same_exploration(machine, a, expected) -> None:
    m = machine(F(a))
    ex = au.explore(m)
    assert ex.violation is not None
    config, n, lead = au.instance(m, ex.violation)
    assert au.spec_violates(m, config, n, lead)
    if expected is not None:
        assert au.minimal_violation(m, len(ex.violation))["config"] == expected


def test_weaker_true_statements_are_proved() -> None:
    """W drops by 1 or 2, the jam dies at W <= 2: weaker than the lemma, also proved."""
    assert au.explore(au.lemma_machine(F(1, 2), allowed=(-1, -2), base=(1, 2))).violation is None
    assert au.explore(au.theorem_machine(F(1, 2), "shifted")).violation is None  # E7, a >= 1/2


def test_a_wrong_late_arrival_is_caught(monkeypatch: pytest.MonkeyPatch) -> None:
    """The late-arrival test R + w > 0 made >= 0: the exploration finds a word the spec
    does not confirm, so the check reports unknown, never proved."""
    from blank_traffic.proofs.verdicts import UNKNOWN, Budget

    monkeypatch.setattr(cert, "late", lambda iv, wq: iv[0] + wq >= 0 or None)
    m = au.lemma_machine(F(1, 2))
    ex = au.explore(m)
    assert ex.violation is not None
    config, n, lead = au.instance(m, ex.violation)
    assert not au.spec_violates(m, config, n, lead)
    monkeypatch.setattr(au, "CERTIFICATES", au.CERTIFICATES.parent / "no-such-dir")
    assert au.lemma_check("x", "1/2")(Budget(10)).verdict == UNKNOWN


def test_the_lemma_gives_theorem_2_1_by_induction() -> None:
    """The induction of docs/PROOFS.md on the spec: tau(J) = 1 + tau(J(1)) while J(1) is
    not empty, and tau(J) = W(BA(J)) with the corrected basin, on every window."""
    from blank_traffic.spec import jam_history

    for a, sites in SIZES[:3]:
        for size in range(1, sites + 1):
            for config, n, lead in au.windows(au.lemma_machine(a), size):
                tau = lifetime(config, n, lead, a)
                assert tau == lifetime_by_theorem(config, n, lead, a, "corrected")
                hist = list(jam_history(config, n, lead, a, 1, 1))
                if len(hist) == 2:
                    x1, (n1, m1) = hist[1]
                    assert tau == 1 + lifetime(x1, n1, m1, a)


# --- the real-velocity corollary (docs/PROOFS.md) ----------------------------------------------


def profile(x: tuple[Fraction, ...], a: Fraction) -> tuple[int, ...]:
    """The w-profile: -1 for a hole, w(x_i) for a particle (e:weight)."""
    return tuple(-1 if z < 0 else w(z, a) for z in x)


def grid_representative(x: tuple[Fraction, ...], a: Fraction) -> tuple[Fraction, ...]:
    """The configuration at a* = 1/ceil(1/a) on the grid of a* with the same w-profile."""
    big = w(0, a)
    return tuple(HOLE if k < 0 else F(big - k, big) for k in profile(x, a))


def real_windows(count: int, seed: int) -> list[tuple[tuple[Fraction, ...], Fraction]]:
    rng = random.Random(seed)
    out = []
    while len(out) < count:
        a = F(rng.randint(1, 60), 60)
        if w(0, a) > 5:
            continue
        size = rng.randint(1, 12)
        cells = [F(rng.randint(0, 997), 997) if rng.random() < 0.7 else HOLE for _ in range(size)]
        if rng.random() < 0.3:
            cells = [F(1) if c >= 0 and rng.random() < 0.4 else c for c in cells]
        for i in range(len(cells) - 1):
            if cells[i] == 1 and cells[i + 1] >= 0:
                cells[i] = F(1, 2)
        out.append((tuple(cells), a))
    return out


def test_a_real_configuration_behaves_as_its_grid_representative() -> None:
    """Every real velocity in [0, 1] and every real a in [1/5, 1]: the orbit's w-profiles,
    the jams, the life-times and the basins of all three readings are those of the grid
    configuration at a* = 1/ceil(1/a) with the same w-profile."""
    checked = 0
    for x, a in real_windows(300, seed=2005):
        star, rep = F(1, w(0, a)), grid_representative(x, a)
        assert profile(rep, star) == profile(x, a)
        assert profile(step(x, a, 1, "line"), a) == profile(step(rep, star, 1, "line"), star)
        assert jams(x, "line") == jams(rep, "line")
        for n, lead in jams(x, "line"):
            assert lifetime(x, n, lead, a) == lifetime(rep, n, lead, star)
            for cond in ("printed", "shifted", "corrected"):
                assert basin_by_theorem(x, n, lead, a, cond) == basin_by_theorem(
                    rep, n, lead, star, cond
                )
                checked += 1
    assert checked > 300


def test_the_weight_update_depends_only_on_w() -> None:
    """The one-particle fact behind the corollary: with g holes ahead after sigma, the new
    velocity min(x + a, g, 1) has w = ceil(1/a) if g = 0, else max(w(x) - 1, 0)."""
    for a in (F(k, 60) for k in range(12, 61)):
        for z in (F(k, 120) for k in range(121)):
            for g in (0, 1, 2):
                new = min(z + a, g, 1)
                assert w(new, a) == (w(0, a) if g == 0 else max(w(z, a) - 1, 0))
                assert (z == 1) == (w(z, a) == 0)
                for c in (1, 2):
                    assert (z < 1 - c * a) == (w(z, a) > c)
    assert ceil(1 / F(1, 5)) == 5
