"""The registry of formal checks: id, the paper's label, the domain, the bound, and how to
decide it.  Expected verdicts and bounds are recorded in proofs/manifest.json."""

from __future__ import annotations

from fractions import Fraction

from blank_traffic.paper.claims import GRID_A

from . import algebra, automata, dynamics, lifetimes
from .verdicts import PROVED, REFUTED, UNKNOWN, Budget, Check, Outcome

Z = "all of Z by locality"

#: Window lengths (sites) per w = ceil(1/a) for Theorem 2.1 and its correction.
THEOREM_SEARCH = {1: 4, 2: 4, 3: 4, 4: 4}
THEOREM_SEARCH_BELOW_1 = {2: 4, 3: 4, 4: 4}
THEOREM_SEARCH_BELOW_HALF = {3: 4, 4: 4}
CORRECTED = {1: 8, 2: 8, 3: 8, 4: 6, 5: 5}
SHIFTED = {1: 8, 2: 8}
SHIFTED_BELOW_HALF = {3: 4, 4: 4}
#: Particles in the windows of the mass-conservation cross-checks.
MASS_WINDOW, SIGNED_MASS_WINDOW = 4, 6


def window_bound(lengths: dict[int, int]) -> str:
    """The bound of a Theorem 2.1 check, written from the window lengths it queries, so
    that the manifest sees any change to them: one length for every w = ceil(1/a), or
    groups of consecutive w with their length."""
    ws = sorted(lengths)
    if len(set(lengths.values())) == 1:
        return f"windows <= {lengths[ws[0]]} sites, ceil(1/a) in {ws[0]}..{ws[-1]}"
    groups: list[list[int]] = []  # [length, largest w with it]
    for w in ws:
        if groups and groups[-1][0] == lengths[w]:
            groups[-1][1] = w
        else:
            groups.append([lengths[w], w])
    parts = [
        f"<= {length}{' sites' if i == 0 else ''} for a >= 1/{w}"
        for i, (length, w) in enumerate(groups)
    ]
    return "windows " + ", ".join(parts)


def theorem_bounds(lengths: dict[int, int]) -> dict:
    """The structured bound of a Theorem 2.1 check: window sites per w = ceil(1/a)."""
    return {
        "window_sites": {str(w): n for w, n in sorted(lengths.items())},
        "w_range": [min(lengths), max(lengths)],
        "v_values": ["1"],
    }


def locality(particles: tuple[int, int] | None, v_values: tuple[int, ...] = (1, 2, 3)) -> dict:
    """The structured bound of a check by locality: windows of ``particles`` particles."""
    out: dict = {"by_locality": True, "v_values": [str(v) for v in v_values]}
    if particles is not None:
        out["particles"] = list(particles)
    return out


def vel_lim_check(
    ident: str,
    label: str,
    domain: str,
    vs: tuple[int, ...],
    corrected: bool,
    sizes: int,
    steps: int,
    w_max: int,
) -> Check:
    """A Lemma 2.2 check whose bound is written from the parameters it runs with."""
    return Check(
        ident,
        label,
        domain,
        f"2-{sizes} particles, t <= {steps}",
        dynamics.vel_lim(vs, corrected=corrected, sizes=sizes, steps=steps, w_max=w_max),
        {
            "particles": [2, sizes],
            "steps": steps,
            "v_values": [str(v) for v in vs],
            "w_range": [1, w_max],
        },
    )


def sharp_mass(budget: Budget) -> Outcome:
    """The footnote to (eq:mass-cons): the constant 1 suffices for nonnegative velocities,
    and it is sharp: x = "1" on the line (a = v = 1) has N_p(x[1, 1]) = 0 and
    N_p((Tx)[1, 1]) = 1 (spec.step)."""
    from blank_traffic.spec import n_particles, parse, step

    x = parse("1", 1)
    attained = abs(n_particles(step(x, 1, 1, "line"), 1, 1) - n_particles(x, 1, 1)) == 1
    outcome = dynamics.mass_conservation(1, MASS_WINDOW)(budget)
    if outcome.verdict == PROVED and not attained:
        return Outcome(UNKNOWN)
    return outcome


def signed_mass(budget: Budget) -> Outcome:
    """(eq:mass-cons) with velocities of both signs (the footnote's setting), figure reading:
    the constant 2 holds on the windows checked, and 2 is attained (the constant 1 is
    refuted there, so the footnote is right that 1 would not do)."""
    outcome = dynamics.signed_mass_conservation("figure", 2, SIGNED_MASS_WINDOW)(budget)
    attained = dynamics.signed_mass_conservation("figure", 1, 2)(budget)
    if attained.verdict != REFUTED or not signed_mass_change_exceeds_one(attained.counterexample):
        return Outcome(UNKNOWN)
    return outcome


