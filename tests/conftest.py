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


#: The slow tier is the folder tests/slow/ (solvers, subprocess command lines, Dask clusters,
#: conformance adapters, exhaustive runs, the campaign); tests/fast/ holds the rest.  ``make
#: test`` runs the fast tier (``-m "not slow"``, which also keeps README.md's doctests);
#: ``make verify`` runs both.  A file sits where its measured cost puts it (``pytest
#: --durations``), not by what it checks (tests/README.md).
SLOW = Path(__file__).resolve().parent / "slow"


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if SLOW in Path(str(item.fspath)).resolve().parents:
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
