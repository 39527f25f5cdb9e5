"""The registry of formal checks: id, the paper's label, the domain, the bound, and how to
decide it.  Expected verdicts and bounds are recorded in proofs/manifest.json."""

from __future__ import annotations

from . import algebra, dynamics, lifetimes
from .verdicts import PROVED, REFUTED, UNKNOWN, Budget, Check, Outcome

Z = "all of Z by locality"

#: Window lengths (sites) per w = ceil(1/a) for Theorem 2.1 and its correction.
THEOREM_SEARCH = {1: 4, 2: 4, 3: 4, 4: 4}
THEOREM_SEARCH_BELOW_1 = {2: 4, 3: 4, 4: 4}
THEOREM_SEARCH_BELOW_HALF = {3: 4, 4: 4}
CORRECTED = {1: 8, 2: 8, 3: 8, 4: 6, 5: 5}
SHIFTED = {1: 8, 2: 8}
SHIFTED_BELOW_HALF = {3: 4, 4: 4}


def sharp_mass(budget: Budget) -> Outcome:
    """The footnote to (eq:mass-cons): the constant 1 suffices for nonnegative velocities,
    and it is sharp: x = "1" on the line (a = v = 1) has N_p(x[1, 1]) = 0 and
    N_p((Tx)[1, 1]) = 1 (spec.step)."""
    from blank_traffic.spec import n_particles, parse, step

    x = parse("1", 1)
    attained = abs(n_particles(step(x, 1, 1, "line"), 1, 1) - n_particles(x, 1, 1)) == 1
    outcome = dynamics.mass_conservation(1)(budget)
    if outcome.verdict == PROVED and not attained:
        return Outcome(UNKNOWN)
    return outcome


def signed_mass(budget: Budget) -> Outcome:
    """(eq:mass-cons) with velocities of both signs (the footnote's setting), figure reading:
    the constant 2 holds on the windows checked, and 2 is attained (the constant 1 is
    refuted there, so the footnote is right that 1 would not do)."""
    outcome = dynamics.signed_mass_conservation("figure", 2, 6)(budget)
    attained = dynamics.signed_mass_conservation("figure", 1, 2)(budget)
    if attained.verdict != REFUTED or attained.counterexample is None:
        return Outcome(UNKNOWN)
    return outcome


