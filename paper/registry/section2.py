"""Section 2 (s:setup) of the paper: mass conservation (eq:mass-cons), Lemma 2.2
(l:vel-lim), the weight function (eq:num-part) and Theorem 2.1 (t:life-time) with the
sentences of its proof: jams, their basins of attraction and life-times on the line."""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from math import ceil

from blank_traffic.paper.claims import (
    Claim,
    Domain,
    Instance,
    Variant,
    theorem_2_1_path,
)
from blank_traffic.spec import (
    Config,
    lifetime,
    n_particles,
    signed_step,
    step,
    travel,
    w,
    weight,
)

from .common import (
    A_SMALL_V2,
    A_WIDE,
    ADDED,
    HALF,
    JAM_FORM,
    LINE,
    LINE_FORM,
    OFF_BY_ONE,
    ONE,
    RING_AND_LINE,
    RING_FORM,
    STRONGER,
    THIRD,
    V1,
    V12,
    F,
    at,
    basin,
    basin_inside,
    basin_weight,
    both,
    grid_checks,
    history,
    jam_of,
    line_domain,
    lives_a_step,
    members,
    negative_velocity,
    particle_behind,
    signed_ok,
    some_particle_moves,
    two_particles,
    with_sensitivity,
)


def theorem_2_1(cond: str) -> Callable[[Instance], bool]:
    """(e:life-time) tau(J) = W(BA(J)), BA by the reading ``cond``."""

    def holds(inst: Instance) -> bool:
        n, m = jam_of(inst)
        return lifetime(inst.config, n, m, inst.a) == basin_weight(inst.config, n, m, inst.a, cond)

    holds.__name__ = f"theorem_2_1_{cond}"
    return holds


def segment_count(x: Config, lo: int, hi: int, boundary: str) -> int:
    """N_p(x[lo, hi]); on a ring the sites are read modulo the period."""
    if boundary == "ring":
        return sum(1 for i in range(lo, hi + 1) if x[i % len(x)] >= 0)
    return n_particles(x, lo, hi)


def mass_conserved(constant: int) -> Callable[[Instance], bool]:
    """(eq:mass-cons) |N_p(x[lo, hi]) - N_p((T x)[lo, hi])| <= constant for every segment:
    on the line every [lo, hi] with -1 <= lo <= hi <= len(T x); on a ring every segment
    shorter than the period."""

    def holds(inst: Instance) -> bool:
        x = inst.config
        y = step(x, inst.a, inst.v, inst.boundary)
        if inst.boundary == "ring":
            pairs = [(lo, lo + d) for lo in range(len(x)) for d in range(len(x) - 1)]
        else:
            pairs = [(lo, hi) for lo in range(-1, len(y) + 1) for hi in range(lo, len(y) + 1)]
        return all(
            abs(segment_count(x, lo, hi, inst.boundary) - segment_count(y, lo, hi, inst.boundary))
            <= constant
            for lo, hi in pairs
        )

    holds.__name__ = f"mass_conserved_{constant}"
    return holds


def num_part(inst: Instance) -> bool:
    """(eq:num-part) N_p(x[k, m]) = ceil(W(x[k, m]) / w) for every k <= m, m the jam's leader
    (k from -1 to m on the line)."""
    _, m = jam_of(inst)
    ww = w(0, inst.a)
    return all(
        n_particles(inst.config, k, m) == ceil(F(weight(inst.config, k, m, inst.a), ww))
        for k in range(-1, m + 1)
    )


def vel_lim(bound: Callable[[Fraction, Fraction], Fraction]) -> Callable[[Instance], bool]:
    """Lemma 2.2: for neighbours i_- < i_+ and every t <= H, with H = 2 (len(x) + ceil(v/a)),
    0 <= (i_+ + L(x, i_+, t)) - (i_- + L(x, i_-, t)) <= i_+ - i_- + bound(a, v); L summed
    step by step (spec.travel of one step from each state of the orbit)."""
    from blank_traffic.spec import orbit

    def holds(inst: Instance) -> bool:
        x = inst.config
        sites = [i for i, xi in enumerate(x) if xi >= 0]
        extra = bound(inst.a, inst.v)
        horizon = 2 * (len(x) + ceil(inst.v / inst.a))
        covered = [0] * len(sites)
        for state in orbit(x, inst.a, inst.v, horizon - 1, "line"):
            covered = [
                c + d
                for c, d in zip(covered, travel(state, inst.a, inst.v, 1, "line"), strict=True)
            ]
            for r in range(len(sites) - 1):
                gap = (sites[r + 1] + covered[r + 1]) - (sites[r] + covered[r])
                if not 0 <= gap <= sites[r + 1] - sites[r] + extra:
                    return False
        return True

    return holds


