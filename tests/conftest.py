"""Hypothesis runs derandomized: the same inputs, the same outcome, on every machine."""

import importlib.util
import signal
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "blank-traffic",
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.load_profile("blank-traffic")

# A test run started in the background by a shell inherits SIGINT ignored, and so would every
# process it starts: Python then installs no KeyboardInterrupt, and the Ctrl-C tests of the
# command line (SIGINT to a child) would time out.  Children must start as a terminal's do.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


#: The full tier (``-m slow``): files whose tests start solvers, subprocess command lines,
#: Dask clusters, conformance adapters or exhaustive runs.  ``make test`` runs the rest
#: (``-m "not slow"``); ``make verify`` runs both.  A file is listed by its measured cost
#: (``pytest --durations``), not by what it checks: the fast tier keeps the spec, the
#: engine, the command line's errors and the paper's examples.
SLOW_FILES = frozenset(
    {
        "test_atomic_writes.py",
        "test_bare_install.py",
        "test_campaign.py",
        "test_cli_reliability.py",
        "test_conformance_checker.py",
        "test_conformance_mutants.py",
        "test_edges_issue17.py",
        "test_encoding_mutations.py",
        "test_errata.py",
        "test_experiments_dask.py",
        "test_experiments_figures.py",
        "test_experiments_loop.py",
        "test_proofs_automata.py",
        "test_proofs_certificate.py",
        "test_proofs_encode.py",
        "test_proofs_replay.py",
        "test_reference_conformance.py",
        "test_reference_vectors.py",
        "test_ring_laws.py",
        "test_search_dask.py",
        "test_search_exhaustive_dask.py",
        "test_search_exhaustive_kernels.py",
        "test_search_registry.py",
        "test_search_sensitivity.py",
    }
)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if Path(str(item.fspath)).name in SLOW_FILES:
            item.add_marker(pytest.mark.slow)


@pytest.fixture
def tool(monkeypatch: pytest.MonkeyPatch) -> Callable[[str], ModuleType]:
    """A maintainer script of tools/ by name (``tool("vectors")``), loaded as a module with
    tools/ on sys.path, as running the script puts it there; ``.main(argv)`` runs it."""
    folder = Path(__file__).resolve().parent.parent / "tools"
    monkeypatch.syspath_prepend(str(folder))

    def load(name: str) -> ModuleType:
        found = importlib.util.spec_from_file_location(f"tools_{name}", folder / f"{name}.py")
        assert found is not None and found.loader is not None, name
        module = importlib.util.module_from_spec(found)
        found.loader.exec_module(module)
        return module

    return load
