"""Section 3 (s:FD) of the paper: the fundamental diagram (e:00) on rings, Lemmas 3.1-3.3,
3.6, 3.8 and Theorem 3.1 (t:FD); "ultimately jammed" on a ring as the package docstring
defines it."""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

from blank_traffic.paper.claims import (
    Claim,
    Domain,
    Instance,
    Variant,
)
from blank_traffic.spec import (
    HOLE,
    Config,
    density,
    fundamental_diagram,
    gamma1,
    gamma2,
    lifetime,
    w,
)

from .common import (
    CYCLE_FORM,
    DROPPED,
    HALF,
    JAM_FORM,
    LINE,
    LINE_FORM,
    LOOSE,
    MOVED,
    NO_EMPTY_RING,
    NO_FULL_RING,
    OFF_BY_ONE,
    RING_ENLARGED,
    RING_ENLARGED_HOLES,
    STRONGER,
    THIRD,
    V1,
    F,
    at,
    below_one,
    both,
    has_holes_and_particles,
    has_particles,
    history,
    is_one,
    jam_of,
    line_domain,
    lower_branch,
    members,
    not_free,
    particle_behind,
    ranks,
    rho_above_gamma1,
    rho_above_gamma2,
    rho_below_gamma1,
    ring_domain,
    ring_enlarged,
    ring_velocity,
    ultimately_jammed,
    with_sensitivity,
)


def departures(inst: Instance) -> list[int]:
    """The times t at which J(t)'s leading particle leaves (J(t+1) lacks it)."""
    hist = history(inst)
    out = []
    for t, ((s0, j0), (s1, j1)) in enumerate(zip(hist, hist[1:], strict=False)):
        if max(members(s0, j0)) not in members(s1, j1):
            out.append(t)
    return out


def leader_once_per_w(inst: Instance, extra: int = 0) -> bool:
    """Proof of Lemma 3.2: "the leading particle in the jam J is becoming free exactly once per
    w time steps": while J lives, successive departures of its leader are exactly w apart
    (w + ``extra``: a variant)."""
    times = departures(inst)
    return all(b - a == w(0, inst.a) + extra for a, b in zip(times, times[1:], strict=False))


def hole_sites(state: Config, right: int) -> list[int]:
    """The holes at sites 0..right - 1 of the line, in order (holes keep their order when
    v = 1: a particle moves by at most one site, onto the hole ahead of it)."""
    return [i for i in range(right) if at(state, i) < 0]


def hole_per_w(inst: Instance, extra: int = 0) -> bool:
    """Lemma 3.2 (l:hole-per), finite form on the line, v = 1: a hole right of J(0) = x[n, m],
    from the moment it meets the particle that led J(0), moves one site left exactly once per
    w steps for as long as particles of BA(J) (spec.basin_by_dynamics) are still to pass it:
    its j-th move after the meeting is at t0 + j w for j < |BA(J)|."""
    from blank_traffic.spec import basin_by_dynamics, orbit

    n, m = jam_of(inst)
    x, a = inst.config, inst.a
    count = len(basin_by_dynamics(x, n, m, a, inst.v))
    leader = ranks(x)[m]
    horizon = lifetime(x, n, m, a, inst.v) or 0
    horizon += len(x) + w(0, a) * (count + 1) + 2
    states = orbit(x, a, inst.v, horizon, "line")
    right = len(states[-1]) + 1
    holes = [hole_sites(s, right) for s in states]
    # hole rank -> its site at each t
    pos: dict[int, list[int]] = {r: [] for r in range(len(holes[0]))}
    for hs in holes:
        for r in pos:
            pos[r].append(hs[r] if r < len(hs) else right + r)
    leader_site = [next(s for s, q in ranks(st).items() if q == leader) for st in states]
    for track in pos.values():
        if track[0] <= m:
            continue
        meet = next(
            (t for t in range(horizon) if leader_site[t + 1] == track[t] > leader_site[t]),
            None,
        )
        if meet is None:
            continue
        moves = [t for t in range(meet, horizon) if track[t + 1] < track[t]]
        period = w(0, a) + extra  # extra: a variant's off-by-one
        expected = [t for t in (meet + j * period for j in range(count)) if t < horizon]
        if moves[: len(expected)] != expected:
            return False
    return True