def jam_one_change(inst: Instance) -> bool:
    """Section 2: "only one such change at a time might happen ... a jam cannot split",
    read as: in each step of the jam's life at most one particle leaves (the leader), at most
    one joins, and every other particle of J(t) is in J(t+1)."""
    hist = history(inst)
    for (s0, j0), (s1, j1) in zip(hist, hist[1:], strict=False):
        before, after = members(s0, j0), members(s1, j1)
        left, joined = before - after, after - before
        if len(joined) > 1 or left - {max(before)}:
            return False
    return True


def jam_one_change_strict(inst: Instance) -> bool:
    """The same sentence read strictly: a leader leaving and a particle joining never happen
    in the same step."""
    hist = history(inst)
    for (s0, j0), (s1, j1) in zip(hist, hist[1:], strict=False):
        before, after = members(s0, j0), members(s1, j1)
        if (before - after) and (after - before):
            return False
    return True


def ba_first_hole(inst: Instance) -> bool:
    """Proof of Theorem 2.1: "if k < m then the first site k of x[k, m] is occupied by a
    hole" (k from (eq:life-time-h), (eq:life-cond); no claim when k = -infinity)."""
    n, m = jam_of(inst)
    k = basin(inst.config, n, m, inst.a, "printed")
    return k is None or k == m or at(inst.config, k) < 0


def ba_moves(cond: str, what: str, by: int = 1) -> Callable[[Instance], bool]:
    """Proof of Theorem 2.1, one step of the jam's life (J(1) not empty): ``what`` "shift":
    "the left boundary of the BA is shifted by 1 position to the right" (k(1) = k + 1, both
    finite); "weight": "the weight of the BA decreases by 1" (W(BA(J(1))) = W(BA(J)) - 1,
    left tails weighed as in the footnote).  ``by``: the 1 of both sentences (a variant
    changes it)."""

    def holds(inst: Instance) -> bool:
        hist = history(inst, 1)
        if len(hist) < 2:
            return True
        (x0, (n0, m0)), (x1, (n1, m1)) = hist[0], hist[1]
        if what == "weight":
            return (
                basin_weight(x1, n1, m1, inst.a, cond)
                == basin_weight(x0, n0, m0, inst.a, cond) - by
            )
        k0, k1 = basin(x0, n0, m0, inst.a, cond), basin(x1, n1, m1, inst.a, cond)
        return k0 is None or k1 is None or k1 == k0 + by

    holds.__name__ = f"ba_{what}_{cond}"
    return holds


def life_cond_automatic(inst: Instance, cases: tuple[int, ...] = (1, 2)) -> bool:
    """Proof of Theorem 2.1: "once we have found the solution ... for all subsequent time steps
    the inequalities (eq:life-cond) will be satisfied automatically": with k the printed
    basin (finite), x(t)_{k + t - i} < 1 - i a, i = 1, 2 (``cases``), at every t of the
    jam's life."""
    n, m = jam_of(inst)
    k = basin(inst.config, n, m, inst.a, "printed")
    if k is None:
        return True
    return all(
        at(state, k + t - i) < 1 - i * inst.a
        for t, (state, _) in enumerate(history(inst))
        for i in cases
    )


def signed_mass(inst: Instance, bound: int = 2) -> bool:
    """(eq:mass-cons) with velocities of both signs: every segment [lo, hi] of the sites
    involved changes its number of particles by at most 2 (``bound``) in one step."""
    before = inst.particles or ()
    after = signed_step(before, inst.a, inst.v, "figure")
    sites = [i for i, _ in before] + [i for i, _ in after]
    lo_all, hi_all = min(sites, default=0) - 1, max(sites, default=0) + 1

    def count(c: tuple[tuple[int, Fraction], ...], lo: int, hi: int) -> int:
        return sum(1 for i, _ in c if lo <= i <= hi)

    return all(
        abs(count(before, lo, hi) - count(after, lo, hi)) <= bound
        for lo in range(lo_all, hi_all + 1)
        for hi in range(lo, hi_all + 1)
    )


THM_2_1 = (
    "Let v = 1, a <= 1 and let J(0) := x[n, m] with n <= m be a jam. Then its basin of "
    "attraction BA(x[n, m]) is the minimal segment x[k, m], k <= n <= m for which relations "
    "(eq:life-time-h) N_h(x[k, m]) + 1 = W(x[k, m]), (eq:life-cond) x_{k-i} < 1 - ia, i = 1, 2 "
    "hold true ... Moreover, (e:life-time) tau(J) = W(BA(J))"
)