def signed_mass_change_exceeds_one(example: dict | None) -> bool:
    """The spec replays z3's witness for "2 attained": one step of the figure reading
    changes N_p of the witness's segment [lo, hi] by more than 1."""
    from blank_traffic.spec import signed_step

    if example is None:
        return False
    particles = [(int(i), Fraction(x)) for i, x in example["config"]]
    lo, hi = example["segment"]
    after = signed_step(particles, example["a"], example["v"], "figure")
    inside = [sum(1 for i, _ in c if lo <= i <= hi) for c in (particles, after)]
    return abs(inside[1] - inside[0]) > 1


#: The bound of the every-length checks (proofs/automata.py, docs/PROOFS.md).
GRID_BOUND = "every window length: the product automaton explored completely"


def grid_bounds(a: str) -> dict:
    """The structured bound of an every-length check: all lengths, one a, its grid."""
    q = Fraction(a).denominator
    return {"lengths": "all", "a": a, "velocities": f"grid 1/{q}", "v_values": ["1"]}


def grid_checks() -> tuple[Check, ...]:
    """Per a of paper.claims.GRID_A: the lemma and the corrected Theorem 2.1 (proved, with a
    certificate) and the printed Theorem 2.1 (refuted by the shortest violating word)."""
    out = []
    for a in GRID_A:
        domain = (
            f"jams on the line, v = 1, a = {a}, velocities multiples of 1/{Fraction(a).denominator}"
        )
        out += [
            Check(
                f"ba-weight:corrected:grid-a={a}",
                "Theorem 2.1, proof, corrected basin: W(BA(J(1))) = W(BA(J)) - 1, J dies at W = 1",
                domain,
                f"{GRID_BOUND}; certificate",
                automata.lemma_check(f"ba-weight:corrected:grid-a={a}", a),
                grid_bounds(a),
            ),
            Check(
                f"thm-2.1-corrected:grid-a={a}",
                "Theorem 2.1 corrected (late arrival), from the lemma by induction on tau",
                domain,
                f"{GRID_BOUND}; the lemma's certificate re-checked",
                automata.theorem_check(f"thm-2.1-corrected:grid-a={a}", a),
                grid_bounds(a),
            ),
            Check(
                f"thm-2.1:grid-a={a}",
                "Theorem 2.1 (t:life-time) as printed, against the proved corrected basin",
                domain,
                f"{GRID_BOUND}; least shortest violating word",
                automata.printed_theorem_check(a),
                grid_bounds(a),
            ),
        ]
    return tuple(out)