def fd_holds(inst: Instance) -> bool:
    """(e:00): V(x) is a value of FD(rho(x))."""
    return ring_velocity(inst) in fundamental_diagram(density(inst.config), inst.a, inst.v)


def ub_free(inst: Instance) -> bool:
    """Lemma 3.1: rho < gamma_1 -> only finite life-time jams: no jam in the eventual cycle."""
    return density(inst.config) >= gamma1(inst.a, inst.v) or not ultimately_jammed(inst)


def thm_3_1(part: str) -> Callable[[Instance], bool]:
    """Theorem 3.1 (t:FD) (a)-(d) on rings, v = 1."""

    def holds(inst: Instance) -> bool:
        rho, g1, g2 = density(inst.config), gamma1(inst.a, inst.v), gamma2(inst.v)
        vel = ring_velocity(inst)
        if part == "a":
            return rho >= g1 or vel == inst.v
        if part == "b":
            return not (rho > g1 and not ultimately_jammed(inst)) or vel == inst.v
        if part == "c":
            return not (rho > g1 and ultimately_jammed(inst)) or vel == lower_branch(inst)
        return rho <= g2 or vel == lower_branch(inst)

    holds.__name__ = f"thm_3_1_{part}"
    return holds


def vel_jammed(inst: Instance) -> bool:
    """Lemma 3.3 (l:vel-jammmed) with Reg = 0: ultimately jammed -> V = (1/rho - 1)/w."""
    return not ultimately_jammed(inst) or ring_velocity(inst) == lower_branch(inst)


def nec_in_many_jams(inst: Instance) -> bool:
    """Lemma 3.6 (l:nec-in-many-jams), second part: rho > gamma_2 -> ultimately jammed."""
    return density(inst.config) <= gamma2(inst.v) or ultimately_jammed(inst)


def lemma_3_7_construction(a: Fraction, v: Fraction, max_sites: int) -> tuple[Instance, ...]:
    """Lemma 3.8 (l:01--10): holes at sites <= 0, then blocks l_1 = 1 (particles, velocity 0),
    l_2 = w^1 (holes), l_3 = w^(1 + w) (particles), as far as l_3 <= 300 sites; the jam is
    B_3 (the window's site 0 is the paper's site 0, a hole)."""
    ww = w(0, a)
    l1, l2 = 1, ww
    l3 = ww ** (l1 + l2)
    if 1 + l1 + l2 + l3 > max_sites:
        return ()
    x = (HOLE,) + (F(0),) * l1 + (HOLE,) * l2 + (F(0),) * l3
    return (Instance(x, a, v, "line", (1 + l1 + l2, len(x) - 1)),)


def lemma_3_7(inst: Instance) -> bool:
    """ "all particles to the left of this jam lie in x[1, n_k] ... by Theorem 2.1 all these
    particles belong to the basin of attraction of this jam and hence will join it"."""
    from blank_traffic.spec import basin_by_dynamics

    n, m = jam_of(inst)
    left = {i for i in range(n) if inst.config[i] >= 0}
    return left <= set(basin_by_dynamics(inst.config, n, m, inst.a, inst.v))


def two_departures(inst: Instance) -> bool:
    return len(departures(inst)) >= 2


def holes_to_pass(inst: Instance) -> bool:
    """BA(J) holds two particles or more and a hole lies right of J: some hole must move
    twice after meeting the leader."""
    from blank_traffic.spec import basin_by_dynamics

    n, m = jam_of(inst)
    count = len(basin_by_dynamics(inst.config, n, m, inst.a, inst.v))
    return count >= 2 and any(z < 0 for z in inst.config[m + 1 :])


def fd_lower_only(inst: Instance) -> bool:
    rho = density(inst.config)
    return ring_velocity(inst) == min(inst.v, (1 / rho - 1) / w(0, inst.a))


def lower_branch_w_plus_one(inst: Instance) -> Fraction:
    return (1 / density(inst.config) - 1) / (w(0, inst.a) + 1)


