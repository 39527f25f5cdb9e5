"""The bad-input campaign (issue 10, section 2; the classes are tabled in docs/RELIABILITY.md).

Thousands of malformed calls through every public function of blank_traffic.spec and
blank_traffic.impl and hundreds of malformed command lines through
``blank_traffic.cli.main(argv)``, each asserting the promise: a ModelError (the CLI: exit
status 2 and exactly one line on stderr), or success for valid input; no other
exception, no traceback, and at most ``BOUND`` seconds of wall time per call.

The calls run in a forked child of the test process (in-process code, no new
interpreter): a call that hangs inside C code (``Fraction("1e999999999")`` computes
10**999999999 before any check) cannot be interrupted by a signal, so the parent kills the
child after ``BOUND`` seconds, records the hang and forks a fresh child for the rest.  The
child's address space is capped, so a run that would need gigabytes fails as a
MemoryError (a failure: the promise is a ModelError with the estimate) instead of
swapping the shared machine.

Failures known and not yet fixed may be listed in ``OPEN_API``/``OPEN_CLI`` with their
exact calls (both empty now); the test fails on any failure not listed, and on a listed
one that now passes (remove it from the list then, so that a stale list hides nothing).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import resource
import select
import signal
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import pytest
from blank_traffic.spec import ModelError
from hypothesis import given, settings
from hypothesis import strategies as st

from blank_traffic import spec

np = pytest.importorskip("numpy")
impl = pytest.importorskip("blank_traffic.impl")

#: Wall-clock bound of one call, seconds (a refusal must come before any heavy work).
BOUND = 2.0
#: Extra address space the child may take beyond what the test process has (bytes).
HEADROOM = 3 * 2**30

OK, REFUSED = "ok", "refused"  # the two outcomes the promise allows
EITHER = "either"  # valid or not, as long as it is one of the two
MUST_REFUSE = "must-refuse"
MUST_ACCEPT = "must-accept"


@dataclass(frozen=True)
class Call:
    """One campaign call: an id (the exact call, for reports), a thunk, what is expected."""

    id: str
    run: Callable[[], object]
    expect: str = EITHER


def classify_api(thunk: Callable[[], object]) -> str:
    try:
        result = thunk()
        if isinstance(result, Iterator):  # generators do their work when consumed
            for _ in zip(range(100), result, strict=False):
                pass
    except ModelError as err:
        message = str(err)
        if not message or "\n" in message:
            return f"bad: ModelError message is not one line: {message!r}"
        return REFUSED
    except BaseException as err:  # noqa: BLE001 - the point: anything else is a failure
        return f"bad: {type(err).__name__}: {str(err)[:120]}"
    return OK


class _Sink(io.StringIO):
    """stdout of a CLI call: like ``| head -c 65536``, a broken pipe after 64 KiB, so that
    a command that streams its output ends, and one that first computes everything hangs."""

    def write(self, text: str) -> int:
        if self.tell() + len(text) > 65536:
            raise BrokenPipeError
        return super().write(text)


def classify_cli(argv: list[str]) -> str:
    from blank_traffic.cli import main

    out, err = _Sink(), io.StringIO()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
    except SystemExit as exit_:
        code = exit_.code if isinstance(exit_.code, int) else 2
    except BaseException as error:  # noqa: BLE001
        return f"bad: {type(error).__name__}: {str(error)[:120]}"
    lines = err.getvalue().splitlines()
    if code == 0:
        return OK
    if code == 2 and len(lines) == 1 and "Traceback" not in lines[0]:
        return REFUSED
    return f"bad: exit {code}, stderr {lines[:3]!r}"


def _address_space() -> int:
    with open("/proc/self/statm") as handle:
        return int(handle.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")


def run_isolated(
    thunks: list[Callable[[], str]], bound: float = BOUND, cwd: str | None = None
) -> list[tuple[str, float]]:
    """(outcome, seconds) of each thunk, run in order in forked children (see the module
    docstring): "hang" when one took more than ``bound`` s and was killed, "crash" when
    the child died."""
    results: list[tuple[str, float] | None] = [None] * len(thunks)
    start = 0
    while start < len(thunks):
        read, write = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: run from ``start``, one JSON line per finished call
            os.close(read)
            try:
                limit = _address_space() + HEADROOM
                resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
                signal.signal(signal.SIGINT, signal.SIG_DFL)
                if cwd is not None:  # relative output paths land there, not in the repo
                    os.chdir(cwd)
                for k in range(start, len(thunks)):
                    os.write(write, (json.dumps(["start", k]) + "\n").encode())
                    t0 = time.monotonic()
                    outcome = thunks[k]()
                    seconds = time.monotonic() - t0
                    os.write(write, (json.dumps(["end", k, outcome, seconds]) + "\n").encode())
            finally:
                os._exit(0)
        os.close(write)
        current, buffer, deadline = start, b"", time.monotonic() + bound + 5
        with os.fdopen(read, "rb", buffering=0) as pipe:
            while True:
                ready, _, _ = select.select([pipe], [], [], max(0.0, deadline - time.monotonic()))
                if not ready:  # the call in progress hangs
                    os.kill(pid, signal.SIGKILL)
                    results[current] = ("hang", bound)
                    break
                chunk = pipe.read(65536)
                if not chunk:  # the child exited (done, or died in a call)
                    if current < len(thunks) and results[current] is None:
                        results[current] = ("crash", 0.0)
                    break
                buffer += chunk
                *lines, buffer = buffer.split(b"\n")
                for line in lines:
                    event = json.loads(line)
                    if event[0] == "start":
                        current, deadline = event[1], time.monotonic() + bound
                    else:
                        results[event[1]] = (event[2], event[3])
                        current = event[1] + 1
        os.waitpid(pid, 0)
        start = current + 1 if current < len(thunks) and results[current] else current
        while start < len(thunks) and results[start] is not None:
            start += 1
    return [r if r is not None else ("crash", 0.0) for r in results]


def failures(calls: list[Call], results: list[tuple[str, float]]) -> dict[str, str]:
    """The calls that broke the promise, with what happened."""
    out = {}
    for call, (outcome, seconds) in zip(calls, results, strict=True):
        if outcome.startswith("bad") or outcome in ("hang", "crash"):
            out[call.id] = outcome
        elif seconds > BOUND:
            out[call.id] = f"slow: {seconds:.1f} s"
        elif call.expect == MUST_REFUSE and outcome != REFUSED:
            out[call.id] = "accepted, should be refused"
        elif call.expect == MUST_ACCEPT and outcome != OK:
            out[call.id] = "refused, should be accepted"
    return out


# --- the classes of bad input (docs/RELIABILITY.md) --------------------------------------


class _Weird:
    def __repr__(self) -> str:
        return "Weird()"


#: name -> (value, expectation as a number-like parameter).  Values are built afresh per
#: call where mutable.
BAD_VALUES: dict[str, tuple[Callable[[], object], str]] = {
    "None": (lambda: None, MUST_REFUSE),
    "bytes": (lambda: b"01", MUST_REFUSE),
    "set": (lambda: {0, 1}, MUST_REFUSE),
    "dict": (lambda: {"a": 1}, MUST_REFUSE),
    "object": (lambda: _Weird(), MUST_REFUSE),
    "complex": (lambda: 1j, MUST_REFUSE),
    "list-of-str": (lambda: ["x", "y"], MUST_REFUSE),
    "nan": (lambda: math.nan, MUST_REFUSE),
    "inf": (lambda: math.inf, MUST_REFUSE),
    "-inf": (lambda: -math.inf, MUST_REFUSE),
    "float-0.1": (lambda: 0.1, EITHER),
    "float-0.5": (lambda: 0.5, EITHER),
    "true": (lambda: True, EITHER),
    "false": (lambda: False, EITHER),
    "zero": (lambda: 0, EITHER),
    "negative": (lambda: -1, EITHER),
    "negative-fraction": (lambda: Fraction(-1, 2), EITHER),
    "huge": (lambda: 10**30, EITHER),
    "2**63": (lambda: 2**63, EITHER),
    "2**62": (lambda: 2**62, EITHER),
    "numpy-int64": (lambda: np.int64(2), EITHER),
    "numpy-float": (lambda: np.float64(0.5), EITHER),
    "str-1e999999999": (lambda: "1e999999999", MUST_REFUSE),
    "str-1e-999999999": (lambda: "1e-999999999", MUST_REFUSE),
    "str-arabic-digit": (lambda: "\u0663", MUST_REFUSE),
    "str-fullwidth-digit": (lambda: "\uff10", MUST_REFUSE),
    "str-empty": (lambda: "", MUST_REFUSE),
    "str-junk": (lambda: "1/0", MUST_REFUSE),
    "str-long": (lambda: "1" * 10000, MUST_REFUSE),
    "empty-tuple": (lambda: (), EITHER),
    "generator": (lambda: (c for c in (Fraction(0), Fraction(-1))), EITHER),
}

A = Fraction(1, 2)
X = spec.parse("01..1.0.", A)  # a ring of 8 sites, admissible for v = 1
JAM_X = spec.parse("..001.", A)  # the jam x[2, 3] on the line
PARTICLES = spec.parse_signed("0 . . 1 . . -1", A)  # admissible (e:adm)


def _batch() -> Any:
    return impl.to_batch([X, X], A)[0]


#: function id -> (function, positional args, keyword args): a valid call each.
API: dict[str, tuple[Callable[..., object], tuple, dict]] = {
    "spec.accelerate": (spec.accelerate, (X, A), {"v": 1, "boundary": "ring"}),
    "spec.basin_by_dynamics": (spec.basin_by_dynamics, (JAM_X, 2, 3, A), {"v": 1}),
    "spec.basin_by_theorem": (spec.basin_by_theorem, (JAM_X, 2, 3, A), {}),
    "spec.check_admissible": (spec.check_admissible, (X,), {"v": 1, "boundary": "ring"}),
    "spec.density": (spec.density, (X,), {"n": 0, "m": 7}),
    "spec.fundamental_diagram": (spec.fundamental_diagram, (Fraction(1, 3), A), {"v": 1}),
    "spec.gamma1": (spec.gamma1, (A,), {"v": 1}),
    "spec.gamma2": (spec.gamma2, (), {"v": 1}),
    "spec.is_admissible": (spec.is_admissible, (X,), {"v": 1, "boundary": "ring"}),
    "spec.jam_history": (spec.jam_history, (JAM_X, 2, 3, A, 1, 5), {}),
    "spec.jams": (spec.jams, (X,), {"boundary": "ring"}),
    "spec.lifetime": (spec.lifetime, (JAM_X, 2, 3, A), {"v": 1, "horizon": 20}),
    "spec.lifetime_by_theorem": (spec.lifetime_by_theorem, (JAM_X, 2, 3, A), {}),
    "spec.n_holes": (spec.n_holes, (X, 0, 7), {}),
    "spec.n_particles": (spec.n_particles, (X, 0, 7), {}),
    "spec.orbit": (spec.orbit, (X, A), {"v": 1, "steps": 3, "boundary": "ring"}),
    "spec.parse": (spec.parse, ("01..1.", A), {}),
    "spec.parse_signed": (spec.parse_signed, ("1 . -1", A), {"origin": 0}),
    "spec.positive": (spec.positive, (A, "a"), {}),
    "spec.to_fraction": (spec.to_fraction, (A, "a"), {}),
    "spec.render": (spec.render, (X, A), {"sep": None}),
    "spec.render_signed": (spec.render_signed, (PARTICLES, A, 0, 3), {"sep": None}),
    "spec.sigma": (spec.sigma, (X,), {"boundary": "ring"}),
    "spec.signed_admissible": (spec.signed_admissible, (PARTICLES,), {"v": 1}),
    "spec.signed_step": (spec.signed_step, (PARTICLES, A), {"v": 1, "reading": "figure"}),
    "spec.space_average_velocity": (spec.space_average_velocity, (X,), {}),
    "spec.step": (spec.step, (X, A), {"v": 1, "boundary": "ring"}),
    "spec.time_average_velocity": (spec.time_average_velocity, (X, A), {"v": 1}),
    "spec.travel": (spec.travel, (X, A), {"v": 1, "steps": 3, "boundary": "ring"}),
    "spec.w": (spec.w, (Fraction(0), A), {}),
    "spec.weight": (spec.weight, (JAM_X, 2, 3, A), {}),
    "impl.step": (impl.step, (X, A), {"v": 1, "boundary": "ring", "backend": "numpy"}),
    "impl.run": (impl.run, (X, A), {"v": 1, "steps": 3, "boundary": "ring", "backend": "numpy"}),
    "impl.state": (impl.state, (X, A), {"v": 1, "boundary": "ring", "backend": "numpy"}),
    "impl.time_average_velocity": (
        impl.time_average_velocity,
        (X, A),
        {"v": 1, "backend": "numpy"},
    ),
    "impl.to_batch": (impl.to_batch, ([X, X], A), {"v": 1}),
    "impl.batch_step": (impl.batch_step, (_batch(), 1, 2, 2), {"backend": "numpy"}),
    "impl.batch_run": (impl.batch_run, (_batch(), 1, 2, 2), {"steps": 2, "backend": "numpy"}),
    "impl.from_batch": (impl.from_batch, (_batch(), 2), {}),
    "impl.kernels": (impl.kernels, (), {"backend": "numpy"}),
    "impl.Ring.from_config": (impl.Ring.from_config, (X, A), {"v": 1, "backend": "numpy"}),
    "impl.Line.from_config": (impl.Line.from_config, (JAM_X, A), {"v": 1, "backend": "numpy"}),
    "impl.Ring.from_arrays": (
        impl.Ring.from_arrays,
        ([0, 1, 4, 6], [0, 2, 2, 0], 8, A),
        {"v": 1, "scale": 2, "backend": "numpy"},
    ),
    "impl.Ring.run": (
        lambda steps=2, record=False: impl.Ring.from_config(X, A, backend="numpy").run(
            steps, record=record
        ),
        (),
        {"steps": 2, "record": False},
    ),
    "impl.Ring.time_average_velocity": (
        lambda max_steps=100: impl.Ring.from_config(X, A, backend="numpy").time_average_velocity(
            max_steps
        ),
        (),
        {"max_steps": 100},
    ),
    "impl.Units": (impl.Units, (1, 2, 2), {}),
}


def _fmt(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


#: The classes tried in each kind of argument (docs/RELIABILITY.md).
KINDS: dict[str, list[str]] = {
    "config": [
        "None",
        "bytes",
        "set",
        "dict",
        "object",
        "list-of-str",
        "str-junk",
        "str-arabic-digit",
        "zero",
        "float-0.5",
        "nan",
        "empty-tuple",
        "generator",
        "numpy-int64",
    ],
    "rational": [
        "None",
        "bytes",
        "set",
        "object",
        "complex",
        "nan",
        "inf",
        "-inf",
        "float-0.1",
        "true",
        "zero",
        "negative",
        "huge",
        "str-1e999999999",
        "str-1e-999999999",
        "str-arabic-digit",
        "str-fullwidth-digit",
        "str-empty",
        "str-long",
        "numpy-float",
    ],
    "integer": [
        "None",
        "bytes",
        "object",
        "nan",
        "inf",
        "float-0.5",
        "true",
        "negative",
        "huge",
        "2**63",
        "numpy-int64",
        "negative-fraction",
        "str-arabic-digit",
        "str-empty",
    ],
    "text": [
        "None",
        "bytes",
        "set",
        "object",
        "zero",
        "str-empty",
        "str-arabic-digit",
        "str-long",
        "list-of-str",
    ],
    "flag": ["None", "zero", "str-empty", "object"],
}
#: Parameter name -> kind; a parameter not named here is a configuration.
KIND_OF = {
    **dict.fromkeys(["a", "v", "z", "rho", "value"], "rational"),
    **dict.fromkeys(
        ["n", "m", "steps", "horizon", "origin", "start", "stop", "p", "q", "vq", "length"],
        "integer",
    ),
    **dict.fromkeys(["scale", "max_steps"], "integer"),
    **dict.fromkeys(["boundary", "reading", "backend", "text", "sep", "name"], "text"),
    **dict.fromkeys(["record", "check"], "flag"),
}
#: Arguments whose default is None or that are free labels: None or any string there may
#: be accepted, so a bad value there must only not crash.
LENIENT = {
    ("spec.positive", "name"),
    ("spec.to_fraction", "name"),
    ("spec.render", "sep"),
    ("spec.render_signed", "sep"),
    ("spec.density", "n"),
    ("spec.density", "m"),
    ("spec.lifetime", "horizon"),
    ("impl.Ring.time_average_velocity", "max_steps"),
    ("impl.Ring.run", "record"),
    ("spec.parse", "text"),  # "" is the empty configuration, "1" * 10000 a long one
    ("spec.parse_signed", "text"),
}


def parameter_names(fn: Callable[..., object]) -> list[str]:
    import inspect

    return [p for p in inspect.signature(fn).parameters if p not in ("self", "cls")]


def api_calls() -> list[Call]:
    """Every public function's valid call, then each argument replaced by each bad value
    of its kind."""
    calls = []
    for name, (fn, args, kwargs) in API.items():
        calls.append(
            Call(f"{name}(valid)", lambda fn=fn, a=args, k=kwargs: fn(*a, **k), MUST_ACCEPT)
        )
        names = parameter_names(fn)
        slots = [(k, names[k]) for k in range(len(args))] + [(None, key) for key in kwargs]
        for position, param in slots:
            for label in KINDS[KIND_OF.get(param, "config")]:
                make, expect = BAD_VALUES[label]

                def thunk(fn=fn, args=args, kwargs=kwargs, position=position, key=param, make=make):
                    a, k = list(args), dict(kwargs)
                    if position is not None:
                        a[position] = make()
                    else:
                        k[key] = make()
                    return fn(*a, **k)

                if (name, param) in LENIENT and expect == MUST_REFUSE:
                    expect = EITHER
                calls.append(Call(f"{name}({param}={label})", thunk, expect))
    return calls + SPECIFIC


def _c(ident: str, thunk: Callable[[], object], expect: str = EITHER) -> Call:
    return Call(ident, thunk, expect)


#: The reproducers of issue 10, section 1 (API), and the valid inputs it says are refused.
SPECIFIC: list[Call] = [
    _c("spec.parse(None, a)", lambda: spec.parse(None, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.parse(5, a)", lambda: spec.parse(5, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.parse(b'01', a)", lambda: spec.parse(b"01", A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.parse(['0'], a)", lambda: spec.parse(["0"], A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.parse('\u0663', a)", lambda: spec.parse("\u0663", A), MUST_REFUSE),
    _c("spec.parse('\uff10', a)", lambda: spec.parse("\uff10", A), MUST_REFUSE),
    _c("spec.step({0, -1}, a)", lambda: spec.step({0, -1}, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.step(None, a)", lambda: spec.step(None, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.step(5, a)", lambda: spec.step(5, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.lifetime(x, 5.0, 6.0, a)", lambda: spec.lifetime(JAM_X, 5.0, 6.0, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c(
        "spec.basin_by_theorem(x, 5.0, 6.0, a)",
        lambda: spec.basin_by_theorem(JAM_X, 5.0, 6.0, A),  # type: ignore[arg-type]
        MUST_REFUSE,
    ),
    _c("spec.weight(x, 0.5, 6, a)", lambda: spec.weight(JAM_X, 0.5, 6, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.density(x, 0.5, 3)", lambda: spec.density(JAM_X, 0.5, 3), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.render(['x'], a)", lambda: spec.render(["x"], A), MUST_REFUSE),  # type: ignore[list-item]
    _c("spec.signed_step(None, a)", lambda: spec.signed_step(None, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("spec.signed_step([5], a)", lambda: spec.signed_step([5], A), MUST_REFUSE),  # type: ignore[list-item]
    _c(
        "spec.signed_step(p, a, reading=['figure'])",
        lambda: spec.signed_step(PARTICLES, A, reading=["figure"]),  # type: ignore[arg-type]
        MUST_REFUSE,
    ),
    _c(
        "spec.parse_signed('1 . -1', a, origin=0.5)",
        lambda: spec.parse_signed("1 . -1", A, origin=0.5),  # type: ignore[arg-type]
        MUST_REFUSE,
    ),
    _c(
        "spec.basin_by_theorem(x, n, m, 1/3000)",
        lambda: spec.basin_by_theorem(
            spec.parse("0" * 50 + ".", Fraction(1, 3000)), 0, 49, Fraction(1, 3000)
        ),
    ),
    _c(
        "spec.time_average_velocity(x, 1/10**6)",
        lambda: spec.time_average_velocity(spec.parse("0.0.", 1), Fraction(1, 10**6)),
    ),
    _c("spec.orbit(x, a, steps=10**12)", lambda: spec.orbit(X, A, steps=10**12)),
    _c("impl.run(None, a)", lambda: impl.run(None, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("impl.run(5, a)", lambda: impl.run(5, A), MUST_REFUSE),  # type: ignore[arg-type]
    _c("impl.run(generator, a)", lambda: impl.run((c for c in X), A, backend="numpy")),
    _c(
        "impl.run(x, a, steps=np.int64(5))",
        lambda: impl.run(X, A, steps=np.int64(5), backend="numpy"),
        MUST_ACCEPT,
    ),
    _c(
        "impl.run(x, a, steps=10**12)",
        lambda: impl.run(X, A, steps=10**12, backend="numpy"),
    ),
    _c(
        "impl.Ring.run(np.int64(2))",
        lambda: impl.Ring.from_config(X, A, backend="numpy").run(np.int64(2)),
        MUST_ACCEPT,
    ),
    _c(
        "impl.batch_run(X, 1, 2, 2, np.int64(2))",
        lambda: impl.batch_run(_batch(), 1, 2, 2, np.int64(2), backend="numpy"),
        MUST_ACCEPT,
    ),
    _c(
        "spec.lifetime(x, 2, 3, a, horizon=np.int64(3))",
        lambda: spec.lifetime(JAM_X, 2, 3, A, horizon=np.int64(3)),
        MUST_ACCEPT,
    ),
    _c(
        "impl.batch_step([[0, -1], [0]], 1, 2, 2)",
        lambda: impl.batch_step([[0, -1], [0]], 1, 2, 2),
        MUST_REFUSE,
    ),
    _c("impl.from_batch(X, 0)", lambda: impl.from_batch(_batch(), 0), MUST_REFUSE),
    _c(
        "impl.Ring.run(10**11, record=True)",
        lambda: impl.Ring.from_config(X, A, backend="numpy").run(10**11, record=True),
    ),
    _c(
        "impl.Ring.from_arrays([0], [0], 2**40, 1).to_config()",
        lambda: impl.Ring.from_arrays([0], [0], 2**40, 1, backend="numpy").to_config(),
    ),
    _c(
        "impl.time_average_velocity(x, 1/10**6)",
        lambda: impl.time_average_velocity(spec.parse("0.0.", 1), Fraction(1, 10**6)),
    ),
]


def _model_inputs_torus() -> object:
    from blank_traffic.strategies import model_inputs

    return model_inputs(boundary="torus")


SPECIFIC.append(_c("strategies.model_inputs(boundary='torus')", _model_inputs_torus, MUST_REFUSE))


# --- the command line --------------------------------------------------------------------

BAD_TEXT = [
    "",
    " ",
    "-1",
    "0",
    "1/0",
    "abc",
    "nan",
    "inf",
    "-inf",
    "1e999999999",
    "1e-999999999",
    "1e99999999",
    "1e309",
    "1e30",
    "\u0663",
    "\uff10",
    "9223372036854775808",
    "4611686018427387904",
    "1000000000000",
    "1/3",
    "1.5",
    "0x10",
    "1_000",
    "--",
    "1" * 5000,
    "/nonexistent/x.json",
    "/proc/x",
]

#: (template, the slot's index in it, what a bad value there must give).
CLI_TEMPLATES: list[list[str]] = [
    ["simulate", "01..1.", "--a", "1/2", "--v", "1", "--steps", "3", "--boundary", "ring"],
    ["simulate", "--random", "4", "12", "--a", "1/2", "--v", "2", "--steps", "5", "--seed", "1"],
    ["prove", "order-and-collision", "--timeout", "30", "--json", "@JSON"],
    ["simulate", "01..1.", "--a", "1/2", "--max-work", "1000", "--max-memory", "1G"],
    ["simulate", "..001.", "--a", "1/2", "--boundary", "line", "--jams", "--basin", "printed"],
    ["simulate", "0 . . 1 . . -1", "--a", "1/2", "--signed", "--reading", "figure"],
    ["simulate", "01..1.", "--a", "1/2", "--json", "@JSON"],
    ["simulate", "--config-file", "config.txt", "--a", "1/2"],
    ["examples", "fig2"],
    ["conformance", "--vectors", "/nonexistent-folder", "--timeout", "1", "--report", "@JSON"],
    [
        "fd",
        "--a",
        "1/2",
        "--v",
        "1",
        "--length",
        "6",
        "--densities",
        "1/3",
        "--seeds",
        "1",
        "--seed",
        "0",
        "--json",
        "@JSON",
    ],
    [
        "hysteresis",
        "--a",
        "1/2",
        "--v",
        "1",
        "--length",
        "6",
        "--protocol",
        "gentle",
        "--seed",
        "0",
        "--json",
        "@JSON",
    ],
    ["atlas", "--a", "1/2", "--v", "2", "--max-length", "4", "--json", "@JSON"],
    ["fd", "--from", "@JSON"],
]
#: Positions of the values to replace in each template (not the option names).
CLI_SLOTS = [
    [1, 3, 5, 7, 9],
    [2, 3, 5, 7, 9, 11],
    [1, 3, 5],
    [5, 7],
    [8],
    [1, 6],
    [5],
    [2],
    [1],
    [2, 4, 6],
    [2, 4, 6, 8, 10, 12, 14],
    [2, 4, 6, 8, 10, 12],
    [2, 4, 6, 8],
    [2],
]

CLI_SPECIFIC = [
    ["simulate", "--random", "10", "30", "--a", "1/2", "--v", "4611686018427387904"],
    ["simulate", "--random", "10", "30", "--a", "1/2", "--v", "1e30"],
    ["simulate", "--random", "1", "9223372036854775808", "--a", "1/2"],
    ["simulate", "--random", "1000000000", "1000000000", "--a", "1/2"],
    ["simulate", "--random", "3", "10", "--a", "1/2", "--seed", "-1"],
    ["simulate", "--random", "10", "30", "--a", "1/2", "--steps", "1000000000000"],
    ["prove", "num-part", "--timeout", "inf"],
    ["prove", "num-part", "--timeout", "nan"],
    ["prove", "num-part", "--timeout", "1e309"],
    ["prove", "num-part", "--json", "/nonexistent/x.json"],
    ["simulate", "01..1.", "--a", "1e999999999"],
    ["simulate", "01..1.", "--a", "1e-999999999"],
    ["simulate", "01..1.", "--a", "1/2", "--v", "1e99999999"],
    ["simulate", "01..1.", "--a", "1/2", "--steps", "1000000000000"],
    ["simulate", "01..1.", "--a"],
    ["simulate", "01..1."],
    ["simulate", "01..1.", "--a", "1/2", "--bogus"],
    ["simulate", "01..1.", "--a", "1/2", "--boundary"],
    ["simulate", "01..1.", "--a", "1/2", "--boundary", "torus"],
    ["simulate", "01..1.", "--a", "1/2", "extra"],
    ["simulate", "--random", "1", "--a", "1/2"],
    ["bogus"],
    [],
    ["--bogus"],
    ["prove", "no-such-check"],
    ["prove", "num-part", "--timeout"],
    ["prove", "num-part", "--json"],
    ["prove", "num-part", "--json", "/"],
    ["prove", "num-part", "--json", "/proc/x.json"],
    ["prove", "num-part", "--json", ""],
]

WARM_CLI = [
    ["fd", "--length", "6", "--densities", "1/3", "--seeds", "1"],
    ["hysteresis", "--length", "6"],
    ["atlas", "--max-length", "3"],
]

VALID_CLI = [
    ["simulate", "01..1.", "--a", "1/2"],
    ["simulate", "0.", "--a", "1/2", "--boundary", "line", "--steps", "2"],
    ["simulate", "--random", "4", "12", "--a", "1/2", "--steps", "5"],
    ["--help"],
    ["simulate", "--help"],
    ["prove", "--help"],
]


def cli_id(argv: list[str]) -> str:
    """The call as it is reported: long arguments abbreviated as 'c'*n."""
    parts = [f"'{a[0]}'*{len(a)}" if len(a) > 40 and len(set(a)) == 1 else a for a in argv]
    return " ".join(parts) or "(no arguments)"


def cli_calls() -> list[list[str]]:
    """Each template with each slot replaced by each bad text (@JSON: a writable path)."""
    out = []
    for template, slots in zip(CLI_TEMPLATES, CLI_SLOTS, strict=True):
        base = list(template)
        for slot in slots:
            for value in BAD_TEXT:
                argv = list(base)
                argv[slot] = value
                out.append(argv)
    return out + CLI_SPECIFIC


#: Failures known and still open, each for its owner to fix (docs/RELIABILITY.md): the
#: exact calls, so that each fix shows.  Empty since issue 10's last open items were fixed;
#: kept for future use: a listed call that passes fails the test (the list is stale and
#: would hide a regression of that call), as does any failure not listed.
OPEN_API: set[str] = set()
OPEN_CLI: set[str] = set()


def _report(found: dict[str, str], open_: set[str], what: str) -> None:
    """Fail on a failure not in ``open_``, and on a listed one that now passes (a fix has
    landed: remove it from the list, so that the list cannot hide a regression)."""
    new = {k: v for k, v in found.items() if k not in open_}
    fixed = sorted(open_ - set(found))
    lines = [f"{k}: {v}" for k, v in sorted(new.items())]
    assert not new, f"{what}: {len(new)} new failures:\n" + "\n".join(lines)
    assert not fixed, f"{what}: listed as open but passing now, remove from OPEN: {fixed}"


def test_report_fails_on_a_stale_open_entry() -> None:
    """The mechanism itself: an unlisted failure and a listed pass both fail."""
    _report({"f(x)": "hang"}, {"f(x)"}, "API")  # listed and still failing: fine
    with pytest.raises(AssertionError, match="new failures"):
        _report({"f(x)": "hang"}, set(), "API")
    with pytest.raises(AssertionError, match="remove from OPEN: \\['f\\(x\\)'\\]"):
        _report({}, {"f(x)"}, "API")


@pytest.fixture(scope="module")
def warm() -> None:
    """Compile and import once in the parent, so the children start warm (importing z3
    and sympy alone can take longer than the bound on a loaded machine)."""
    pytest.importorskip("z3")
    import blank_traffic.proofs.checks  # noqa: F401

    impl.run(X, A, steps=2)
    from blank_traffic.cli import main

    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        main(["simulate", "--random", "4", "12", "--a", "1/2", "--steps", "2"])
        for argv in WARM_CLI:  # the experiments' first run compiles and imports
            main(argv)


def test_api_campaign(warm: None) -> None:
    calls = api_calls()
    assert len(calls) >= 1000
    results = run_isolated([lambda c=c: classify_api(c.run) for c in calls])
    _report(failures(calls, results), OPEN_API, "API")


def test_cli_campaign(warm: None, tmp_path: Any) -> None:
    argvs = cli_calls()
    calls = [Call(cli_id(a), lambda: None, EITHER) for a in argvs]
    calls += [Call(cli_id(a), lambda: None, MUST_ACCEPT) for a in VALID_CLI]
    path = str(tmp_path / "report.json")
    argvs = [[path if a == "@JSON" else a for a in argv] for argv in argvs + VALID_CLI]
    assert len(argvs) >= 300
    results = run_isolated([lambda a=a: classify_cli(a) for a in argvs], cwd=str(tmp_path))
    _report(failures(calls, results), OPEN_CLI, "CLI")


@settings(max_examples=150)
@given(text=st.text(max_size=30), a=st.one_of(st.text(max_size=12), st.fractions(), st.floats()))
def test_parse_any_text(text: str, a: object) -> None:
    [(outcome, seconds)] = run_isolated(
        [lambda: classify_api(lambda: spec.step(spec.parse(text, a), a))]  # type: ignore[arg-type]
    )
    assert outcome in (OK, REFUSED) and seconds <= BOUND, (text, a, outcome, seconds)


@settings(max_examples=150)
@given(
    argv=st.lists(
        st.one_of(
            st.sampled_from(
                ["simulate", "prove", "--a", "--v", "--steps", "--boundary", "--random", "--seed"]
            ),
            st.sampled_from(BAD_TEXT[:24]),
            st.text(alphabet="01.a/ -", max_size=8),
        ),
        max_size=6,
    )
)
def test_any_short_command_line(
    warm: None, tmp_path_factory: pytest.TempPathFactory, argv: list[str]
) -> None:
    if "prove" in argv:  # a valid prove runs checks for longer than the bound
        argv = [a for a in argv if a != "prove"] or ["--bogus"]
    [(outcome, seconds)] = run_isolated(
        [lambda: classify_cli(argv)], cwd=str(tmp_path_factory.getbasetemp())
    )
    assert outcome in (OK, REFUSED) and seconds <= BOUND, (argv, outcome, seconds)


# --- issue 17: the families of the commands added since issue 10 ---------------------------
#
# Generated, not listed: each family crosses a command's options with the classes of bad
# input of its kind (paths of every kind, corrupted --from files, scheduler addresses,
# options beside --from) and their valid neighbours.  The CLI lines run in-process in the
# forked children of ``run_isolated`` (``blank_traffic.cli.main(argv)``); a few
# subprocess smoke lines check the installed entry point.  A line expected to succeed
# must exit 0; one expected to be refused must exit 2 with one line on stderr; a path's
# check after the line (a symlink still a link, a device still a device, a folder still a
# folder, a file refused still as it was) is part of the outcome.

import stat as _stat  # noqa: E402
import subprocess as _subprocess  # noqa: E402
import sys as _sys  # noqa: E402
from pathlib import Path as _Path  # noqa: E402

from blank_traffic.experiments import atlas as _atlas  # noqa: E402
from blank_traffic.experiments import common as _common  # noqa: E402
from blank_traffic.experiments import fd as _fd  # noqa: E402
from blank_traffic.experiments import hysteresis as _hysteresis  # noqa: E402
from blank_traffic.experiments import report as _report_module  # noqa: E402
from blank_traffic.spec import constructions as _constructions  # noqa: E402
from blank_traffic.support import output as _output  # noqa: E402
from blank_traffic.support import sweep as _sweep  # noqa: E402

from blank_traffic import strategies as _strategies  # noqa: E402

ROOT = os.geteuid() == 0
OLD_TEXT = '{"old": true}\n'

#: command -> (a cheap valid run, its output options)
OUTPUT_COMMANDS: dict[str, tuple[list[str], list[str]]] = {
    "simulate": (
        ["simulate", "01..1.", "--a", "1/2", "--steps", "2"],
        ["--json", "--png", "--svg"],
    ),
    "fd": (
        ["fd", "--length", "6", "--densities", "1/3", "--starts", "jammed"],
        ["--json", "--png", "--svg"],
    ),
    "hysteresis": (["hysteresis", "--length", "4"], ["--json", "--png", "--svg"]),
    "atlas": (["atlas", "--max-length", "2"], ["--json", "--png", "--svg"]),
    "prove": (["prove", "num-part", "--quiet"], ["--json"]),
}
PICTURE = {"--png": "png", "--svg": "svg"}


@dataclass(frozen=True)
class Line:
    """One CLI line of the families: argv, what it must give, and a check after it."""

    id: str
    argv: list[str]
    expect: str
    after: Callable[[], str | None] = lambda: None
    family: str = ""
    command: str = ""


def _run_line(line: Line) -> str:
    outcome = classify_cli(line.argv)
    if outcome.startswith("bad"):
        return outcome
    problem = line.after()
    return f"bad: after the line: {problem}" if problem else outcome


def _unchanged(path: _Path, text: str) -> Callable[[], str | None]:
    return lambda: None if path.read_text() == text else f"{path.name} changed"


def _still(path: _Path, test: Callable[[int], bool], what: str) -> Callable[[], str | None]:
    return lambda: None if test(os.lstat(path).st_mode) else f"{path.name} is no longer {what}"


def _link_kept(link: _Path, target: _Path) -> Callable[[], str | None]:
    def check() -> str | None:
        if not link.is_symlink():
            return f"{link.name}: the symlink was replaced"
        if target.exists() and target.stat().st_size == 0:
            return f"{target.name}: empty"
        return None

    return check


def path_kinds(folder: _Path, option: str, serial: int) -> list[tuple[str, str, str, Callable]]:
    """(kind, path, expectation, check after) for one output option: every kind of path
    the writer rules name, built in ``folder`` (fresh names per line, ``serial``)."""
    suffix = PICTURE.get(option, "json")
    stem = f"o{serial}"
    out: list[tuple[str, str, str, Callable]] = []
    new = folder / f"{stem}.{suffix}"
    out.append(
        ("new file", str(new), MUST_ACCEPT, lambda p=new: None if p.stat().st_size else "empty")
    )
    old = folder / f"{stem}-old.{suffix}"
    old.write_text(OLD_TEXT)
    out.append(
        (
            "existing file",
            str(old),
            MUST_ACCEPT,
            lambda p=old: None if p.read_text() != OLD_TEXT else "not replaced",
        )
    )
    target = folder / f"{stem}-target.{suffix}"
    target.write_text(OLD_TEXT)
    link = folder / f"{stem}-link.{suffix}"
    link.symlink_to(target)
    out.append(("symlink", str(link), MUST_ACCEPT, _link_kept(link, target)))
    dangling = folder / f"{stem}-dangling.{suffix}"
    dangling.symlink_to(folder / f"{stem}-nowhere.{suffix}")
    out.append(
        (
            "dangling symlink",
            str(dangling),
            MUST_ACCEPT,
            _link_kept(dangling, folder / f"{stem}-nowhere.{suffix}"),
        )
    )
    sub = folder / f"{stem}-dir"
    sub.mkdir()
    out.append(("folder", str(sub), MUST_REFUSE, _still(sub, _stat.S_ISDIR, "a folder")))
    out.append(
        ("folder with slash", str(sub) + "/", MUST_REFUSE, _still(sub, _stat.S_ISDIR, "a folder"))
    )
    out.append(
        ("missing folder", str(folder / "missing" / f"x.{suffix}"), MUST_REFUSE, lambda: None)
    )
    out.append(("empty", "", MUST_REFUSE, lambda: None))
    out.append(("blank", "   ", MUST_REFUSE, lambda: None))
    out.append(("/proc", f"/proc/x.{suffix}", MUST_REFUSE, lambda: None))
    out.append(
        ("name too long", str(folder / ("n" * 300 + f".{suffix}")), MUST_REFUSE, lambda: None)
    )
    if option == "--json":
        out.append(("dash", "-", MUST_ACCEPT, lambda: None))
        out.append(("/dev/stdout", "/dev/stdout", MUST_ACCEPT, lambda: None))
    else:
        out.append(("dash", "-", MUST_REFUSE, lambda: None))
        for bad in ("jpg", "pdf", "json", "png.txt"):
            if bad != suffix:
                path = folder / f"{stem}-bad.{bad}"
                out.append(
                    (
                        f"suffix .{bad}",
                        str(path),
                        MUST_REFUSE,
                        lambda p=path: "written" if p.exists() else None,
                    )
                )
        path = folder / f"{stem}-noext"
        out.append(
            ("no suffix", str(path), MUST_REFUSE, lambda p=path: "written" if p.exists() else None)
        )
        upper = folder / f"{stem}-upper.{suffix.upper()}"
        out.append(
            (
                "upper-case suffix",
                str(upper),
                MUST_ACCEPT,
                lambda p=upper: None if p.exists() else "missing",
            )
        )
    if ROOT:
        null = folder / f"{stem}-null"
        os.mknod(null, 0o666 | _stat.S_IFCHR, os.makedev(1, 3))
        full = folder / f"{stem}-full"
        os.mknod(full, 0o666 | _stat.S_IFCHR, os.makedev(1, 7))
        block = folder / f"{stem}-block"
        os.mknod(block, 0o666 | _stat.S_IFBLK, os.makedev(7, 0))
        if option == "--json":
            out.append(
                ("char device", str(null), MUST_ACCEPT, _still(null, _stat.S_ISCHR, "a device"))
            )
            out.append(
                ("full device", str(full), MUST_REFUSE, _still(full, _stat.S_ISCHR, "a device"))
            )
        out.append(
            (
                "block device",
                str(block),
                MUST_REFUSE,
                _still(block, _stat.S_ISBLK, "a block device"),
            )
        )
    return out


def output_lines(folder: _Path) -> list[Line]:
    """Every command's every output option on every kind of path; pairs of outputs on one
    path; with pictures drawn only where the path is a new file (drawing is slow)."""
    lines: list[Line] = []
    serial = 0
    for command, (base, options) in OUTPUT_COMMANDS.items():
        for option in options:
            for kind, path, expect, after in path_kinds(folder, option, serial):
                serial += 1
                if (
                    option in PICTURE
                    and expect == MUST_ACCEPT
                    and kind != ("new file" if option == "--png" else "symlink")
                ):
                    continue
                argv = [*base, option, path]
                lines.append(Line(cli_id(argv), argv, expect, after, "outputs", command))
        if len(options) > 1:  # two outputs naming one path, by one name or two
            same = folder / f"same{serial}.png"
            alias = folder / f"alias{serial}.png"
            alias.symlink_to(same)
            for first, second in (("--json", "--png"), ("--png", "--svg"), ("--json", "--svg")):
                for other in (same, alias):
                    argv = [*base, first, str(same), second, str(other)]
                    lines.append(
                        Line(
                            cli_id(argv),
                            argv,
                            MUST_REFUSE,
                            lambda p=same: "written" if p.exists() else None,
                            "outputs",
                            command,
                        )
                    )
            argv = [*base, "--json", "-", "--json", "/dev/stdout"]  # argparse: the last one
            lines.append(Line(cli_id(argv), argv, MUST_ACCEPT, lambda: None, "outputs", command))
    return lines


def _valid_outputs(folder: _Path) -> dict[str, _Path]:
    """One valid JSON file of each command, made in the parent (warm)."""
    import matplotlib.pyplot  # noqa: F401 - the children draw warm

    from blank_traffic.cli import main

    files = {
        "fd": (["fd", "--length", "8", "--densities", "1/4,1/2", "--seeds", "2"], "fd.json"),
        "hysteresis": (
            ["hysteresis", "--length", "5", "--protocol", "random", "--seeds", "2"],
            "hy.json",
        ),
        "atlas": (["atlas", "--max-length", "3"], "at.json"),
    }
    out = {}
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        for kind, (argv, name) in files.items():
            path = folder / name
            picture = str(folder / f"warm-{kind}.png")
            assert main([*argv, "--json", str(path), "--png", picture]) == 0
            os.unlink(picture)
            out[kind] = path
    return out


def _leaves(data: object, where: tuple = (), depth: int = 0) -> Iterator[tuple]:
    """Paths to the fields of a JSON value (dict keys, the first entry of a list)."""
    if depth > 4:
        return
    if isinstance(data, dict):
        for key, value in data.items():
            yield (*where, key)
            yield from _leaves(value, (*where, key), depth + 1)
    elif isinstance(data, list) and data:
        yield (*where, 0)
        yield from _leaves(data[0], (*where, 0), depth + 1)


#: Replacements of a field: name -> the JSON text put there.
FIELD_VALUES = {
    "null": "null",
    "text": '"x"',
    "negative": "-1",
    "list": "[]",
    "object": "{}",
    "huge-exponent": '"1e999999999"',
    "bad-fraction": '"1/0"',
    "NaN": "NaN",
    "big-int": "1" + "0" * 5000,
}
SENTINEL = "\u0000FIELD\u0000"


def _set(data: Any, where: tuple, value: Any) -> Any:
    copy = json.loads(json.dumps(data))
    node = copy
    for key in where[:-1]:
        node = node[key]
    if value is _DELETE:
        del node[where[-1]]
    else:
        node[where[-1]] = value
    return copy


_DELETE = object()


def from_lines(folder: _Path, valid: dict[str, _Path]) -> list[Line]:
    """--from FILE: each field of each command's valid output deleted or replaced by each
    bad value; broken files as a whole; the valid files themselves (also with --json: the
    checked copy)."""
    lines: list[Line] = []
    serial = 0
    for kind, path in valid.items():
        data = json.loads(path.read_text())
        argv = [kind, "--from", str(path)]
        lines.append(Line(cli_id(argv), argv, MUST_ACCEPT, lambda: None, "from", kind))
        copy = folder / f"copy-{kind}.json"
        argv = [kind, "--from", str(path), "--json", str(copy)]
        lines.append(
            Line(
                cli_id(argv),
                argv,
                MUST_ACCEPT,
                lambda c=copy, p=path: (
                    None
                    if json.loads(c.read_text()) == json.loads(p.read_text())
                    else "copy differs"
                ),
                "from",
                kind,
            )
        )
        for where in _leaves(data):
            if where[:1] == ("provenance",):
                continue
            label = ".".join(str(k) for k in where)
            required = isinstance(where[-1], str)
            for name, text in [("deleted", None), *FIELD_VALUES.items()]:
                if name == "deleted" and not required:
                    continue
                serial += 1
                bad = folder / f"from{serial}.json"
                if text is None:
                    body = json.dumps(_set(data, where, _DELETE))
                else:
                    body = json.dumps(_set(data, where, SENTINEL)).replace(
                        json.dumps(SENTINEL), text
                    )
                bad.write_text(body)
                argv = [kind, "--from", str(bad)]
                expect = MUST_REFUSE if name in ("NaN", "big-int") else EITHER
                lines.append(
                    Line(
                        f"{kind} --from <{label} {name}>", argv, expect, lambda: None, "from", kind
                    )
                )
    whole_files = {
        "truncated": lambda text: text[: len(text) // 2],
        "empty": lambda text: "",
        "{}": lambda text: "{}",
        "[]": lambda text: "[]",
        "kind only": lambda text: '{"kind": "blank-traffic %s"}',
        "deep": lambda text: "[" * 200_000 + "]" * 200_000,
        "deep kind": lambda text: (
            '{"kind": "blank-traffic %s", "points": ' + "[" * 100_000 + "]" * 100_000 + "}"
        ),
        "not UTF-8": lambda text: "\udcff",
        "garbage": lambda text: "not json at all",
        "NaN": lambda text: "NaN",
        "big int": lambda text: "9" * 5000,
    }
    for kind, path in valid.items():
        for name, make in whole_files.items():
            serial += 1
            bad = folder / f"whole{serial}.json"
            body = make(path.read_text())
            body = body.replace("%s", kind) if "%s" in body else body
            bad.write_bytes(body.encode("utf-8", errors="surrogateescape"))
            for extra in ([], ["--png", str(folder / f"never{serial}.png")]):
                argv = [kind, "--from", str(bad), *extra]
                lines.append(
                    Line(
                        f"{kind} --from <{name}> {' '.join(extra[:1])}",
                        argv,
                        MUST_REFUSE,
                        lambda: None,
                        "from",
                        kind,
                    )
                )
        for target in (folder / "none.json", folder):
            argv = [kind, "--from", str(target)]
            lines.append(Line(cli_id(argv), argv, MUST_REFUSE, lambda: None, "from", kind))
        other = next(p for k, p in valid.items() if k != kind)
        argv = [kind, "--from", str(other)]
        lines.append(Line(cli_id(argv), argv, MUST_REFUSE, lambda: None, "from", kind))
        argv = [kind, "--from", str(path), "--json", str(path)]  # would overwrite its input
        lines.append(
            Line(cli_id(argv), argv, MUST_REFUSE, _unchanged(path, path.read_text()), "from", kind)
        )
    return lines


#: command -> run parameters that --from would ignore, with a value each
RUN_PARAMETERS = {
    "fd": [
        ("--a", "1/2"),
        ("--v", "1"),
        ("--length", "6"),
        ("--densities", "1/3"),
        ("--starts", "free"),
        ("--seeds", "1"),
        ("--seed", "0"),
        ("--max-work", "1000"),
        ("--scheduler", "tcp://127.0.0.1:8786"),
    ],
    "hysteresis": [
        ("--a", "1/2"),
        ("--v", "1"),
        ("--length", "6"),
        ("--protocol", "gentle"),
        ("--seed", "0"),
        ("--seeds", "1"),
        ("--max-work", "1000"),
        ("--scheduler", "tcp://127.0.0.1:8786"),
    ],
    "atlas": [
        ("--a", "1/2"),
        ("--v", "2"),
        ("--max-length", "3"),
        ("--max-work", "1000"),
        ("--scheduler", "tcp://127.0.0.1:8786"),
    ],
}

SCHEDULERS = [
    "foo://127.0.0.1:1",
    "tcp://127.0.0.1",
    "tcp://127.0.0.1:x",
    "tcp://127.0.0.1:0",
    "tcp://127.0.0.1:65536",
    "tcp://:8786",
    "tcp://",
    "://127.0.0.1:1",
    "127.0.0.1:8786",
    "",
    " ",
    "tls://127.0.0.1:1",
    "ucx://127.0.0.1:1",
    "inproc://x",
    "ws://127.0.0.1:1",
    "tcp://127.0.0.1:1",
    "tcp://[::1]:1",
    "tcp://127.0.0.1:1/path",
    "tcp://127.0.0.1:99999999999",
    "tcp://\u0663:1",
    "tcp://a b:1",
]

PROVE_IGNORED = [
    ["prove", "--list", "num-part"],
    ["prove", "--list", "--json", "@OUT"],
    ["prove", "--list", "--quiet"],
]


def option_lines(folder: _Path, valid: dict[str, _Path]) -> list[Line]:
    """Options that would be ignored (refused), scheduler addresses (refused at once,
    with no connection), fd's default densities for every small L (chosen to fit L)."""
    lines: list[Line] = []
    for kind, params in RUN_PARAMETERS.items():
        for option, value in params:
            argv = [kind, "--from", str(valid[kind]), option, value]
            lines.append(Line(cli_id(argv), argv, MUST_REFUSE, lambda: None, "ignored", kind))
        for address in SCHEDULERS:
            base = OUTPUT_COMMANDS[kind][0]
            argv = [*base, "--scheduler", address]
            lines.append(Line(cli_id(argv), argv, MUST_REFUSE, lambda: None, "scheduler", kind))
    for argv in PROVE_IGNORED:
        argv = [str(folder / "p.json") if a == "@OUT" else a for a in argv]
        lines.append(Line(cli_id(argv), argv, MUST_REFUSE, lambda: None, "ignored", "prove"))
    for length in (1, 2, 3, 4, 5, 7, 10, 20, 25, 49, 50, 51, 99):
        argv = ["fd", "--length", str(length), "--starts", "jammed"]
        expect = MUST_REFUSE if length == 1 else MUST_ACCEPT
        lines.append(Line(cli_id(argv), argv, expect, lambda: None, "defaults", "fd"))
    return lines