# the variants' predicates


def theorem_2_1_plus_one(cond: str) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        n, m = jam_of(inst)
        return (
            lifetime(inst.config, n, m, inst.a) == basin_weight(inst.config, n, m, inst.a, cond) + 1
        )

    return holds


def num_part_floor(inst: Instance) -> bool:
    _, m = jam_of(inst)
    ww = w(0, inst.a)
    return all(
        n_particles(inst.config, k, m) == weight(inst.config, k, m, inst.a) // ww
        for k in range(-1, m + 1)
    )


def jam_never_changes(inst: Instance) -> bool:
    hist = history(inst)
    return all(
        members(s0, j0) == members(s1, j1)
        for (s0, j0), (s1, j1) in zip(hist, hist[1:], strict=False)
    )


def ba_first_two_holes(inst: Instance) -> bool:
    n, m = jam_of(inst)
    k = basin(inst.config, n, m, inst.a, "printed")
    return k is None or k == m or (at(inst.config, k) < 0 and at(inst.config, k + 1) < 0)


CLAIMS: tuple[Claim, ...] = (
    Claim(
        id="mass-conservation",
        label="(eq:mass-cons), Lemma 2.1 (l:inv-den)",
        sentence="For any n, m we have |N_p(x[-n, m]) - N_p((T x)[-n, m])| <= 2",
        finite_form=(
            f"{LINE_FORM}: every segment [lo, hi] with -1 <= lo <= hi <= len(T x); {RING_FORM}: "
            "every segment shorter than the period"
        ),
        domain=Domain(boundaries=RING_AND_LINE, a_values=A_SMALL_V2, v_values=V12, max_sites=4),
        holds=mass_conserved(2),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("mass-conservation",),
    ),
    Claim(
        id="mass-conservation:sharp",
        label="(eq:mass-cons), footnote",
        sentence=(
            "If only nonnegative velocities are considered 1 (instead of 2) would suffice in the "
            "inequality (eq:mass-cons)"
        ),
        finite_form=f"as mass-conservation, with the constant 1 ({LINE_FORM}; {RING_FORM})",
        domain=Domain(boundaries=RING_AND_LINE, a_values=A_SMALL_V2, v_values=V12, max_sites=4),
        holds=mass_conserved(1),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("mass-conservation:sharp",),
    ),
    Claim(
        id="vel-lim",
        label="Lemma 2.2 (l:vel-lim), proof",
        sentence="0 <= (i_+ + L(x, i_+, t)) - (i_- + L(x, i_-, t)) <= i_+ - i_- + w v",
        finite_form=f"{LINE_FORM}; every pair of neighbours, every t <= 2 (len(x) + ceil(v/a))",
        domain=line_domain(A_SMALL_V2, V12, 4, a_ok=lambda a: True, v_ok=lambda v: True, jam=False),
        holds=vel_lim(lambda a, v: w(0, a) * v),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("vel-lim", "vel-lim:v=1"),
    ),
    Claim(
        id="vel-lim-corrected",
        label="Lemma 2.2 (l:vel-lim), w v replaced by ceil(v/a) v (docs/ERRATA.md E10)",
        sentence="0 <= (i_+ + L(x, i_+, t)) - (i_- + L(x, i_-, t)) <= i_+ - i_- + w v, with "
        "ceil(v/a) v in place of w v",
        finite_form=f"{LINE_FORM}; every pair of neighbours, every t <= 2 (len(x) + ceil(v/a))",
        domain=line_domain(A_SMALL_V2, V12, 4, a_ok=lambda a: True, v_ok=lambda v: True, jam=False),
        holds=vel_lim(lambda a, v: ceil(v / a) * v),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("vel-lim-corrected",),
    ),
    Claim(
        id="num-part",
        label="(eq:num-part)",
        sentence="From the definition of the weight function it follows that for k <= m we have "
        "N_p(x[k, m]) = ceil(W(x[k, m])/w).",
        finite_form=f"{JAM_FORM}; every k from -1 to m, m the jam's leader (docs/ERRATA.md E12)",
        domain=line_domain(A_WIDE, V1, 5, a_ok=lambda a: True),
        holds=num_part,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("num-part",),
    ),
    Claim(
        id="thm-2.1",
        label="Theorem 2.1 (t:life-time), (eq:life-time-h), (eq:life-cond), (e:life-time)",
        sentence=THM_2_1,
        finite_form=f"{JAM_FORM}; for k = -infinity BA is the left tail, W(x[0, m])",
        domain=line_domain(max_sites=8),
        holds=theorem_2_1("printed"),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("thm-2.1", "thm-2.1:a<1", "thm-2.1:a<1/2", *grid_checks("thm-2.1")),
        batch=theorem_2_1_path("printed"),
    ),
    Claim(
        id="thm-2.1-shifted-cond",
        label="Theorem 2.1 with (eq:life-cond) shifted: x_{k-1} < 1 - a, x_{k-2} < 1",
        sentence=THM_2_1 + " [with x_{k-1} < 1 - a, x_{k-2} < 1 in place of (eq:life-cond)]",
        finite_form=f"{JAM_FORM}; for k = -infinity BA is the left tail, W(x[0, m])",
        domain=line_domain(max_sites=8),
        holds=theorem_2_1("shifted"),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("thm-2.1-shifted-cond", "thm-2.1-shifted-cond:a<1/2"),
        batch=theorem_2_1_path("shifted"),
    ),
    Claim(
        id="thm-2.1-corrected",
        label="Theorem 2.1 corrected (docs/ERRATA.md E7): basin from late arrival",
        sentence=(
            "tau(J) = W(x[k, m]), k the largest particle site k <= n whose nearest particle q < k "
            "arrives late, N_h(x[q, m]) + w(x_q) > W(x[k, m])"
        ),
        finite_form=JAM_FORM,
        domain=line_domain(max_sites=5),
        holds=theorem_2_1("corrected"),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("thm-2.1-corrected", *grid_checks("thm-2.1-corrected")),
        batch=theorem_2_1_path("corrected"),
    ),
    Claim(
        id="jam-one-change",
        label="Section 2, after (e:jam-def2)",
        sentence="However, only one such change at a time might happen, and, in particular, a jam "
        "cannot split into several new jams.",
        finite_form=(
            f"{JAM_FORM}; read as: per step at most the leader leaves J(t), at most one particle "
            "joins, every other particle of J(t) stays in J(t+1)"
        ),
        domain=line_domain(),
        holds=jam_one_change,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="jam-one-change:strict",
        label="Section 2, after (e:jam-def2), strict reading",
        sentence="However, only one such change at a time might happen",
        finite_form=(
            f"{JAM_FORM}; read strictly: the leader leaving and a particle joining never happen in "
            "the same step"
        ),
        domain=line_domain(),
        holds=jam_one_change_strict,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="ba-first-hole",
        label="Theorem 2.1, proof",
        sentence=(
            "Thus if k < m then the first site k of x[k, m] is occupied by a hole (i.e. x_k < 0)"
        ),
        finite_form=f"{JAM_FORM}; k by (eq:life-time-h), (eq:life-cond) as printed, when finite",
        domain=line_domain(),
        holds=ba_first_hole,
        engines=("exhaustive", "random"),
    ),
    *(
        Claim(
            id=f"ba-{what}:{cond}",
            label="Theorem 2.1, proof" + ("" if cond == "printed" else f" ({cond} basin)"),
            sentence={
                "shift": "the left boundary of the BA is shifted by 1 position to the right",
                "weight": "since after each iteration of the map T the weight of the BA "
                "decreases by 1",
            }[what],
            finite_form=f"{JAM_FORM}; one step of the jam's life (J(1) not empty), BA by the "
            f"{cond} reading of Theorem 2.1"
            + ("; both ends finite" if what == "shift" else "; left tails as the footnote"),
            domain=line_domain(),
            holds=ba_moves(cond, what),
            engines=("exhaustive", "random", *(("symbolic",) if checks else ())),
            symbolic=checks,
        )
        for what, cond, checks in (
            ("shift", "printed", ()),
            ("weight", "printed", ()),
            ("weight", "corrected", grid_checks("ba-weight:corrected")),
        )
    ),
    Claim(
        id="life-cond-automatic",
        label="Theorem 2.1, proof",
        sentence="Note also that once we have found the solution to the system (eq:life-time-h), "
        "(eq:life-cond) then for all subsequent time steps the inequalities (eq:life-cond) "
        "will be satisfied automatically",
        finite_form=(
            f"{JAM_FORM}; with k the printed basin (finite): x(t)_{{k+t-i}} < 1 - i a, i = 1, 2, "
            "at every t of the jam's life"
        ),
        domain=line_domain(),
        holds=life_cond_automatic,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="mass-conservation:signed",
        label="(eq:mass-cons), footnote: velocities of both signs",
        sentence=(
            "but in order to be valid in the original setting with velocities of both signs we put "
            "2 here"
        ),
        finite_form=(
            "signed configurations (spec.signed_step, reading 'figure'); every segment of the "
            "sites involved changes its number of particles by at most 2"
        ),
        domain=Domain(
            boundaries=LINE,
            a_values=(HALF, THIRD, ONE),
            v_values=V1,
            max_sites=2,
            signed=True,
            instance_ok=signed_ok,
        ),
        holds=signed_mass,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("mass-conservation:signed",),
    ),
)