def thm_3_1_variant(part: str) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        rho, g1, g2 = density(inst.config), gamma1(inst.a, inst.v), gamma2(inst.v)
        if part == "a":  # gamma_1 replaced by gamma_2
            return rho >= g2 or ring_velocity(inst) == inst.v
        if part == "b":  # conclusion strengthened: no particle below v at t = 0
            return not (rho > g1 and not ultimately_jammed(inst)) or not not_free(inst)
        if part == "c":  # w replaced by w + 1
            return not (rho > g1 and ultimately_jammed(inst)) or ring_velocity(
                inst
            ) == lower_branch_w_plus_one(inst)
        return rho < g2 or ring_velocity(inst) == lower_branch(inst)  # > made >=

    return holds


def lemma_3_8_negated(inst: Instance) -> bool:
    from blank_traffic.spec import basin_by_dynamics

    n, m = jam_of(inst)
    left = {i for i in range(n) if inst.config[i] >= 0}
    return not left & set(basin_by_dynamics(inst.config, n, m, inst.a, inst.v))


CLAIMS: tuple[Claim, ...] = (
    Claim(
        id="leader-once-per-w",
        label="Lemma 3.2 (l:hole-per), proof",
        sentence=(
            "according to the dynamics the leading particle in the jam J is becoming free exactly "
            "once per w time steps"
        ),
        finite_form=(
            f"{JAM_FORM}; while J lives, successive departures of its leader are exactly w apart"
        ),
        domain=line_domain((HALF, THIRD), a_ok=below_one),
        holds=leader_once_per_w,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="hole-per",
        label="Lemma 3.2 (l:hole-per)",
        sentence="Then each hole in x, located originally to the right of J(0), starting from the "
        "moment of time when this hole meets with the particle that was the leading one in "
        "the jam J(0) will start moving periodically by one position to the left exactly once "
        "per w time steps.",
        finite_form=f"{JAM_FORM}; 'never dissolves' read as: for as long as particles of BA(J) "
        "(spec.basin_by_dynamics) are still to pass the hole: its j-th move after the meeting "
        "is at t0 + j w, j < |BA(J)|",
        domain=line_domain((HALF, THIRD), a_ok=below_one, max_sites=4),
        holds=hole_per_w,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="fd",
        label="(e:00), Theorem 3.1 (t:FD), Fig. 3",
        sentence="the limit 'time average velocity' V(x) for an admissible regular configuration x "
        "having a density rho is described by the following multivalued function (e:00)",
        finite_form=(
            f"{CYCLE_FORM}; V(x) is one of the values of FD(rho(x)) (spec.fundamental_diagram)"
        ),
        domain=ring_domain(instance_ok=has_particles, excluded=NO_EMPTY_RING),
        holds=fd_holds,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("fd-branches",),
    ),
    Claim(
        id="ub-free",
        label="Lemma 3.1 (l:ub-free)",
        sentence=(
            "Let v = 1, a <= 1, y in X and let rho_+(y) < gamma_1 := (1 + w v)^{-1}. Then there is "
            "a configuration x in y^ in which only finite life-time jams may be present."
        ),
        finite_form=f"{CYCLE_FORM}; rho < gamma_1 implies not ultimately jammed",
        domain=ring_domain(),
        holds=ub_free,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="vel-jammed",
        label="Lemma 3.3 (l:vel-jammmed)",
        sentence="Let v = 1, a < 1, x in X and let x be an ultimately jammed configuration. Then "
        "|V_pm(x) - (1/rho_mp(x) - 1) w^{-1}| <= (1/rho_mp(x) - 1) Reg(x).",
        finite_form=f"{CYCLE_FORM}; ultimately jammed implies V = (1/rho - 1)/w",
        domain=ring_domain(
            (HALF, THIRD), a_ok=below_one, instance_ok=has_particles, excluded=NO_EMPTY_RING
        ),
        holds=vel_jammed,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="nec-in-many-jams",
        label="Lemma 3.6 (l:nec-in-many-jams)",
        sentence="The assumption in Lemma 3.3 that the configuration x is ultimately jammed ... is "
        "always satisfied if (ineq:vel-low) rho_-(x) > gamma_2 := (1 + v)^{-1}.",
        finite_form=(
            f"{CYCLE_FORM}; rho > gamma_2 implies ultimately jammed (rings with at least one hole: "
            "the full ring has no jam at all, docs/ERRATA.md E16)"
        ),
        domain=ring_domain(instance_ok=has_holes_and_particles, excluded=NO_FULL_RING),
        holds=nec_in_many_jams,
        engines=("exhaustive", "random"),
    ),
    *(
        Claim(
            id=f"thm-3.1{part}",
            label=f"Theorem 3.1 (t:FD) ({part})",
            sentence=text,
            finite_form=f"{CYCLE_FORM}; {form}",
            domain=ring_domain(instance_ok=has_particles, excluded=NO_EMPTY_RING),
            holds=thm_3_1(part),
            engines=("exhaustive", "random"),
        )
        for part, text, form in (
            (
                "a",
                "(a) rho_+(x) < gamma_1 := (1 + w v)^{-1} then V(x) = v",
                "rho < gamma_1 -> V = 1",
            ),
            (
                "b",
                "(b) rho_-(x) > gamma_1 and x is not ultimately jammed (hence rho_-(x) < "
                "gamma_2) then V(x) = v",
                "rho > gamma_1, not ultimately jammed -> V = 1 (as printed: the full ring, "
                "rho = 1, has no jam and V = 0, docs/ERRATA.md E16)",
            ),
            (
                "c",
                "(c) rho_-(x) > gamma_1 and x is ultimately jammed then |V_pm(x) - (1/rho_mp(x) "
                "- 1) w^{-1}| <= (1/rho_mp(x) - 1) Reg(x)",
                "rho > gamma_1, ultimately jammed -> V = (1/rho - 1)/w",
            ),
            (
                "d",
                "(d) rho_-(x) = rho_+(x) = rho(x) > gamma_2 then V(x) = (1/rho(x) - 1) w^{-1}",
                "rho > gamma_2 -> V = (1/rho - 1)/w",
            ),
        )
    ),
    Claim(
        id="thm-3.1b:holes",
        label="Theorem 3.1 (t:FD) (b), rings with a hole (docs/ERRATA.md E16)",
        sentence=(
            "(b) rho_-(x) > gamma_1 and x is not ultimately jammed (hence rho_-(x) < gamma_2) then "
            "V(x) = v [for configurations with holes arbitrarily far right]"
        ),
        finite_form=(
            f"{CYCLE_FORM}; rho > gamma_1, not ultimately jammed -> V = 1, on rings with at least "
            "one hole; 'not ultimately jammed' is decided from the life-times of the jams of x, V "
            "from the cycle, so the check is not 'V = 1 implies V = 1'"
        ),
        domain=ring_domain(instance_ok=has_holes_and_particles, excluded=NO_FULL_RING),
        holds=thm_3_1("b"),
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="lemma-3.8",
        label="Lemma 3.8 (l:01--10), its construction",
        sentence=(
            "the block B_{k+1} corresponds to a jam of length l_{k+1} and ... all particles to the "
            "left of this jam lie in the segment x[1, n_k] ... Therefore by Theorem 2.1 all these "
            "particles belong to the basin of attraction of this jam and hence will join it"
        ),
        finite_form=(
            f"{LINE_FORM}; the construction's first blocks B_1 = 1 particle, B_2 = w holes, B_3 = "
            "w^(1+w) particles (when they fit in max_sites); every particle left of B_3 is in its "
            "basin (spec.basin_by_dynamics)"
        ),
        domain=Domain(
            boundaries=LINE,
            a_values=(HALF, THIRD, F(1, 4)),
            v_values=V1,
            max_sites=90,
            a_ok=below_one,
            v_ok=is_one,
            jam_claim=True,
            construction=lemma_3_7_construction,
        ),
        holds=lemma_3_7,
        engines=("exhaustive",),
    ),
)

