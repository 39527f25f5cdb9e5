"""The paper's own examples, regenerated exactly by the spec."""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction

import pytest
from blank_traffic.paper.figures import (
    FIG2,
    FIG4_LEFT,
    FIG4_RIGHT,
    FIG4_RIGHT_FASTER,
    JAM_EXAMPLE,
    PERIOD6,
)
from blank_traffic.spec import (
    HOLE,
    RULES,
    basin_by_dynamics,
    basin_by_theorem,
    jam_history,
    jams,
    lifetime,
    orbit,
    parse,
    parse_signed,
    render,
    render_signed,
    signed_admissible,
    signed_step,
    weight,
)

HALF = Fraction(1, 2)


def test_period_six_example_of_the_introduction() -> None:
    """Section 1: 01..1. -> a.1..0 -> 1..1.0 -> .1..0a with a = 1/2, v = 1."""
    rows = [render(s, HALF) for s in orbit(parse(PERIOD6[0], HALF), HALF, 1, 3)]
    assert tuple(rows) == PERIOD6


def fig2_rows(reading: object) -> list[str]:
    """Fig. 2 recomputed from its first row: the segment is all of the configuration."""
    particles = parse_signed(FIG2[0], HALF)
    rows = [FIG2[0]]
    for _ in range(len(FIG2) - 1):
        if not signed_admissible(particles):
            break
        particles = signed_step(particles, HALF, 1, reading)  # type: ignore[arg-type]
        rows.append(render_signed(particles, HALF, 0, 21, " "))
    return rows


def test_fig2_is_reproduced_by_the_figure_reading() -> None:
    assert tuple(fig2_rows("figure")) == FIG2


def test_fig2_is_not_reproduced_by_the_literal_reading() -> None:
    """(e:adm-cor2) as printed gives the particle moving left the velocity 2 > v (E3)."""
    rows = fig2_rows("literal")
    assert rows[1] == ". 1 . . . 2 . . . 0 a a a . a a . . . . ."
    assert len(rows) == 2  # the result is not admissible: no further step is defined


@pytest.mark.parametrize("switch", ["truncate", "correct_always", "negate_cor2"])
def test_fig2_needs_each_choice_of_the_figure_reading(switch: str) -> None:
    """Undo any one of the three choices of "figure" and Fig. 2 is no longer reproduced."""
    variant = replace(RULES["figure"], **{switch: not getattr(RULES["figure"], switch)})
    assert tuple(fig2_rows(variant)) != FIG2


def test_jam_example_after_the_definition() -> None:
    """After (e:jam-def2): ...(a)...(0)...1...(00)1...(000a).1... marks the jams."""
    x = parse(JAM_EXAMPLE, HALF)
    assert jams(x) == ((1, 1), (5, 5), (13, 14), (19, 22))


def visible_cells(cells: str) -> tuple[str, tuple[int, int] | None]:
    """The row without brackets, and the bracketed range as offsets (first, last)."""
    plain = cells.replace("[", "").replace("]", "")
    if "[" not in cells:
        return plain, None
    first = cells.index("[")
    return plain, (first, first + len(cells[first:].replace("]", "")) - 2)


#: Rows of Fig. 4 where the bracket is not what Theorem 2.1's algorithm gives for that
#: state (docs/ERRATA.md, E7): (panel, t) -> the algorithm's k.
FIG4_THEOREM_DISAGREES = {("right", 1): 0}


@pytest.mark.parametrize("name", ["left", "right"])
def test_fig4_basins_their_dynamics_and_lifetimes(name: str) -> None:
    panel = {"left": FIG4_LEFT, "right": FIG4_RIGHT}[name]
    x = parse(visible_cells(panel[0][1])[0], HALF)
    (n, m) = jams(x)[-1]
    history = list(jam_history(x, n, m, HALF, 1, 10))
    assert lifetime(x, n, m, HALF) == len(history) == len(panel) - 1
    for t, (first, row) in enumerate(panel):
        plain, bracket = visible_cells(row)
        state = orbit(x, HALF, 1, t, "line")[-1]
        shown = tuple(
            state[i] if i < len(state) else HOLE for i in range(first, first + len(plain))
        )
        assert render(shown, HALF) == plain
        if bracket is None:
            assert t == len(history)  # the jam has gone
            continue
        jam = history[t][1]
        k, right = first + bracket[0], first + bracket[1]
        assert right == jam[1]
        # The bracket is the BA: it weighs the remaining life-time, and holds the particles
        # that join J(t) from now on.
        assert weight(state, k, right, HALF) == lifetime(state, *jam, HALF) == len(panel) - 1 - t
        inside = {i for i in range(k, right + 1) if state[i] >= 0}
        assert set(basin_by_dynamics(state, *jam, HALF)) == inside
        expected_k = FIG4_THEOREM_DISAGREES.get((name, t), k)
        assert basin_by_theorem(state, *jam, HALF) == expected_k


def test_fig4_right_panel_with_a_faster_first_particle() -> None:
    """After Fig. 4: with velocity a instead of 0 at the first particle the left boundary of
    the BA moves left, since that particle is stopped by the last particle of the jam."""
    x = parse(FIG4_RIGHT_FASTER, HALF)
    assert basin_by_theorem(x, 5, 6, HALF) == -1
    assert basin_by_dynamics(x, 5, 6, HALF) == (1, 5, 6)
    assert lifetime(x, 5, 6, HALF) == weight(x, -1, 6, HALF) == 6


def test_linear_jam_growth_at_the_end_of_section_4() -> None:
    """v = 1, a = 1/2: free particles at all even sites, the one at the origin stopped.
    A particle joins every step and the leader leaves every other step, so |J(t)| grows
    like t/2.  On the line window we put 2K free particles behind the origin."""
    k = 12
    x = parse("1." * k + "0." + "1." * 4, HALF)
    origin = 2 * k
    # Every particle behind the origin joins: the BA reaches the left end of the window.
    assert basin_by_dynamics(x, origin, origin, HALF) == tuple(range(0, origin + 1, 2))
    sizes = [m - n + 1 for _, (n, m) in jam_history(x, origin, origin, HALF, 1, k)]
    assert sizes[: k + 1] == [1 + (t + 1) // 2 for t in range(k + 1)]
