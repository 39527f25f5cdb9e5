"""blank_traffic.spec: the paper's definitions, executable and exact (fractions only).

Read beside M. Blank, "Hysteresis phenomenon in deterministic traffic flows",
J. Stat. Phys. 120 (2005) 627; each function's docstring names the label it implements.
"""

from .averages import (
    density,
    fundamental_diagram,
    gamma1,
    gamma2,
    space_average_velocity,
    time_average_velocity,
    travel,
)
from .errors import ClaimViolation, ModelError, NotAdmissible
from .jams import (
    BASIN_CONDITIONS,
    BasinCondition,
    basin_by_dynamics,
    basin_by_theorem,
    jam_history,
    jams,
    lifetime,
    lifetime_by_theorem,
    n_holes,
    n_particles,
    w,
    weight,
)
from .limits import MAX_MEMORY
from .model import accelerate, check_admissible, is_admissible, orbit, sigma, step
from .notation import HOLE, Config, Particles, parse, parse_signed, render, render_signed
from .params import positive, to_fraction
from .signed import READINGS, RULES, Rules, signed_admissible, signed_step

__all__ = [
    "BASIN_CONDITIONS",
    "HOLE",
    "MAX_MEMORY",
    "READINGS",
    "RULES",
    "Rules",
    "BasinCondition",
    "ClaimViolation",
    "Config",
    "ModelError",
    "NotAdmissible",
    "Particles",
    "accelerate",
    "basin_by_dynamics",
    "basin_by_theorem",
    "check_admissible",
    "density",
    "fundamental_diagram",
    "gamma1",
    "gamma2",
    "is_admissible",
    "jam_history",
    "jams",
    "lifetime",
    "lifetime_by_theorem",
    "n_holes",
    "n_particles",
    "orbit",
    "parse",
    "parse_signed",
    "positive",
    "render",
    "render_signed",
    "sigma",
    "signed_admissible",
    "signed_step",
    "space_average_velocity",
    "step",
    "time_average_velocity",
    "to_fraction",
    "travel",
    "w",
    "weight",
]