def report_lines(folder: _Path, valid: dict[str, _Path]) -> list[Line]:
    """blank-traffic report: every table with files of every kind."""
    lines: list[Line] = []
    broken = folder / "report-broken.json"
    broken.write_text(valid["fd"].read_text()[:100])
    files = {
        "fd": (str(valid["fd"]), {"starts", "starts-figure"}),
        "hysteresis": (str(valid["hysteresis"]), {"loops"}),
        "atlas": (str(valid["atlas"]), set()),
        "missing": (str(folder / "none.json"), set()),
        "folder": (str(folder), set()),
        "truncated": (str(broken), set()),
        "empty name": ("", set()),
    }
    for table in ("loops", "starts", "starts-figure"):
        argv = ["report", table]
        lines.append(Line(cli_id(argv), argv, MUST_REFUSE, lambda: None, "report", "report"))
        for name, (path, good) in files.items():
            for count in (1, 2):
                if table == "starts-figure":
                    picture = folder / f"sf-{name}-{count}.png"
                    argv = ["report", table, str(picture), *[path] * count]
                    ok = table in good
                    after = (
                        (lambda p=picture: None)
                        if ok
                        else (lambda p=picture: "written" if p.exists() else None)
                    )
                else:
                    argv = ["report", table, *[path] * count]
                    ok, after = table in good, (lambda: None)
                if table == "starts-figure" and ok and count == 2:
                    continue  # one drawing is enough
                lines.append(
                    Line(
                        cli_id(argv),
                        argv,
                        MUST_ACCEPT if ok else MUST_REFUSE,
                        after,
                        "report",
                        "report",
                    )
                )
        if table == "starts-figure":
            for bad in ("x.jpg", "noext", "-", "", str(folder)):
                argv = ["report", table, bad, str(valid["fd"])]
                lines.append(
                    Line(cli_id(argv), argv, MUST_REFUSE, lambda: None, "report", "report")
                )
    argv = ["report", "starts-figure", str(valid["fd"]), str(valid["fd"])]  # OUT is the input
    lines.append(
        Line(
            cli_id(argv),
            argv,
            MUST_REFUSE,
            _unchanged(valid["fd"], valid["fd"].read_text()),
            "report",
            "report",
        )
    )
    return lines


