"""The public home of the Hypothesis strategies for admissible inputs (Section 1,
(e:adm-pos)); they live on the support floor (``blank_traffic.support.strategies``), where
the search's random engine takes them from too.  See that module's docstring."""

from blank_traffic.support.strategies import *  # noqa: F403
from blank_traffic.support.strategies import __all__  # noqa: F401
