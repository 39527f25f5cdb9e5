"""blank_traffic.search: the engines that hunt counterexamples to the paper's claims.

Claims are data of the paper (``blank_traffic.paper.claims``, ``blank_traffic.paper.registry``)
written with the spec only; engines (exhaustive, random, symbolic) decide them and never
define them (docs/DESIGN.md, "Beyond the three layers").
"""
