"""The random engine's pinned results do not depend on the machine's speed (issue 16).

The manifest pins the random engine's instance counts and counterexamples.  Hypothesis has
clock-driven rules (a bug seen more than 10 s ago ends generation; shrinking ends at a
deadline), so the engine runs only its generate phase and shrinks by itself.  Here the clock
jumps 1000 s at every reading, a machine slower than any real one: every pinned entry must come
out the same.  With Hypothesis's defaults restored the same clock changes an entry, so the check
can fail.
"""

from __future__ import annotations

import itertools
import time
from typing import Any

import pytest
from blank_traffic.search import engines
from blank_traffic.search.manifest import EXAMPLES, entry_key, load, search_entry, tier_sites
from blank_traffic.search.registry import BY_ID

#: The random entries with a counterexample (the ones the clock once changed) and two without.
IDS = ("vel-lim", "thm-4.2", "signed-adm-preservation:literal", "thm-2.1", "fd")


def random_entry(claim_id: str) -> dict[str, Any]:
    claim = BY_ID[claim_id]
    sites = tier_sites(claim, "quick")
    result = engines.run(claim, "random", max_sites=sites, examples=EXAMPLES["quick"])
    return search_entry(claim, result, "quick", sites, EXAMPLES["quick"])


def pinned(claim_id: str) -> dict[str, Any]:
    entries = {entry_key(e): e for e in load()["entries"]}
    return entries[(claim_id, "random", "quick")]


@pytest.fixture
def slow_clock(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every reading of the clock is 1000 s after the last."""
    ticks = itertools.count(start=10**6, step=1000)
    monkeypatch.setattr(time, "monotonic", lambda: float(next(ticks)))
    monkeypatch.setattr(time, "perf_counter", lambda: float(next(ticks)))


def compared(entry: dict[str, Any]) -> dict[str, Any]:
    return {k: entry[k] for k in ("verdict", "bounds", "counterexample", "domain")}


@pytest.mark.parametrize("claim_id", IDS)
def test_random_entries_are_pinned_at_any_speed(slow_clock: None, claim_id: str) -> None:
    assert compared(random_entry(claim_id)) == compared(pinned(claim_id))


def test_hypothesis_defaults_depend_on_the_clock(
    slow_clock: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The same slow clock with Hypothesis's own shrink phase and multiple-bug search: the
    pinned instance count of vel-lim is not reproduced (this is what the engine avoids)."""
    from hypothesis import settings

    real = settings.__init__

    def defaults(self: Any, *args: Any, **kwargs: Any) -> None:
        kwargs.pop("phases", None)
        kwargs.pop("report_multiple_bugs", None)
        real(self, *args, **kwargs)

    monkeypatch.setattr(settings, "__init__", defaults)
    got = random_entry("vel-lim")
    assert got["bounds"]["instances"] != pinned("vel-lim")["bounds"]["instances"]


@pytest.fixture
def two_burners() -> Any:
    """Two processes that keep both cores busy for as long as the test runs."""
    import subprocess
    import sys

    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        yield burners
    finally:
        for proc in burners:
            proc.kill()
            proc.wait()


@pytest.mark.slow
@pytest.mark.parametrize("claim_id", IDS)
def test_random_entries_are_pinned_under_two_cpu_burners(two_burners: Any, claim_id: str) -> None:
    """The same entries on a loaded machine, real load this time (issue 16): two processes
    spin on the two cores while the engine runs; the pinned entry comes out the same.  (That
    such a check can fail is shown with the jumping clock above: real load slows Hypothesis's
    clock rules by a factor of two or three only, too little to trip them surely.)"""
    assert all(proc.poll() is None for proc in two_burners)  # the load is really there
    assert compared(random_entry(claim_id)) == compared(pinned(claim_id))
