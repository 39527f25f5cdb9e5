"""Section 1 (s:intro) of the paper: the model's maps and the admissible configurations
((e:adm-pos), (e:maps), (e:adm)), the signed dynamics before the restriction to x_i >= 0, and
the case a >= v."""

from __future__ import annotations

from collections.abc import Callable
from math import ceil

from blank_traffic.paper.claims import (
    ADM_PRESERVATION,
    ORDER_KEPT,
    Claim,
    Domain,
    Instance,
    Variant,
)
from blank_traffic.spec import (
    ModelError,
    is_admissible,
    n_particles,
    sigma,
    signed_admissible,
    signed_step,
    step,
)

from .common import (
    A_SMALL_V2,
    CYCLE_FORM,
    DROPPED,
    HALF,
    JAM_FORM,
    LINE,
    LINE_FORM,
    OFF_BY_ONE,
    ONE,
    RING,
    RING_AND_LINE,
    RING_FORM,
    STRICT,
    STRONGER,
    THIRD,
    V1,
    V12,
    F,
    admissible_with_margin,
    both,
    crowded,
    cycle,
    has_holes_and_particles,
    history,
    line_domain,
    lives_a_step,
    negative_velocity,
    not_free,
    particle_behind,
    signed_ok,
    with_sensitivity,
)


def adm_preserved(inst: Instance) -> bool:
    """(e:adm-pos), (e:maps): T x is admissible."""
    return is_admissible(step(inst.config, inst.a, inst.v, inst.boundary), inst.v, inst.boundary)


def sigma_keeps_particles(inst: Instance) -> bool:
    """(e:maps): sigma moves every particle without collision (none lost, spec.sigma)."""
    try:
        moved = sigma(inst.config, inst.boundary)
    except ModelError:
        return False
    return n_particles(moved, 0, len(moved) - 1) == n_particles(inst.config, 0, len(inst.config))


def no_growth(inst: Instance) -> bool:
    """Section 1, a >= v: "traffic jams cannot grow in time": |J(t+1)| <= |J(t)| all along
    the jam's life."""
    lengths = [j[1] - j[0] + 1 for _, j in history(inst)]
    return all(b <= a for a, b in zip(lengths, lengths[1:], strict=False))


def only_free(inst: Instance) -> bool:
    """Section 1, a >= v = 1: "only free flowing particles or free flowing holes may show
    up": in every state of the eventual cycle every particle moves (velocity 1) or every
    hole moves (the site behind it holds a particle of velocity 1)."""
    for s in cycle(inst):
        size = len(s)
        particles_free = all(xi >= 1 for xi in s if xi >= 0)
        holes_free = all(s[(i - 1) % size] >= 1 for i in range(size) if s[i] < 0)
        if not (particles_free or holes_free):
            return False
    return True


def signed_nonnegative_after(inst: Instance, reading: str) -> int:
    """The number of steps of the signed dynamics after which every velocity is >= 0; at most
    ceil(v/a) + 2 steps are run, and ceil(v/a) + 3 means "not within that" (also when a step
    leaves the admissible configurations, which the literal reading can, docs/ERRATA.md E4)."""
    particles = inst.particles or ()
    limit = ceil(inst.v / inst.a) + 2
    for t in range(limit + 1):
        if all(x >= 0 for _, x in particles):
            return t
        try:
            particles = signed_step(particles, inst.a, inst.v, reading)
        except ModelError:  # the step left X (docs/ERRATA.md E4): never all >= 0
            return limit + 1
    return limit + 1


def signed_nonnegative(reading: str) -> Callable[[Instance], bool]:
    """Section 1: "after a finite time (of order v/a) all particles will start moving in the
    same (positive) direction", finite form: every velocity is >= 0 after at most ceil(v/a)
    steps of the signed dynamics (reading ``reading``)."""

    def holds(inst: Instance) -> bool:
        return signed_nonnegative_after(inst, reading) <= ceil(inst.v / inst.a)

    holds.__name__ = f"signed_nonnegative_{reading}"
    return holds


def signed_adm(reading: str) -> Callable[[Instance], bool]:
    """ "after these corrections the configuration of particles becomes admissible" (e:adm)."""

    def holds(inst: Instance) -> bool:
        particles = inst.particles or ()
        return signed_admissible(signed_step(particles, inst.a, inst.v, reading), inst.v)

    holds.__name__ = f"signed_adm_{reading}"
    return holds


def strict_decrease(inst: Instance) -> bool:
    lengths = [j[1] - j[0] + 1 for _, j in history(inst)]
    return all(b < a for a, b in zip(lengths, lengths[1:], strict=False))


def only_free_particles(inst: Instance) -> bool:
    return all(all(z >= 1 for z in s if z >= 0) for s in cycle(inst))


def signed_one_step_sooner(reading: str) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        return signed_nonnegative_after(inst, reading) <= ceil(inst.v / inst.a) - 1

    return holds


def signed_adm_and_nonnegative(reading: str) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        after = signed_step(inst.particles or (), inst.a, inst.v, reading)
        return signed_admissible(after, inst.v) and all(z >= 0 for _, z in after)

    return holds


