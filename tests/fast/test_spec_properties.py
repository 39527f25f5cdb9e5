"""Properties the paper states for T = A o sigma, checked on the spec (Hypothesis)."""

from __future__ import annotations

from fractions import Fraction
from math import floor

from blank_traffic.spec import (
    HOLE,
    basin_by_dynamics,
    fundamental_diagram,
    gamma1,
    gamma2,
    is_admissible,
    jam_history,
    jams,
    lifetime,
    orbit,
    parse,
    render,
    step,
    time_average_velocity,
    travel,
    w,
)
from hypothesis import given, settings
from hypothesis import strategies as st

from blank_traffic.strategies import admissible_configs, model_inputs

SMALL = settings(max_examples=150)


def sites(x: tuple[Fraction, ...]) -> list[int]:
    return [i for i, xi in enumerate(x) if xi >= 0]


@SMALL
@given(st.sampled_from(["ring", "line"]).flatmap(lambda b: st.tuples(st.just(b), model_inputs(b))))
def test_step_preserves_admissibility_number_and_order(case: tuple) -> None:
    """(e:maps): T maps X to X; sigma keeps every particle, and keeps their order."""
    boundary, (x, a, v) = case
    y = step(x, a, v, boundary)
    assert is_admissible(y, v, boundary)
    assert len(sites(y)) == len(sites(x))
    moved = [i + d for i, d in zip(sites(x), travel(x, a, v, 1, boundary), strict=True)]
    assert all(left < right for left, right in zip(moved, moved[1:], strict=False))
    if boundary == "ring":
        assert not moved or moved[-1] - moved[0] < len(x)
        assert sorted(j % len(x) for j in moved) == sites(y)
    else:
        assert moved == sites(y) and len(y) >= len(x)


def rule_184(occupied: list[bool]) -> list[bool]:
    """Wolfram's rule 184 on a ring: a particle moves iff the site ahead is empty."""
    size = len(occupied)
    return [
        (occupied[i] and occupied[(i + 1) % size]) or (occupied[i - 1] and not occupied[i])
        for i in range(size)
    ]


@SMALL
@given(
    st.integers(1, 6)
    .flatmap(
        lambda k: st.tuples(
            st.just(Fraction(k, 2)), admissible_configs(Fraction(k, 2), Fraction(1))
        )
    )
    .filter(lambda c: c[0] >= 1)
)
def test_a_at_least_v_equal_one_is_rule_184(case: tuple) -> None:
    """Section 1: for a >= v = 1 the dynamics is rule 184 (after the first step all
    velocities are 0 or 1, a particle with a hole ahead has velocity 1)."""
    a, x = case
    states = orbit(x, a, 1, 6)
    for now, after in zip(states[1:], states[2:], strict=False):
        assert rule_184([xi >= 0 for xi in now]) == [xi >= 0 for xi in after]
        for i in sites(now):
            assert now[i] == (0 if now[(i + 1) % len(now)] >= 0 else 1)


def nagel_schreckenberg(positions: list[int], speeds: list[int], length: int, a: int, v: int):
    """Deterministic NaSch on a ring, written independently: accelerate, brake to the gap,
    move.  ``speeds`` are those of the last move."""
    count = len(positions)
    new_speeds = []
    for k in range(count):
        gap = (positions[(k + 1) % count] - positions[k] - 1) % length if count > 1 else length - 1
        new_speeds.append(min(speeds[k] + a, v, gap))
    return [p + s for p, s in zip(positions, new_speeds, strict=True)], new_speeds


@SMALL
@given(
    st.tuples(st.integers(1, 3), st.integers(1, 4)).flatmap(
        lambda av: st.tuples(
            st.just(av),
            admissible_configs(Fraction(av[0]), Fraction(av[1]), "ring", 1, 16, max_denominator=1),
        )
    )
)
def test_integer_a_is_deterministic_nagel_schreckenberg(case: tuple) -> None:
    """Section 1: for integer a (and integer velocities) T is the deterministic NaSch model.
    NaSch stores the velocity of the last move: T^(t+1) x has the positions of NaSch^t
    started from sigma x with the speeds x."""
    (a, v), x = case
    if not sites(x):
        return
    length = len(x)
    start = [i + floor(x[i]) for i in sites(x)]
    speeds = [int(x[i]) for i in sites(x)]
    order = sorted(range(len(start)), key=lambda k: start[k] % length)
    positions = [start[k] % length for k in order]
    speeds = [speeds[k] for k in order]
    for state in orbit(x, a, v, 8)[1:]:
        assert sorted(p % length for p in positions) == sites(state)
        positions, speeds = nagel_schreckenberg(positions, speeds, length, a, v)


@SMALL
@given(model_inputs("line", max_size=12))
def test_parse_and_render_are_inverse(case: tuple) -> None:
    x, a, _ = case
    assert parse(render(x, a), a) == x
    assert parse(render(x, a, " "), a) == x


ACCELERATIONS = [Fraction(1, 2), Fraction(1, 3), Fraction(2, 3), Fraction(1, 4), Fraction(1)]


@settings(max_examples=120)
@given(
    st.sampled_from(ACCELERATIONS).flatmap(
        lambda a: st.tuples(st.just(a), admissible_configs(a, Fraction(1), "ring", 2, 12))
    )
)
def test_time_average_velocity_lies_on_the_fundamental_diagram(case: tuple) -> None:
    """Theorem 3.1 for space-periodic configurations (v = 1, a <= 1): V(x) is one of the
    values (e:00) allows at the density; V = 1 below gamma_1, V = (1/rho - 1)/w above
    gamma_2 (periodic configurations are regular and, above gamma_2, ultimately jammed)."""
    a, x = case
    if not sites(x):
        return
    rho = Fraction(len(sites(x)), len(x))
    velocity = time_average_velocity(x, a)
    assert velocity in fundamental_diagram(rho, a)
    if rho < gamma1(a):
        assert velocity == 1
    if rho > gamma2():
        assert velocity == (1 / rho - 1) / w(0, a)


@settings(max_examples=120)
@given(
    st.sampled_from(ACCELERATIONS).flatmap(
        lambda a: st.tuples(st.just(a), admissible_configs(a, Fraction(1), "line", 1, 10))
    )
)
def test_jam_tracking_and_lifetime(case: tuple) -> None:
    """J(t) as in the proof of Theorem 2.1: its leading site never moves right and drops
    by one exactly when the leader reaches velocity 1; the life-time is the number of
    steps until J(t) is empty, within the bound w (m + 1); the BA holds the jam."""
    a, x = case
    for n, m in jams(x):
        history = list(jam_history(x, n, m, a, 1, w(0, a) * (m + 1)))
        assert lifetime(x, n, m, a) == len(history) <= w(0, a) * (m + 1)
        assert lifetime(x, n, m, a, horizon=len(history) - 1) is None
        leads = [lead for _, (_, lead) in history]
        assert all(later in (now, now - 1) for now, later in zip(leads, leads[1:], strict=False))
        for (state, (start, lead)), nxt in zip(history, history[1:] + [None], strict=False):
            assert (start, lead) in jams(state)
            if nxt is not None and nxt[1][1] == lead - 1:
                assert step(state, a, 1, "line")[lead] >= 1
        assert set(range(n, m + 1)) <= set(basin_by_dynamics(x, n, m, a))


def test_hole_constant() -> None:
    assert HOLE == -1 and parse(".", 1) == (HOLE,)
