"""blank_traffic.experiments: the fundamental diagram (Fig. 3), hysteresis loops, random
starts and the v > 1 atlas, exactly (Fractions, cycle detection) on rings.

Every experiment is a function from parameters to exact results (JSON-ready: Fractions as
"p/q" strings); every sweep runs through ``blank_traffic.support.sweep.sweep``.  Configurations
come from the spec's constructions (``blank_traffic.spec.constructions``).
"""