#: Bad text in the slots of the new commands' templates (with BAD_TEXT).
EDGE_TEMPLATES: list[tuple[list[str], list[int]]] = [
    (
        [
            "fd",
            "--length",
            "6",
            "--densities",
            "1/3",
            "--starts",
            "jammed,free",
            "--max-work",
            "1000000",
        ],
        [2, 4, 6, 8],
    ),
    (
        [
            "hysteresis",
            "--length",
            "5",
            "--protocol",
            "random",
            "--seeds",
            "2",
            "--max-work",
            "1000000",
        ],
        [2, 4, 6, 8],
    ),
    (
        ["atlas", "--a", "1/3", "--v", "3/2", "--max-length", "2", "--max-work", "1000000"],
        [2, 4, 6, 8],
    ),
    (["report", "loops", "@HY"], [2]),
    (["report", "starts", "@FD"], [2]),
]


def edge_template_lines(valid: dict[str, _Path]) -> list[Line]:
    lines = []
    for template, slots in EDGE_TEMPLATES:
        base = [
            str(valid["hysteresis"]) if a == "@HY" else str(valid["fd"]) if a == "@FD" else a
            for a in template
        ]
        for slot in slots:
            for value in BAD_TEXT:
                argv = list(base)
                argv[slot] = value
                lines.append(Line(cli_id(argv), argv, EITHER, lambda: None, "bad text", base[0]))
    return lines