#: claim id -> (nonvacuous, variant)
SENSITIVITY: dict[str, tuple[Callable[[Instance], bool], Variant]] = {
    "leader-once-per-w": (
        two_departures,
        Variant(
            name="w+1",
            kind=OFF_BY_ONE,
            text="departures w + 1 apart",
            holds=lambda i: leader_once_per_w(i, 1),
        ),
    ),
    "hole-per": (
        holes_to_pass,
        Variant(
            name="w+1",
            kind=OFF_BY_ONE,
            text="the hole moves once per w + 1 steps",
            holds=lambda i: hole_per_w(i, 1),
        ),
    ),
    "fd": (
        both(has_particles, not_free),
        Variant(
            name="no-upper",
            kind=DROPPED,
            text="the indicator term dropped: V = min{v, (1/rho - 1)/w}",
            holds=fd_lower_only,
            enlarged=RING_ENLARGED,
        ),
    ),
    "ub-free": (
        both(rho_below_gamma1, not_free),
        Variant(
            name="gamma2",
            kind=MOVED,
            text="rho < gamma_2 (in place of gamma_1) implies not ultimately jammed",
            holds=lambda i: density(i.config) >= gamma2(i.v) or not ultimately_jammed(i),
            enlarged=ring_enlarged("the full ring was searched already"),
        ),
    ),
    "vel-jammed": (
        ultimately_jammed,
        Variant(
            name="w+1",
            kind=OFF_BY_ONE,
            text="V = (1/rho - 1)/(w + 1)",
            holds=lambda i: (
                not ultimately_jammed(i) or ring_velocity(i) == lower_branch_w_plus_one(i)
            ),
            enlarged=RING_ENLARGED,
        ),
    ),
    "nec-in-many-jams": (
        rho_above_gamma2,
        Variant(
            name=">=",
            kind=LOOSE,
            text="rho >= gamma_2 implies ultimately jammed",
            holds=lambda i: density(i.config) < gamma2(i.v) or ultimately_jammed(i),
            enlarged=RING_ENLARGED_HOLES,
        ),
    ),
    "thm-3.1a": (
        both(rho_below_gamma1, not_free),
        Variant(
            name="gamma2",
            kind=MOVED,
            text="rho < gamma_2 (in place of gamma_1) -> V = 1 (rho <= gamma_1 "
            "would survive: both branches meet there, V = 1)",
            holds=thm_3_1_variant("a"),
            enlarged=RING_ENLARGED,
        ),
    ),
    "thm-3.1b": (
        both(rho_above_gamma1, lambda i: not ultimately_jammed(i), not_free),
        Variant(
            name="free-at-0",
            kind=STRONGER,
            text="not ultimately jammed -> x has no particle slower than v at t = 0",
            holds=thm_3_1_variant("b"),
            enlarged=RING_ENLARGED,
        ),
    ),
    "thm-3.1b:holes": (
        both(rho_above_gamma1, lambda i: not ultimately_jammed(i), not_free),
        Variant(
            name="free-at-0",
            kind=STRONGER,
            text="not ultimately jammed -> x has no particle slower than v at "
            "t = 0 (killed only by rings whose jams all dissolve)",
            holds=thm_3_1_variant("b"),
            enlarged=RING_ENLARGED_HOLES,
        ),
    ),
    "thm-3.1c": (
        both(rho_above_gamma1, ultimately_jammed),
        Variant(
            name="w+1",
            kind=OFF_BY_ONE,
            text="V = (1/rho - 1)/(w + 1)",
            holds=thm_3_1_variant("c"),
            enlarged=RING_ENLARGED,
        ),
    ),
    "thm-3.1d": (
        rho_above_gamma2,
        Variant(
            name=">=",
            kind=LOOSE,
            text="rho >= gamma_2 -> V = (1/rho - 1)/w",
            holds=thm_3_1_variant("d"),
            enlarged=RING_ENLARGED,
        ),
    ),
    "lemma-3.8": (
        particle_behind,
        Variant(
            name="negated",
            kind="conclusion negated (two instances, the construction has no free parameter)",
            text="no particle left of B_3 is in its basin",
            holds=lemma_3_8_negated,
        ),
    ),
}
CLAIMS = with_sensitivity(CLAIMS, SENSITIVITY)
