"""The bare install by construction (issue 16): what needs only the spec imports no numpy,
and the exhaustive engine without its fast path gives the fast path's verdicts."""

from __future__ import annotations

import subprocess
import sys

import pytest
from blank_traffic.search import exhaustive
from blank_traffic.search.registry import BY_ID

#: Modules a spec-only command enters: none may import numpy, numba, z3, sympy at import time.
SPEC_ONLY = (
    "blank_traffic.cli",
    "blank_traffic.impl",
    "blank_traffic.impl.units",
    "blank_traffic.paper",
    "blank_traffic.paper.registry",
    "blank_traffic.paper.examples",
    "blank_traffic.paper.errata",
    "blank_traffic.search.registry",
    "blank_traffic.search.exhaustive",
    "blank_traffic.search.enumerate",
    "blank_traffic.examples",
    "blank_traffic.cli.prove",
)


def test_spec_only_modules_import_no_heavy_dependency() -> None:
    code = (
        "import importlib, sys\n"
        f"for m in {SPEC_ONLY!r}: importlib.import_module(m)\n"
        "print(sorted({'numpy', 'numba', 'z3', 'sympy', 'matplotlib', 'dask'} & set(sys.modules)))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


def test_impl_state_stays_the_function() -> None:
    """The lazy package keeps ``impl.state`` the function after the submodule loads."""
    import importlib

    from blank_traffic import impl

    importlib.import_module("blank_traffic.impl.state")
    assert callable(impl.state) and impl.state.__module__ == "blank_traffic.impl.api"
    with pytest.raises(AttributeError):
        impl.no_such_name  # noqa: B018


@pytest.mark.parametrize(
    ("claim_id", "sites", "a_values"),
    [
        ("thm-2.1", 6, ("1/2", "1/3")),
        ("thm-2.1-corrected", 6, ("1/2",)),
        ("adm-preservation", 5, ("1/2", "1")),
        ("order-and-collision", 5, ("1/2",)),
    ],
)
def test_spec_path_gives_the_fast_paths_result(
    monkeypatch: pytest.MonkeyPatch, claim_id: str, sites: int, a_values: tuple[str, ...]
) -> None:
    claim = BY_ID[claim_id]
    assert claim.batch is not None and exhaustive.uses_fast_path(claim)
    fast = exhaustive.search(claim, sites, a_values, ("1",))
    monkeypatch.setattr(exhaustive, "engine_installed", lambda: False)
    assert not exhaustive.uses_fast_path(claim)
    slow = exhaustive.search(claim, sites, a_values, ("1",))
    assert (slow.verdict, slow.counterexample) == (fast.verdict, fast.counterexample)


def test_all_names_every_lazy_attribute() -> None:
    from blank_traffic import impl

    assert sorted(impl.__all__) == sorted(impl._HOME)
    assert all(getattr(impl, name) is not None for name in impl.__all__)
