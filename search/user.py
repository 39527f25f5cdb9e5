"""A researcher's own claim (``search --claim MODULE:NAME``), loaded and run so that it may
fail in any way without taking the search down (issue 17, item 2).

- ``load(text, max_sites)``: the module imported and the function or ``Claim`` found; a
  module that does not import (SyntaxError, ImportError, any exception, ``sys.exit``) and a
  name that is not a Python function of one argument or a ``Claim`` are refused with a
  ModelError naming them.  A ``Claim`` is checked (``check``): engines, boundaries, a and v
  values and sizes must be non-empty and known.
- ``Guarded``: the predicate as the engines call it.  Whatever the claim raises (SystemExit
  included, KeyboardInterrupt excepted) becomes a ``ClaimFailure`` carrying the instance and
  the claim's own traceback lines; a result that is not a bool (``"False"``, None, a
  generator) is a ``ClaimFailure`` too, never read by truthiness.
- ``watchdog(seconds)``: the search's budget enforced inside a chunk, even inside a claim that
  loops or sleeps: at the deadline ``OutOfTime`` is raised where the program is (SIGALRM, main
  thread only; elsewhere the engines' checks between chunks remain).
"""

from __future__ import annotations

import importlib
import inspect
import signal
import sys
import threading
import traceback
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from blank_traffic.paper.claims import ENGINES, Claim, Domain, Instance
from blank_traffic.spec import ModelError

#: The exit status of ``search`` when the claim itself failed (raised, returned a non-bool).
CLAIM_FAILED = 4


class OutOfTime(Exception):
    """The budget ran out (the verdict is then ``unknown``)."""


class ClaimFailure(Exception):
    """The claim could not be evaluated on ``instance``: ``reason`` in one line, and the
    claim's own traceback lines (our frames left out)."""

    def __init__(self, claim_id: str, instance: Instance, reason: str, lines: list[str]):
        super().__init__(f"claim {claim_id} {reason}")
        self.claim_id = claim_id
        self.instance = instance
        self.reason = reason
        self.lines = lines


def user_frames(err: BaseException) -> list[str]:
    """The traceback of ``err`` without this package's frames and the import machinery's."""
    package = str(Path(__file__).resolve().parent.parent)
    frames = traceback.extract_tb(err.__traceback__)
    mine = [
        f
        for f in frames
        if not str(Path(f.filename).resolve()).startswith(package)
        and not f.filename.startswith("<frozen importlib")
        and Path(f.filename).parent.name != "importlib"
    ]
    lines = ["Traceback of the claim (most recent call last):\n"]
    lines += traceback.format_list(mine)
    lines += traceback.format_exception_only(type(err), err)
    return lines


def is_bool(value: object) -> bool:
    """A Python bool, or numpy's bool scalar."""
    return type(value) is bool or type(value).__name__ == "bool_"


class Seen:
    """The instance a guarded claim was last given, and how many it was given: what a
    budget that runs out inside a claim reports."""

    instance: Instance | None = None
    calls = 0

    @classmethod
    def reset(cls) -> None:
        cls.instance, cls.calls = None, 0


@dataclass(frozen=True)
class Guarded:
    """The claim's predicate, run so that its failures are the claim's (picklable)."""

    claim_id: str
    fn: Callable[[Instance], Any]

    def __call__(self, inst: Instance) -> bool:
        Seen.instance = inst
        Seen.calls += 1
        try:
            value = self.fn(inst)
        except (OutOfTime, KeyboardInterrupt):
            raise
        except BaseException as err:  # noqa: BLE001 - the claim may fail in any way
            if isinstance(err, SystemExit):
                reason = f"called sys.exit({err.code!r})"
            else:
                reason = f"raised {type(err).__name__}: {err}".rstrip(": ")
            raise ClaimFailure(self.claim_id, inst, reason, user_frames(err)) from None
        if not is_bool(value):
            shown = repr(value)
            shown = shown if len(shown) <= 60 else shown[:57] + "..."
            reason = f"returned {type(value).__name__} {shown}, not a bool (True or False)"
            raise ClaimFailure(self.claim_id, inst, reason, [])
        return bool(value)


