"""blank-traffic: reference implementation of M. Blank's deterministic traffic-flow model.

Layers (docs/DESIGN.md): ``blank_traffic.spec`` (the paper, exact), ``blank_traffic.impl``
(the fast engine), ``blank_traffic.proofs`` (z3 and sympy checks).
"""

__version__ = "0.2.0"
