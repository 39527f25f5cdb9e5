"""z3 encodings for Theorem 2.1 (t:life-time): the life-time of a jam (e:life-def), tracked
as spec.lifetime does, and the basin of each reading in spec.BASIN_CONDITIONS as
spec.basin_by_theorem computes it (cond "printed", "shifted", "corrected").

The setting is the theorem's: v = 1, 0 < a <= 1, a configuration on the line whose
particles lie in a window of sites 0..m and whose jam ends at the last site m.  ``w`` is
fixed per query (a in [1/w, 1/(w-1)), or a = 1 for w = 1), so every term is linear.

The jam ending the window loses nothing: right of a jam x[n, m] there is a hole or a
particle with velocity 1 (e:jam-def2), which leaves m + 1 in the first step; particles
move only to the right, so from then on the leader always has room >= 1 = v and nothing
right of m changes the life-time or the weights.  What is bounded is the left: every
particle lies in the window, the sites left of it are holes.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

import z3
from blank_traffic.spec import BASIN_CONDITIONS, HOLE

from .encode import (
    Window,
    as_fraction,
    ceil_weight,
    count,
    evaluate,
    fresh_window,
    real,
    step_window,
)
from .verdicts import BOUNDED, Budget, Counterexample, Outcome, search
from .witness import line_config, line_example

V = 1  # Theorem 2.1: v = 1


def a_range(a: z3.ArithRef, w: int) -> z3.BoolRef:
    """ceil(1/a) = w and 0 < a <= 1: a = 1 for w = 1, else 1/w <= a < 1/(w - 1)."""
    if w == 1:
        return a == 1
    return z3.And(a >= real(Fraction(1, w)), a < real(Fraction(1, w - 1)))


def jam_window(window: Window, m: int) -> z3.BoolRef:
    """The premises: an admissible window (e:adm-pos) with v = 1 inside sites 0..m, its last
    particle at m with velocity < 1, so that x[n, m] is a jam (e:jam-def1)-(e:jam-def2)."""
    facts = [window[0][0] >= 0, window[-1][0] == m, window[-1][1] < 1]
    for (i, x), (j, _) in zip(window, window[1:], strict=False):
        facts += [i < j, i + x < j]
    facts += [z3.And(0 <= x, x <= V) for _, x in window]
    return z3.And(facts)


def jam_start(window: Window) -> z3.ArithRef:
    """n: the first site of the maximal run of occupied sites ending at the last particle."""
    start = window[-1][0]
    for j in range(len(window) - 2, -1, -1):
        run = z3.And([window[i + 1][0] == window[i][0] + 1 for i in range(j, len(window) - 1)])
        start = z3.If(run, window[j][0], start)
    return start


def jam_site(window: Window, site: z3.ArithRef) -> z3.BoolRef:
    """(e:jam-def1) at ``site``: a particle there with 0 <= x < 1."""
    return z3.Or([z3.And(i == site, x < 1) for i, x in window])


def lifetime_terms(window: Window, a: z3.ArithRef, horizon: int) -> tuple[z3.ArithRef, z3.BoolRef]:
    """(count, ended): the number of t in 0..horizon with J(t) non-empty, J(t) tracked as in
    spec.jam_history, and whether J(horizon) is empty.  spec.lifetime is ``count`` when
    ``ended`` holds and None otherwise."""
    lead: z3.ArithRef = window[-1][0]
    alive: z3.BoolRef = z3.BoolVal(True)
    flags = [alive]
    state = window
    for _ in range(horizon):
        state = step_window(state, a, V)
        stays = jam_site(state, lead)
        alive = z3.And(alive, z3.Or(stays, jam_site(state, lead - 1)))
        lead = z3.If(stays, lead, lead - 1)
        flags.append(alive)
    return count(flags), z3.Not(flags[-1])


def segment_terms(
    window: Window, k: z3.ArithRef | int, m: int, a: z3.ArithRef, w: int
) -> tuple[z3.ArithRef, z3.ArithRef]:
    """(N_h(x[k, m]), W(x[k, m])) by (e:den-fin) and (eq:weight-seg)."""
    n_p = count([i >= k for i, _ in window])
    n_p_before = count([i >= k for i, _ in window[:-1]])
    holes = (m - k + 1) - n_p
    return holes, w * n_p_before + ceil_weight(window[-1][1], a, w)


def value_at(window: Window, site: z3.ArithRef | int) -> z3.ArithRef:
    """x_site on the line: the velocity of the particle there, or -1 for a hole."""
    out: z3.ArithRef = real(HOLE)
    for i, x in window:
        out = z3.If(i == site, x, out)
    return out


def theorem_basin_weight(
    window: Window, m: int, a: z3.ArithRef, w: int, cond: str = "printed"
) -> z3.ArithRef:
    """W(BA) as spec.lifetime_by_theorem(..., cond): BA = x[k, m] for the largest k <= n
    with (eq:life-time-h) N_h(x[k, m]) + 1 = W(x[k, m]) and x_{k-i} < 1 - c_i a, i = 1, 2,
    (c_1, c_2) the ``look_back`` of spec.BASIN_CONDITIONS[cond] ((eq:life-cond) as printed
    for "printed"), k down to -(W(x[0, m]) + 1) (below, the equation cannot hold); for
    k = -infinity BA is the whole left tail (the footnote), of weight W(x[0, m]) on the line."""
    look_back = BASIN_CONDITIONS[cond].look_back
    if look_back is None:
        raise ValueError(f"{cond!r} is no condition on (eq:life-time-h): corrected_basin_weight")
    multiple = dict(zip((1, 2), look_back, strict=True))
    n = jam_start(window)
    _, whole = segment_terms(window, 0, m, a, w)
    basin_weight: z3.ArithRef = whole
    for k in range(-(w * len(window) + 1), m + 1):  # ascending: the last If wins (largest k)
        holes, weight_k = segment_terms(window, k, m, a, w)
        life_cond = [value_at(window, k - i) < 1 - multiple[i] * a for i in (1, 2)]
        valid = z3.And(k <= n, k >= -(whole + 1), holes + 1 == weight_k, *life_cond)
        basin_weight = z3.If(valid, weight_k, basin_weight)
    return basin_weight


def corrected_basin_weight(window: Window, m: int, a: z3.ArithRef, w: int) -> z3.ArithRef:
    """W(x[k, m]) for the k of spec.basin_by_theorem(..., cond="corrected"): the largest
    particle site k <= n whose left neighbour q (if any) has N_h(x[q, m]) + w(x_q) >
    W(x[k, m])."""
    n = jam_start(window)
    size = len(window)
    out: z3.ArithRef = z3.IntVal(0)
    for j in range(size):  # ascending: the last If wins (the largest site)
        site = window[j][0]
        weight_j = w * (size - 1 - j) + ceil_weight(window[-1][1], a, w)
        if j == 0:
            late: z3.BoolRef = z3.BoolVal(True)
        else:
            q, xq = window[j - 1]
            holes_q = (m - q + 1) - (size - j + 1)
            late = holes_q + ceil_weight(xq, a, w) > weight_j
        out = z3.If(z3.And(site <= n, late), weight_j, out)
    return out


# --- the checks ------------------------------------------------------------------------------


def window_witness(size: int, model: z3.ModelRef) -> Counterexample:
    """The counterexample of a model of ``theorem_query``: the window, a, and its jam."""
    win, a = fresh_window(size), z3.Real("a")
    parts = evaluate(win, model)
    acc = as_fraction(model.eval(a, model_completion=True))
    x = line_config(parts)
    n = max(i for i in range(len(x)) if all(x[j] >= 0 for j in range(i, len(x))))
    return line_example(x, acc, V, jam=(n, len(x) - 1))


def theorem_query(claim: str) -> Callable[[tuple[int, int, int, bool]], list[z3.BoolRef]]:
    """Premises and the negated claim for a jam in a window of ``size`` particles, the jam
    ending at site m = length - 1, ceil(1/a) = w; J(t) followed for w (m + 1) steps, the
    spec's proven bound (``corrected``: w * size steps, enough for tau <= W(x[0, m]))."""

    def query(case: tuple[int, int, int, bool]) -> list[z3.BoolRef]:
        """The negated claim at (window length, w, particles, nice)."""
        length, w, size, nice = case
        m = length - 1
        win, a = fresh_window(size), z3.Real("a")
        facts = [a_range(a, w), jam_window(win, m)]
        if nice:  # a witness easy to read first: a = 1/w, velocities multiples of a
            facts.append(a == real(Fraction(1, w)))
            facts += [z3.ToReal(z3.Int(f"steps{k}")) == x * w for k, (_, x) in enumerate(win)]
        if BASIN_CONDITIONS[claim].look_back is not None:
            life, ended = lifetime_terms(win, a, w * length)
            basin_weight = theorem_basin_weight(win, m, a, w, claim)
            return facts + [z3.Not(z3.And(ended, life == basin_weight))]
        life, ended = lifetime_terms(win, a, w * size)
        return facts + [z3.Not(z3.And(ended, life == corrected_basin_weight(win, m, a, w)))]

    return query


