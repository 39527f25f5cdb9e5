"""The paper as data (M. Blank, J. Stat. Phys. 120 (2005) 627, arXiv:math/0408240): what the
paper states, written once, for every layer above to read (docs/DESIGN.md, "Layers").

- ``paper/labels.json``: every ``\\label`` of the paper's LaTeX source (reference/trace.py
  extracts it, docs/TRACEABILITY.md has one row per label).
- ``figures``: the rows of the paper's figures and worked examples, as printed (Fig. 2,
  Fig. 4, the Introduction's period-6 example, ...).
- ``claims``: the data a claim is made of (``Claim``, ``Domain``, ``Instance``, ``Variant``)
  and the engines' vocabulary (``ENGINES``, ``VERDICTS``, ``Result``, ``FastPath``).
- ``registry``: every claim of the paper with a finite form, one module per section of the
  paper, each claim's predicate written with the spec only.
- ``examples``: the paper's worked examples and the errata's witnesses by name
  (``blank-traffic examples``).
- ``errata``: the witnesses of docs/ERRATA.md, with the values the paper states and the
  spec's.

The layer imports only the standard library, ``blank_traffic.spec``,
``blank_traffic.support`` and itself (tests/fast/test_import_rules.py): it never runs an engine.
"""