def family_lines(folder: _Path) -> list[Line]:
    valid = _valid_outputs(folder)
    return (
        output_lines(folder)
        + from_lines(folder, valid)
        + option_lines(folder, valid)
        + report_lines(folder, valid)
        + edge_template_lines(valid)
    )


def _line_failures(lines: list[Line], results: list[tuple[str, float]]) -> dict[str, str]:
    calls = [Call(f"[{line.family}] {line.id}", lambda: None, line.expect) for line in lines]
    return failures(calls, results)


def _counts(lines: list[Line]) -> dict[str, int]:
    counts: dict[str, int] = {}
    for line in lines:
        key = f"{line.family}/{line.command}"
        counts[key] = counts.get(key, 0) + 1
    return counts


def test_cli_families(warm: None, tmp_path: Any) -> None:
    """The families of issue 17 (outputs, --from, ignored options, schedulers, report,
    bad text in the new commands): at least 1000 lines, every subcommand with outputs."""
    pytest.importorskip("matplotlib")
    lines = family_lines(tmp_path)
    assert len(lines) >= 1000, len(lines)
    assert {line.command for line in lines} >= {*OUTPUT_COMMANDS, "report"}
    results = run_isolated([lambda line=line: _run_line(line) for line in lines], cwd=str(tmp_path))
    _report(_line_failures(lines, results), OPEN_CLI, "CLI families")