def theorem_cases(lengths: dict[int, int], nice: bool) -> list[tuple[int, int, int, bool]]:
    """(window length, w, particles, nice), the last site occupied.  With ``nice`` (a search
    for a refutation) shortest windows come first, for a minimal witness, and each case is
    first tried with a = 1/w and velocities multiples of a, so that a witness reads like the
    paper's figures.  Without it only the longest window of each w is queried: its
    symbolic sites already cover every shorter window, shifted to end at the same site."""
    top = max(lengths.values())
    return [
        (length, w, size, first)
        for length in range(1, top + 1)
        for w, longest in sorted(lengths.items())
        if length == longest or (nice and length < longest)
        for size in range(1, length + 1)
        for first in ((True, False) if nice else (False,))
    ]


def theorem_2_1(
    lengths: dict[int, int], claim: str = "printed", nice: bool = True
) -> Callable[[Budget], Outcome]:
    """The check of Theorem 2.1 under the reading ``claim`` (a name in
    spec.BASIN_CONDITIONS), as ``run(budget)``."""

    def run(budget: Budget) -> Outcome:
        """Theorem 2.1 (t:life-time), v = 1: tau(J) = W(BA(J)) (e:life-time) for every jam
        ending at the last site of a line window, every occupancy pattern of the window
        (the particles' sites are symbolic), all real velocities and all real a with
        ceil(1/a) = w, for each w and window length in ``lengths``.  ``claim`` "printed": BA
        from (eq:life-time-h) and (eq:life-cond) as printed (spec.basin_by_theorem);
        "shifted", "corrected": the other readings of spec.BASIN_CONDITIONS.
        Shorter windows are covered too: a pattern with leading holes is a shorter window
        shifted.  ``nice``: try readable witnesses first (for a search expected to refute)."""
        return search(
            budget,
            theorem_cases(lengths, nice),
            theorem_query(claim),
            lambda case, model: window_witness(case[2], model),
            BOUNDED,
        )

    return run