CHECKS: tuple[Check, ...] = (
    Check(
        "adm-preservation",
        "(e:adm-pos), (e:maps): T X in X",
        "configurations on Z, real velocities in [0, v], real a > 0, v in {1, 2, 3}",
        f"{Z}: windows of 1-3 particles, sites symbolic",
        dynamics.adm_preservation,
    ),
    Check(
        "order-and-collision",
        "(e:maps) sigma",
        "admissible configurations on Z, real velocities in [0, v], v in {1, 2, 3}",
        f"{Z}: pairs of neighbours, sites symbolic",
        dynamics.order_and_collision,
    ),
    *(
        Check(
            f"signed-adm-preservation:{reading}",
            "(e:adm) after (e:dyn-adm1)-(e:adm-cor2)",
            f"signed configurations on Z, {reading} reading, real a > 0, v in {{1, 2, 3}}",
            f"{Z}: windows of 1-4 particles, sites symbolic",
            dynamics.signed_adm_preservation(reading),
        )
        for reading in ("literal", "figure")
    ),
    *(
        Check(
            f"signed-collision:{reading}",
            "(e:dyn-adm1)",
            f"signed configurations on Z, {reading} reading, real a > 0, v in {{1, 2, 3}}",
            f"{Z}: pairs of neighbours, sites symbolic",
            dynamics.signed_collision(reading),
        )
        for reading in ("literal", "figure")
    ),
    Check(
        "mass-conservation",
        "(eq:mass-cons), Lemma 2.1",
        "configurations on Z, segments [-n, m], real a > 0, v in {1, 2, 3}",
        f"{Z}: pair lemmas; cross-check on windows of 1-4 particles",
        dynamics.mass_conservation(2),
    ),
    Check(
        "mass-conservation:sharp",
        "(eq:mass-cons), footnote: constant 1",
        "configurations on Z (nonnegative velocities), real a > 0, v in {1, 2, 3}",
        f"{Z}: pair lemmas; cross-check on windows of 1-4 particles; 1 attained",
        sharp_mass,
    ),
    Check(
        "mass-conservation:signed",
        "(eq:mass-cons), footnote: velocities of both signs",
        "signed configurations, figure reading, segments [lo, hi], real a > 0, v in {1, 2, 3}",
        "windows of 1-6 particles, sites symbolic; 2 attained",
        signed_mass,
    ),
    Check(
        "vel-lim",
        "Lemma 2.2 (l:vel-lim)",
        "line windows, real velocities, v in {1, 2, 3}, a with ceil(1/a) <= 3",
        "2-3 particles, t <= 6",
        dynamics.vel_lim((1, 2, 3), corrected=False, sizes=3, steps=6, w_max=3),
    ),
    Check(
        "vel-lim:v=1",
        "Lemma 2.2 (l:vel-lim), v = 1",
        "line windows, real velocities, v = 1, a with ceil(1/a) <= 4",
        "2-4 particles, t <= 8",
        dynamics.vel_lim((1,), corrected=False, sizes=4, steps=8, w_max=4),
    ),
    Check(
        "vel-lim-corrected",
        "Lemma 2.2 (l:vel-lim), w v replaced by ceil(v/a) v",
        "line windows, real velocities, v in {1, 2, 3}, a with ceil(v/a) <= 4",
        "2-3 particles, t <= 8",
        dynamics.vel_lim((1, 2, 3), corrected=True, sizes=3, steps=8, w_max=4),
    ),
    Check(
        "thm-2.1",
        "Theorem 2.1 (t:life-time), (eq:life-time-h), (eq:life-cond), (e:life-time)",
        "jams ending a line window, v = 1, real velocities, real a in [1/4, 1]",
        "windows <= 4 sites, ceil(1/a) in 1..4",
        lifetimes.theorem_2_1(THEOREM_SEARCH),
    ),
    Check(
        "thm-2.1:a<1",
        "Theorem 2.1 (t:life-time) for a < 1",
        "jams ending a line window, v = 1, real velocities, real a in [1/4, 1)",
        "windows <= 4 sites, ceil(1/a) in 2..4",
        lifetimes.theorem_2_1(THEOREM_SEARCH_BELOW_1),
    ),
    Check(
        "thm-2.1:a<1/2",
        "Theorem 2.1 (t:life-time) for a < 1/2",
        "jams ending a line window, v = 1, real velocities, real a in [1/4, 1/2)",
        "windows <= 4 sites, ceil(1/a) in 3..4",
        lifetimes.theorem_2_1(THEOREM_SEARCH_BELOW_HALF),
    ),
    Check(
        "thm-2.1-corrected",
        "Theorem 2.1 corrected: basin from late arrival, not (eq:life-time-h), (eq:life-cond)",
        "jams ending a line window, v = 1, real velocities, real a in [1/5, 1]",
        "windows <= 8 sites for a >= 1/3, <= 6 for a >= 1/4, <= 5 for a >= 1/5",
        lifetimes.theorem_2_1(CORRECTED, claim="corrected", nice=False),
    ),
    Check(
        "thm-2.1-shifted-cond",
        "Theorem 2.1 with (eq:life-cond) shifted: x_{k-1} < 1 - a, x_{k-2} < 1",
        "jams ending a line window, v = 1, real velocities, real a in [1/2, 1]",
        "windows <= 8 sites, ceil(1/a) in 1..2",
        lifetimes.theorem_2_1(SHIFTED, claim="shifted", nice=False),
    ),
    Check(
        "thm-2.1-shifted-cond:a<1/2",
        "Theorem 2.1 with (eq:life-cond) shifted, a < 1/2",
        "jams ending a line window, v = 1, real velocities, real a in [1/4, 1/2)",
        "windows <= 4 sites, ceil(1/a) in 3..4",
        lifetimes.theorem_2_1(SHIFTED_BELOW_HALF, claim="shifted"),
    ),
    Check(
        "num-part",
        "(eq:num-part)",
        "segments x[k, m] with m a jam's leader, integers N >= 0, w >= 1, real a > 0",
        "none",
        algebra.num_part,
    ),
    Check(
        "fd-branches",
        "(e:00), Lemma 3.1, Fig. 3",
        "real v > 0, w >= 1",
        "none",
        algebra.fd_branches,
    ),
    Check(
        "thm-4.1-count",
        "Theorem 4.1 (t:instability), proof: N = W + [W/w] = w M + M vs (eq:life-time)",
        "basins of jams led by a particle of velocity 0, integers w, M >= 1",
        "none",
        algebra.theorem_4_1_count,
    ),
)

BY_ID = {check.id: check for check in CHECKS}