SMOKE = [
    (["fd", "--length", "6", "--densities", "1/3", "--json", "-"], 0),
    (["fd", "--length", "6", "--densities", "1/3", "--json", "/dev/stdout"], 0),
    (["fd", "--length", "6", "--scheduler", "tls://127.0.0.1:1"], 2),
    (["report", "loops"], 2),
]


@pytest.mark.parametrize(("argv", "status"), SMOKE)
def test_subprocess_smoke(argv: list[str], status: int, tmp_path: Any) -> None:
    """The entry point itself, stdout a pipe: --json - and /dev/stdout give the JSON
    alone on stdout (a reader like jq parses it), errors one line and status 2."""
    done = _subprocess.run(
        [_sys.executable, "-m", "blank_traffic", *argv],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert done.returncode == status, done.stderr
    if status == 0:
        assert json.loads(done.stdout)["kind"] == "blank-traffic fd"
    else:
        assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert os.listdir(tmp_path) == []


# --- issue 17: the API of the constructions, experiments, outputs, strategies ------------


def _loops(paths: object) -> object:
    return _report_module.loops(paths)  # type: ignore[arg-type]


EDGE_API: dict[str, tuple[Callable[..., object], tuple, dict]] = {
    "constructions.start": (
        _constructions.start,
        ("random", Fraction(1, 2), 8, A),
        {"v": 1, "seed": 0},
    ),
    "constructions.free": (_constructions.free, (Fraction(1, 4), 8), {"v": 1}),
    "constructions.jammed": (_constructions.jammed, (Fraction(1, 2), 8), {}),
    "constructions.random": (_constructions.random, (Fraction(1, 2), 8, 0), {}),
    "constructions.random_velocities": (
        _constructions.random_velocities,
        (Fraction(1, 2), 8, 0, A),
        {"v": 1},
    ),
    "constructions.perturbed": (_constructions.perturbed, (Fraction(1, 4), 8, A), {"v": 1}),
    "constructions.perturbation": (_constructions.perturbation, (X, A), {"v": 1}),
    "constructions.instability_sites": (_constructions.instability_sites, (X, A), {"v": 1}),
    "common.ring_count": (_common.ring_count, (Fraction(1, 3), 9), {}),
    "common.parse_densities": (_common.parse_densities, ("1/3,1/2",), {}),
    "common.fd_values": (_common.fd_values, (Fraction(1, 3), A, Fraction(1)), {}),
    "fd.fundamental_diagram_experiment": (
        _fd.fundamental_diagram_experiment,
        (A, 1, 6, [Fraction(1, 3)], ["jammed"]),
        {"seeds": 1, "seed0": 0},
    ),
    "hysteresis.hysteresis_experiment": (
        _hysteresis.hysteresis_experiment,
        (A, 1, 4, "gentle", [0]),
        {},
    ),
    "hysteresis.Sweep": (_hysteresis.Sweep, (A, Fraction(1), 5), {}),
    "atlas.atlas_experiment": (_atlas.atlas_experiment, (A, 2, 2), {}),
    "sweep.check_scheduler": (_sweep.check_scheduler, ("tcp://127.0.0.1:8786",), {}),
    "output.check_writable": (_output.check_writable, ("out.json", "--json"), {}),
    "output.write_json": (_output.write_json, ("api.json", {"a": 1}), {}),
    "output.write_text": (_output.write_text, ("api.txt", "text"), {}),
    "output.check_picture": (_output.check_picture, ("x.png", "--png", ["png"]), {}),
    "strategies.rationals": (
        _strategies.rationals,
        (2,),
        {"max_denominator": 12, "positive": False},
    ),
    "strategies.accelerations": (
        _strategies.accelerations,
        (),
        {"max_value": 3, "max_denominator": 12},
    ),
    "strategies.velocities": (_strategies.velocities, (A, Fraction(1), 2), {"max_denominator": 12}),
    "strategies.admissible_configs": (
        _strategies.admissible_configs,
        (A, Fraction(1)),
        {"boundary": "ring", "min_size": 0, "max_size": 5, "max_denominator": 12},
    ),
    "strategies.ring_batches": (
        _strategies.ring_batches,
        (),
        {"min_rings": 1, "max_rings": 2, "min_size": 1, "max_size": 4, "max_denominator": 12},
    ),
    "strategies.model_inputs": (
        _strategies.model_inputs,
        (),
        {"boundary": "ring", "min_size": 0, "max_size": 5, "max_denominator": 12},
    ),
    "strategies.max_velocities": (_strategies.max_velocities, ([1, 2],), {}),
}
#: The kinds of the parameters of EDGE_API (beyond KIND_OF).
EDGE_KIND_OF = {
    **dict.fromkeys(
        ["family", "protocol", "scheduler", "path", "option", "text", "boundary"], "text"
    ),
    **dict.fromkeys(
        [
            "length",
            "seed",
            "seeds",
            "seed0",
            "max_length",
            "room",
            "min_size",
            "max_size",
            "max_denominator",
            "min_rings",
            "max_rings",
        ],
        "integer",
    ),
    **dict.fromkeys(["rho", "a", "v", "max_value"], "rational"),
    **dict.fromkeys(["densities", "starts", "values", "formats", "data"], "list"),
    "positive": "flag",
}
#: The class "list" (a list-valued parameter): None, a string, empty, bad entries.
KINDS.setdefault(
    "list", ["None", "str-junk", "empty-tuple", "list-of-str", "set", "dict", "object", "generator"]
)
#: Free labels and arguments whose odd values may be accepted (they must not crash).
EDGE_LENIENT = {
    ("output.check_writable", "option"),
    ("output.check_picture", "option"),
    ("output.write_json", "data"),
    ("output.write_text", "text"),
    ("output.write_text", "path"),
    ("output.write_json", "path"),
    ("output.check_writable", "path"),
    ("common.parse_densities", "text"),
    ("hysteresis.hysteresis_experiment", "seeds"),
    ("strategies.velocities", "room"),  # None: no next particle
    ("sweep.check_scheduler", "scheduler"),  # None: in-process
}


def edge_api_calls() -> list[Call]:
    """Each function of EDGE_API: its valid call, each argument replaced by each bad value
    of its kind, and the reproducers of issue 17, items 9 and 11."""
    calls = []
    for name, (fn, args, kwargs) in EDGE_API.items():
        calls.append(
            Call(f"{name}(valid)", lambda fn=fn, a=args, k=kwargs: fn(*a, **k), MUST_ACCEPT)
        )
        names = parameter_names(fn)
        slots = [(k, names[k]) for k in range(len(args))] + [(None, key) for key in kwargs]
        for position, param in slots:
            kind = EDGE_KIND_OF.get(param, KIND_OF.get(param, "config"))
            for label in KINDS[kind]:
                make, expect = BAD_VALUES[label]
                if kind == "list":
                    expect = MUST_REFUSE if label in ("None", "set", "dict", "object") else EITHER
                if (name, param) in EDGE_LENIENT and expect == MUST_REFUSE:
                    expect = EITHER

                def thunk(fn=fn, args=args, kwargs=kwargs, position=position, key=param, make=make):
                    a, k = list(args), dict(kwargs)
                    if position is not None:
                        a[position] = make()
                    else:
                        k[key] = make()
                    return fn(*a, **k)

                calls.append(Call(f"{name}({param}={label})", thunk, expect))
    return calls + EDGE_SPECIFIC


EDGE_SPECIFIC: list[Call] = [
    _c(
        "start('jammed', 1/2, 8, a='garbage')",
        lambda: _constructions.start("jammed", Fraction(1, 2), 8, "garbage"),
        MUST_REFUSE,
    ),
    _c(
        "start('jammed', 1/2, np.int64(8), 1/2)",
        lambda: _constructions.start("jammed", Fraction(1, 2), np.int64(8), A),
        MUST_ACCEPT,
    ),
    _c("random(1/2, 8, None)", lambda: _constructions.random(Fraction(1, 2), 8, None), MUST_REFUSE),  # type: ignore[arg-type]
    _c("random(1/2, 8, True)", lambda: _constructions.random(Fraction(1, 2), 8, True), MUST_REFUSE),
    _c("random(1/2, 8, -3)", lambda: _constructions.random(Fraction(1, 2), 8, -3), MUST_REFUSE),
    _c(
        "perturbation([-2, 0], 1/2)",
        lambda: _constructions.perturbation([Fraction(-2), Fraction(0)], A),
        MUST_REFUSE,
    ),
    _c("free(1/2, 10**12)", lambda: _constructions.free(Fraction(1, 2), 10**12), MUST_REFUSE),
    _c("ring_count(0, 10)", lambda: _common.ring_count(0, 10), MUST_REFUSE),
    _c("ring_count(1/2, 0)", lambda: _common.ring_count(Fraction(1, 2), 0), MUST_REFUSE),
    _c("atlas_experiment(1/2, 2, 0)", lambda: _atlas.atlas_experiment(A, 2, 0), MUST_REFUSE),
    _c("atlas_experiment(1/2, 2, 18)", lambda: _atlas.atlas_experiment(A, 2, 18), MUST_REFUSE),
    _c(
        "hysteresis_experiment(length=10**6)",
        lambda: _hysteresis.hysteresis_experiment(A, 1, 10**6, "gentle", [0]),
        MUST_REFUSE,
    ),
    _c(
        "hysteresis_experiment(seeds=[])",
        lambda: _hysteresis.hysteresis_experiment(A, 1, 4, "random", []),
        MUST_REFUSE,
    ),
    _c(
        "fd(seeds=10**30)",
        lambda: _fd.fundamental_diagram_experiment(A, 1, 6, [Fraction(1, 3)], ["random"], 10**30),
        MUST_REFUSE,
    ),
    _c(
        "Sweep(1/2, 1, 3) remove on empty",
        lambda: _hysteresis.Sweep(A, Fraction(1), 3).remove_gentle(),
        MUST_REFUSE,
    ),
    _c(
        "Sweep(1/2, 1, 3) remove_random on empty",
        lambda: _hysteresis.Sweep(A, Fraction(1), 3).remove_random(__import__("random").Random(0)),
        MUST_REFUSE,
    ),
    _c(
        "Sweep(1/2, 1, 3) settle on empty",
        lambda: _hysteresis.Sweep(A, Fraction(1), 3).settle(),
        MUST_REFUSE,
    ),
    _c("Sweep full then add", lambda: _sweep_full_then_add(), MUST_REFUSE),
    _c(
        "spec.lifetime(J, 5, 6, 1/2, v=1/2, horizon=10**12)",
        lambda: spec.lifetime(spec.parse(".....00", A), 5, 6, A, v=A, horizon=10**12),
        MUST_ACCEPT,
    ),
    _c(
        "impl.Ring.from_arrays([], [], 0, 1).n_jams()",
        lambda: impl.Ring.from_arrays([], [], 0, 1).n_jams(),
        MUST_ACCEPT,
    ),
    _c("strategies.rationals(-1)", lambda: _strategies.rationals(-1), MUST_REFUSE),
    _c(
        "strategies.rationals(0, positive=True)",
        lambda: _strategies.rationals(0, positive=True),
        MUST_REFUSE,
    ),
    _c("strategies.rationals('x')", lambda: _strategies.rationals("x"), MUST_REFUSE),  # type: ignore[arg-type]
    _c(
        "sweep.sweep(abs, [1], 'tcp://127.0.0.1:1')",
        lambda: _sweep.sweep(abs, [1], "tcp://127.0.0.1:1"),
        MUST_REFUSE,
    ),
    _c(
        "sweep.sweep(abs, [1], 'tls://127.0.0.1:1')",
        lambda: _sweep.sweep(abs, [1], "tls://127.0.0.1:1"),
        MUST_REFUSE,
    ),
    _c("report.loops(['/nonexistent'])", lambda: _loops(["/nonexistent"]), MUST_REFUSE),
]


def _sweep_full_then_add() -> None:
    state = _hysteresis.Sweep(A, Fraction(1), 3)
    for _ in range(3):
        state.add_gentle()
    state.add_gentle()


def test_api_families(warm: None, tmp_path: Any) -> None:
    calls = edge_api_calls()
    assert len(calls) >= 300, len(calls)
    results = run_isolated([lambda c=c: classify_api(c.run) for c in calls], cwd=str(tmp_path))
    _report(failures(calls, results), OPEN_API, "API families")


def test_the_suite_carries_1000_cli_lines_and_1000_api_calls(tmp_path: Any) -> None:
    """Issue 17's count: the campaign's CLI lines and API calls, over every subcommand and
    the public modules (counted, not run, here)."""
    from blank_traffic.cli import EXTENSIONS

    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        lines = family_lines(tmp_path)
    argvs = cli_calls() + VALID_CLI + [line.argv for line in lines]
    assert len(argvs) >= 1000 and len(api_calls()) + len(edge_api_calls()) >= 1000
    commands = {argv[0] for argv in argvs if argv}
    assert {name for name, _ in EXTENSIONS} - {"search"} <= commands  # search: the lead's
    modules = {c.id.split("(")[0].split(".")[0] for c in api_calls() + edge_api_calls()}
    assert {
        "spec",
        "impl",
        "constructions",
        "common",
        "fd",
        "hysteresis",
        "atlas",
        "sweep",
        "output",
        "strategies",
    } <= modules
