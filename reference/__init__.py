"""blank_traffic.reference: what other implementations test against.

- ``vectors``: conformance vectors generated from the spec (``python tools/vectors.py``
  in a checkout), checked in under ``vectors/`` and shipped as ``blank_traffic.vectors``.
- ``conformance``: the checker that runs another implementation as a subprocess speaking
  the JSON-lines protocol of docs/CONFORMANCE.md (``blank-traffic conformance``).
- ``trace``: docs/TRACEABILITY.md, one row per label of the paper (paper/labels.json),
  written by ``python tools/traceability.py``.
"""