CHECKS: tuple[Check, ...] = (
    Check(
        "adm-preservation",
        "(e:adm-pos), (e:maps): T X in X",
        "configurations on Z, real velocities in [0, v], real a > 0, v in {1, 2, 3}",
        f"{Z}: windows of 1-3 particles, sites symbolic",
        dynamics.adm_preservation,
        locality((1, 3)),
    ),
    Check(
        "order-and-collision",
        "(e:maps) sigma",
        "admissible configurations on Z, real velocities in [0, v], v in {1, 2, 3}",
        f"{Z}: pairs of neighbours, sites symbolic",
        dynamics.order_and_collision,
        locality((2, 2)),
    ),
    *(
        Check(
            f"signed-adm-preservation:{reading}",
            "(e:adm) after (e:dyn-adm1)-(e:adm-cor2)",
            f"signed configurations on Z, {reading} reading, real a > 0, v in {{1, 2, 3}}",
            f"{Z}: windows of 1-4 particles, sites symbolic",
            dynamics.signed_adm_preservation(reading),
            locality((1, 4)),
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
            locality((2, 2)),
        )
        for reading in ("literal", "figure")
    ),
    Check(
        "mass-conservation",
        "(eq:mass-cons), Lemma 2.1",
        "configurations on Z, segments [-n, m], real a > 0, v in {1, 2, 3}",
        f"{Z}: pair lemmas; cross-check on windows of 1-{MASS_WINDOW} particles",
        dynamics.mass_conservation(2, MASS_WINDOW),
        locality((1, MASS_WINDOW)),
    ),
    Check(
        "mass-conservation:sharp",
        "(eq:mass-cons), footnote: constant 1",
        "configurations on Z (nonnegative velocities), real a > 0, v in {1, 2, 3}",
        f"{Z}: pair lemmas; cross-check on windows of 1-{MASS_WINDOW} particles; 1 attained",
        sharp_mass,
        locality((1, MASS_WINDOW)),
    ),
    Check(
        "mass-conservation:signed",
        "(eq:mass-cons), footnote: velocities of both signs",
        "signed configurations, figure reading, segments [lo, hi], real a > 0, v in {1, 2, 3}",
        f"windows of 1-{SIGNED_MASS_WINDOW} particles, sites symbolic; 2 attained",
        signed_mass,
        {"particles": [1, SIGNED_MASS_WINDOW], "v_values": ["1", "2", "3"]},
    ),
    vel_lim_check(
        "vel-lim",
        "Lemma 2.2 (l:vel-lim)",
        "line windows, real velocities, v in {1, 2, 3}, a with ceil(1/a) <= 3",
        (1, 2, 3),
        corrected=False,
        sizes=3,
        steps=6,
        w_max=3,
    ),
    vel_lim_check(
        "vel-lim:v=1",
        "Lemma 2.2 (l:vel-lim), v = 1",
        "line windows, real velocities, v = 1, a with ceil(1/a) <= 4",
        (1,),
        corrected=False,
        sizes=4,
        steps=8,
        w_max=4,
    ),
    vel_lim_check(
        "vel-lim-corrected",
        "Lemma 2.2 (l:vel-lim), w v replaced by ceil(v/a) v",
        "line windows, real velocities, v in {1, 2, 3}, a with ceil(v/a) <= 4",
        (1, 2, 3),
        corrected=True,
        sizes=3,
        steps=8,
        w_max=4,
    ),
    Check(
        "thm-2.1",
        "Theorem 2.1 (t:life-time), (eq:life-time-h), (eq:life-cond), (e:life-time)",
        "jams ending a line window, v = 1, real velocities, real a in [1/4, 1]",
        window_bound(THEOREM_SEARCH),
        lifetimes.theorem_2_1(THEOREM_SEARCH),
        theorem_bounds(THEOREM_SEARCH),
    ),
    Check(
        "thm-2.1:a<1",
        "Theorem 2.1 (t:life-time) for a < 1",
        "jams ending a line window, v = 1, real velocities, real a in [1/4, 1)",
        window_bound(THEOREM_SEARCH_BELOW_1),
        lifetimes.theorem_2_1(THEOREM_SEARCH_BELOW_1),
        theorem_bounds(THEOREM_SEARCH_BELOW_1),
    ),
    Check(
        "thm-2.1:a<1/2",
        "Theorem 2.1 (t:life-time) for a < 1/2",
        "jams ending a line window, v = 1, real velocities, real a in [1/4, 1/2)",
        window_bound(THEOREM_SEARCH_BELOW_HALF),
        lifetimes.theorem_2_1(THEOREM_SEARCH_BELOW_HALF),
        theorem_bounds(THEOREM_SEARCH_BELOW_HALF),
    ),
    Check(
        "thm-2.1-corrected",
        "Theorem 2.1 corrected: basin from late arrival, not (eq:life-time-h), (eq:life-cond)",
        "jams ending a line window, v = 1, real velocities, real a in [1/5, 1]",
        window_bound(CORRECTED),
        lifetimes.theorem_2_1(CORRECTED, claim="corrected", nice=False),
        theorem_bounds(CORRECTED),
    ),
    Check(
        "thm-2.1-shifted-cond",
        "Theorem 2.1 with (eq:life-cond) shifted: x_{k-1} < 1 - a, x_{k-2} < 1",
        "jams ending a line window, v = 1, real velocities, real a in [1/2, 1]",
        window_bound(SHIFTED),
        lifetimes.theorem_2_1(SHIFTED, claim="shifted", nice=False),
        theorem_bounds(SHIFTED),
    ),
    Check(
        "thm-2.1-shifted-cond:a<1/2",
        "Theorem 2.1 with (eq:life-cond) shifted, a < 1/2",
        "jams ending a line window, v = 1, real velocities, real a in [1/4, 1/2)",
        window_bound(SHIFTED_BELOW_HALF),
        lifetimes.theorem_2_1(SHIFTED_BELOW_HALF, claim="shifted"),
        theorem_bounds(SHIFTED_BELOW_HALF),
    ),
    Check(
        "num-part",
        "(eq:num-part)",
        "segments x[k, m] with m a jam's leader, integers N >= 0, w >= 1, real a > 0",
        "none",
        algebra.num_part,
        {"symbolic_integers": True},
    ),
    Check(
        "fd-branches",
        "(e:00), Lemma 3.1, Fig. 3",
        "real v > 0, w >= 1",
        "none",
        algebra.fd_branches,
        {"symbolic_integers": True},
    ),
    Check(
        "thm-4.1-count",
        "Theorem 4.1 (t:instability), proof: N = W + [W/w] = w M + M vs (eq:life-time)",
        "basins of jams led by a particle of velocity 0, integers w, M >= 1",
        "none",
        algebra.theorem_4_1_count,
        {"symbolic_integers": True},
    ),
    *grid_checks(),
)

BY_ID = {check.id: check for check in CHECKS}
