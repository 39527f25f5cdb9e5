"""The public home of the Hypothesis strategies for admissible inputs (Section 1,
(e:adm-pos)); they live on the support floor (``blank_traffic.support.strategies``), where
the search's random engine takes them from too.  See that module's docstring."""

from blank_traffic.support.strategies import (
    InvalidStrategyArgument,
    accelerations,
    admissible_configs,
    max_velocities,
    model_inputs,
    rationals,
    ring_batches,
    velocities,
)

__all__ = [
    "InvalidStrategyArgument",
    "accelerations",
    "admissible_configs",
    "max_velocities",
    "model_inputs",
    "rationals",
    "ring_batches",
    "velocities",
]
