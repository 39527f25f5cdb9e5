"""blank_traffic.support: the floor above the spec (standard library and the spec only at
import time): output files written by their kind (``output``), the Dask sweep (``sweep``),
progress bars (``progress``), the optional extras and their one-line refusal (``extras``),
and the pictures (``plot``, matplotlib imported when a picture is drawn).  Every layer above
the spec may import it; it imports none of them (tests/fast/test_import_rules.py)."""
