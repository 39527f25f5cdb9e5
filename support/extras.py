"""Optional dependencies: each heavy part of the package is an extra (pyproject.toml).

``pip install blank-traffic`` gives the spec with the standard library only; ``[engine]``
(numpy, numba), ``[proofs]`` (z3-solver, sympy), ``[test]`` (hypothesis, pytest),
``[plot]`` (matplotlib), ``[dist]`` (dask, distributed), ``[all]``.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from blank_traffic.spec import ModelError

#: The extra that provides each optional top-level module.
EXTRA_OF = {
    "numpy": "engine",
    "numba": "engine",
    "z3": "proofs",
    "sympy": "proofs",
    "hypothesis": "test",
    "jsonschema": "test",
    "matplotlib": "plot",
    "dask": "dist",
    "distributed": "dist",
}


def require(module: str, what: str) -> ModuleType:
    """Import ``module``, or refuse in one line naming the extra that provides it."""
    top = module.split(".")[0]
    try:
        return importlib.import_module(module)
    except ImportError:
        extra = EXTRA_OF.get(top, "all")
        raise ModelError(
            f"{what} needs {top}, which is not installed; "
            f"install it with: pip install 'blank-traffic[{extra}]'"
        ) from None