def check(claim: Claim) -> Claim:
    """A user's ``Claim`` refused when its engines or domain are empty or unknown."""
    dom = claim.domain
    name = f"--claim {claim.id}"
    if not isinstance(dom, Domain):
        raise ModelError(f"{name}: its domain must be a Domain, got {type(dom).__name__}")
    if not claim.engines or not set(claim.engines) <= set(ENGINES):
        raise ModelError(
            f"{name}: engines must be a non-empty tuple of {', '.join(ENGINES)}, "
            f"got {claim.engines!r}"
        )
    if not dom.signed and dom.construction is None:
        if not dom.boundaries or not set(dom.boundaries) <= {"ring", "line"}:
            raise ModelError(
                f"{name}: boundaries must be a non-empty tuple of ring, line, "
                f"got {dom.boundaries!r}"
            )
    for field, values in (("a_values", dom.a_values), ("v_values", dom.v_values)):
        if not values or not all(isinstance(x, Fraction) and x > 0 for x in values):
            raise ModelError(
                f"{name}: {field} must be a non-empty tuple of positive Fractions, got {values!r}"
            )
    if isinstance(dom.max_sites, bool) or not isinstance(dom.max_sites, int) or dom.max_sites < 1:
        raise ModelError(f"{name}: max_sites must be a whole number >= 1, got {dom.max_sites!r}")
    if not callable(claim.holds):
        raise ModelError(f"{name}: holds must be a function of one Instance")
    return claim


def one_argument(fn: Callable[..., Any]) -> bool:
    try:
        inspect.signature(fn).bind(None)
    except (TypeError, ValueError):
        return False
    return True


def import_module(module_name: str) -> Any:
    """The user's module, or a ModelError naming why it does not import (its traceback is
    the user's: printed to stderr above the one-line error)."""
    if module_name.startswith(".") or not all(p.isidentifier() for p in module_name.split(".")):
        raise ModelError(
            f"--claim: {module_name!r} is not an absolute module name; give MODULE:NAME with "
            "MODULE importable from the current directory, e.g. my_conjectures:one_block_jams"
        )
    if "" not in sys.path:
        sys.path.insert(0, "")
    try:
        return importlib.import_module(module_name)
    except KeyboardInterrupt:
        raise
    except BaseException as err:  # noqa: BLE001 - the module is the user's code
        missing = isinstance(err, ModuleNotFoundError) and err.name == module_name
        if not missing:  # the module itself failed: its traceback is the user's to read
            sys.stderr.writelines(user_frames(err))
        kind = "called sys.exit" if isinstance(err, SystemExit) else type(err).__name__
        raise ModelError(f"--claim: cannot import {module_name} ({kind}: {err})") from None


def load(text: str, max_sites: int | None) -> Claim:
    """``MODULE:NAME``: a Claim, or a plain Python function of one Instance returning a bool
    (then on rings and lines, a in {1/2, 1/3, 1}, v = 1, up to 6 sites), guarded."""
    module_name, sep, name = text.partition(":")
    if not sep or not module_name or not name:
        raise ModelError(f"--claim: expected MODULE:NAME, e.g. my_module:my_claim, got {text!r}")
    module = import_module(module_name)
    target = getattr(module, name, None)
    if isinstance(target, Claim):
        claim = check(target)
        return replace(claim, holds=Guarded(claim.id, claim.holds), batch=None)
    if not inspect.isfunction(target) or not one_argument(target):
        what = "nothing" if target is None else type(target).__name__
        raise ModelError(
            f"--claim: {module_name}:{name} is {what}, not a Python function of one Instance "
            "(def my_claim(inst): return ...) or a Claim"
        )
    doc = (target.__doc__ or "").strip().splitlines()
    ident = f"{module_name}:{name}"
    return Claim(
        id=ident,
        label="user claim",
        sentence=doc[0] if doc else name,
        finite_form="rings (one period) and line windows from site 0",
        domain=Domain(
            ("ring", "line"),
            (Fraction(1, 2), Fraction(1, 3), Fraction(1)),
            (Fraction(1),),
            6 if max_sites is None else max_sites,
        ),
        holds=Guarded(ident, target),
        engines=("exhaustive", "random"),
    )


@contextmanager
def watchdog(seconds: float | None) -> Iterator[None]:
    """Raise ``OutOfTime`` wherever the program is once ``seconds`` have passed (SIGALRM in
    the main thread; no effect elsewhere, or without a budget)."""
    usable = (
        seconds is not None
        and hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return
    assert seconds is not None

    def expire(signum: int, frame: Any) -> None:
        raise OutOfTime

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