#: claim id -> (nonvacuous, variant)
SENSITIVITY: dict[str, tuple[Callable[[Instance], bool], Variant]] = {
    "mass-conservation": (
        some_particle_moves,
        Variant(
            name="bound-0",
            kind=OFF_BY_ONE,
            text="the bound 2 replaced by 0 (the sharp bound 1 holds: mass-conservation:sharp)",
            holds=mass_conserved(0),
        ),
    ),
    "mass-conservation:sharp": (
        some_particle_moves,
        Variant(
            name="bound-0",
            kind=OFF_BY_ONE,
            text="the bound 1 replaced by 0",
            holds=mass_conserved(0),
        ),
    ),
    "vel-lim": (
        two_particles,
        Variant(
            name="bound-1",
            kind=OFF_BY_ONE,
            text="w v replaced by w v - 1",
            holds=vel_lim(lambda a, v: w(0, a) * v - 1),
        ),
    ),
    "vel-lim-corrected": (
        two_particles,
        Variant(
            name="bound-1",
            kind=OFF_BY_ONE,
            text="ceil(v/a) v replaced by ceil(v/a) v - 1",
            holds=vel_lim(lambda a, v: ceil(v / a) * v - 1),
        ),
    ),
    "num-part": (
        lambda i: n_particles(i.config, 0, jam_of(i)[1]) >= 2,
        Variant(
            name="floor",
            kind=OFF_BY_ONE,
            text="ceil(W/w) replaced by floor(W/w)",
            holds=num_part_floor,
        ),
    ),
    **{
        cid: (
            particle_behind,
            Variant(
                name="tau+1",
                kind=OFF_BY_ONE,
                text="tau(J) = W(BA(J)) + 1",
                holds=theorem_2_1_plus_one(cond),
            ),
        )
        for cid, cond in (
            ("thm-2.1", "printed"),
            ("thm-2.1-shifted-cond", "shifted"),
            ("thm-2.1-corrected", "corrected"),
        )
    },
    "jam-one-change": (
        lives_a_step,
        Variant(
            name="strict",
            kind=STRONGER,
            text="the leader leaving and a particle joining never happen in "
            "the same step (jam-one-change:strict, docs/ERRATA.md E15)",
            holds=jam_one_change_strict,
        ),
    ),
    "jam-one-change:strict": (
        lives_a_step,
        Variant(
            name="no-change",
            kind=STRONGER,
            text="no particle leaves or joins in any step",
            holds=jam_never_changes,
        ),
    ),
    "ba-first-hole": (
        basin_inside,
        Variant(
            name="two-holes",
            kind=OFF_BY_ONE,
            text="the first two sites k, k + 1 of x[k, m] are holes",
            holds=ba_first_two_holes,
        ),
    ),
    "ba-shift:printed": (
        both(lives_a_step, basin_inside),
        Variant(
            name="shift-2",
            kind=OFF_BY_ONE,
            text="shifted by 2 positions",
            holds=ba_moves("printed", "shift", 2),
        ),
    ),
    "ba-weight:printed": (
        lives_a_step,
        Variant(
            name="weight-2",
            kind=OFF_BY_ONE,
            text="the weight decreases by 2",
            holds=ba_moves("printed", "weight", 2),
        ),
    ),
    "ba-weight:corrected": (
        lives_a_step,
        Variant(
            name="weight-2",
            kind=OFF_BY_ONE,
            text="the weight decreases by 2",
            holds=ba_moves("corrected", "weight", 2),
        ),
    ),
    "life-cond-automatic": (
        both(lives_a_step, basin_inside),
        Variant(
            name="i<=3",
            kind=ADDED,
            text="the inequalities for i = 1, 2, 3",
            holds=lambda i: life_cond_automatic(i, (1, 2, 3)),
        ),
    ),
    "mass-conservation:signed": (
        negative_velocity,
        Variant(
            name="bound-1",
            kind=OFF_BY_ONE,
            text="the bound 2 replaced by 1 (the nonnegative case's)",
            holds=lambda i: signed_mass(i, 1),
        ),
    ),
}
CLAIMS = with_sensitivity(CLAIMS, SENSITIVITY)