CLAIMS: tuple[Claim, ...] = (
    Claim(
        id="adm-preservation",
        label="(e:adm-pos), (e:maps)",
        sentence=(
            "Observe that after the application of the map A any configuration becomes admissible "
            "which ensures that the map T preserves the space of admissible configurations X."
        ),
        finite_form=f"{RING_FORM}; {LINE_FORM}; T x is admissible (e:adm-pos)",
        domain=Domain(boundaries=RING_AND_LINE, a_values=A_SMALL_V2, v_values=V12, max_sites=4),
        holds=adm_preserved,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("adm-preservation",),
        batch=ADM_PRESERVATION,
    ),
    Claim(
        id="order-and-collision",
        label="(e:maps) sigma",
        sentence=(
            "In other words all particles in an admissible configuration can be moved in arbitrary "
            "order by the distance equal to the corresponding velocities without collisions."
        ),
        finite_form=f"{RING_FORM}; {LINE_FORM}; sigma x keeps every particle (spec.sigma)",
        domain=Domain(boundaries=RING_AND_LINE, a_values=A_SMALL_V2, v_values=V12, max_sites=4),
        holds=sigma_keeps_particles,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("order-and-collision",),
        batch=ORDER_KEPT,
    ),
    Claim(
        id="a>=v:no-growth",
        label="Section 1 (Introduction), a >= v",
        sentence="It is known that in the case a >= v the asymptotic behavior is much simpler, in "
        "particular, only free flowing particles or free flowing holes may show up, and, "
        "moreover, traffic jams cannot grow in time.",
        finite_form=f"{JAM_FORM}; |J(t+1)| <= |J(t)| all along the jam's life",
        domain=line_domain((ONE, F(2), F(3, 2)), V12, 4, a_ok=lambda a: True, v_ok=lambda v: True),
        holds=no_growth,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="a>=v:only-free",
        label="Section 1 (Introduction), a >= v",
        sentence="only free flowing particles or free flowing holes may show up",
        finite_form=(
            f"{CYCLE_FORM}; in every state of the eventual cycle all particles have velocity 1 or "
            "every hole has a particle of velocity 1 behind it"
        ),
        domain=Domain(boundaries=RING, a_values=(ONE, F(2), F(3, 2)), v_values=V1, max_sites=6),
        holds=only_free,
        engines=("exhaustive", "random"),
    ),
    *(
        Claim(
            id=f"signed-nonnegative:{reading}",
            label="Section 1, before (e:adm-pos)",
            sentence=(
                "Due to the constant acceleration after a finite time (of order v/a) all particles "
                "will start moving in the same (positive) direction."
            ),
            finite_form="signed configurations (spec.signed_step, reading "
            f"'{reading}') of at most max_sites particles in a window of 2 max_sites sites; "
            "every velocity is >= 0 after at most ceil(v/a) steps",
            domain=Domain(
                boundaries=LINE,
                a_values=(HALF, THIRD, ONE),
                v_values=V12,
                max_sites=2,
                signed=True,
                instance_ok=signed_ok,
            ),
            holds=signed_nonnegative(reading),
            engines=("exhaustive", "random"),
        )
        for reading in ("figure", "literal")
    ),
    *(
        Claim(
            id=f"signed-adm-preservation:{reading}",
            label="(e:adm) after (e:dyn-adm1)-(e:adm-cor2)",
            sentence=(
                "It is straightforward to check that after these corrections the configuration of "
                "particles becomes admissible."
            ),
            finite_form=(
                f"signed configurations (spec.signed_step, reading '{reading}'); the step is "
                "admissible (e:adm)"
            ),
            domain=Domain(
                boundaries=LINE,
                a_values=(HALF, THIRD, ONE),
                v_values=V1,
                max_sites=2,
                signed=True,
                instance_ok=signed_ok,
            ),
            holds=signed_adm(reading),
            engines=("exhaustive", "random", "symbolic"),
            symbolic=(f"signed-adm-preservation:{reading}", f"signed-collision:{reading}"),
        )
        for reading in ("figure", "literal")
    ),
)

#: claim id -> (nonvacuous, variant)
SENSITIVITY: dict[str, tuple[Callable[[Instance], bool], Variant]] = {
    "adm-preservation": (
        crowded,
        Variant(
            name="margin+1",
            kind=OFF_BY_ONE,
            text="T x satisfies i + [x_i] + 1 < i_+ (one more site)",
            holds=lambda i: admissible_with_margin(
                step(i.config, i.a, i.v, i.boundary), i.boundary
            ),
        ),
    ),
    "order-and-collision": (
        crowded,
        Variant(
            name="move+1",
            kind=OFF_BY_ONE,
            text="every particle can be moved rear first by [x_i] + 1 sites "
            "without collision (i + [x_i] + 1 < i_+)",
            holds=lambda i: admissible_with_margin(i.config, i.boundary),
        ),
    ),
    "a>=v:no-growth": (
        both(lives_a_step, particle_behind),
        Variant(
            name="strict",
            kind=STRICT,
            text="|J(t+1)| < |J(t)|",
            holds=strict_decrease,
        ),
    ),
    "a>=v:only-free": (
        both(has_holes_and_particles, not_free),
        Variant(
            name="particles-only",
            kind=DROPPED,
            text="only free flowing particles (the free holes dropped): "
            "every particle has velocity 1 in every state of the cycle",
            holds=only_free_particles,
        ),
    ),
    **{
        f"signed-nonnegative:{r}": (
            negative_velocity,
            Variant(
                name="steps-1",
                kind=OFF_BY_ONE,
                text="after at most ceil(v/a) - 1 steps",
                holds=signed_one_step_sooner(r),
            ),
        )
        for r in ("figure", "literal")
    },
    **{
        f"signed-adm-preservation:{r}": (
            negative_velocity,
            Variant(
                name="nonnegative",
                kind=STRONGER,
                text="the step is admissible and every velocity is >= 0",
                holds=signed_adm_and_nonnegative(r),
            ),
        )
        for r in ("figure", "literal")
    },
}
CLAIMS = with_sensitivity(CLAIMS, SENSITIVITY)
