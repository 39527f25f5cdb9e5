"""blank_traffic.search: the paper's claims as data, and the engines that hunt counterexamples.

Claims (``search.claims``) are defined with the spec only; engines (exhaustive, random,
symbolic) decide them and never define them (docs/DESIGN.md, "Beyond the three layers").
"""
