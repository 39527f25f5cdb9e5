"""Issue 10, the API reproducers: each call that once raised something other than a
ModelError, refused valid input, answered silently wrong or worked without bound, now
does what docs/DESIGN.md promises (a one-line ModelError naming the parameter, raised
before any heavy work; or the right answer)."""

from __future__ import annotations

import importlib
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from fractions import Fraction

import numpy as np
import pytest
from blank_traffic.spec import averages, limits

from blank_traffic import impl, spec
from blank_traffic.strategies import admissible_configs, model_inputs

impl_state = importlib.import_module("blank_traffic.impl.state")  # impl.state is a function
HALF = Fraction(1, 2)
X = spec.parse("01..1.", HALF)  # the Introduction's example
JAM = spec.parse(".0...00", HALF)  # Fig. 4, right panel: jams (1, 1), (5, 6)


def refused(call: Callable[[], object], *words: str) -> str:
    """The one-line ModelError message of ``call``, checked to contain ``words``."""
    with pytest.raises(spec.ModelError) as err:
        call()
    message = str(err.value)
    assert message and "\n" not in message
    for word in words:
        assert word in message, message
    return message


# --- exceptions that were not ModelError ------------------------------------------------------


@pytest.mark.parametrize("text", [None, 5, b"01", ["0", "1"]])
def test_parse_refuses_what_is_not_text(text: object) -> None:
    refused(lambda: spec.parse(text, HALF), "text must be a str")  # type: ignore[arg-type]


BAD_CONFIGS = [None, 5, 2.5, b"01", {0, -1}, frozenset({0}), {0: 0}, np.array(5)]


@pytest.mark.parametrize("x", BAD_CONFIGS, ids=repr)
@pytest.mark.parametrize(
    "call",
    [
        lambda x: spec.step(x, HALF),
        lambda x: spec.lifetime(x, 0, 0, HALF),
        lambda x: spec.basin_by_theorem(x, 0, 0, HALF),
        lambda x: spec.time_average_velocity(x, HALF),
        lambda x: spec.jams(x),
        lambda x: spec.orbit(x, HALF),
        lambda x: spec.density(x),
        lambda x: spec.render(x, HALF),
        lambda x: impl.run(x, HALF),
        lambda x: impl.step(x, HALF),
        lambda x: impl.Ring.from_config(x, HALF),
        lambda x: impl.time_average_velocity(x, HALF),
    ],
    ids=[
        "step",
        "lifetime",
        "basin_by_theorem",
        "time_average_velocity",
        "jams",
        "orbit",
        "density",
        "render",
        "impl.run",
        "impl.step",
        "Ring.from_config",
        "impl.time_average_velocity",
    ],
)
def test_a_configuration_that_is_none_a_number_bytes_or_unordered(
    call: Callable[[object], object], x: object
) -> None:
    """None, 5 and bytes are no configuration; a set or a dict has no order (the issue:
    ``spec.step({0, -1}, a)`` was silently accepted)."""
    message = refused(lambda: call(x))
    assert message.startswith("x: ") or message.startswith("configs: ")


def test_impl_run_accepts_a_generator_like_the_spec() -> None:
    want = spec.orbit(X, HALF, 1, 3)[-1]
    assert impl.run((xi for xi in X), HALF, steps=3) == want
    assert spec.orbit((xi for xi in X), HALF, 1, 3)[-1] == want
    assert (
        impl.Line.from_config(iter(X), HALF).run(2).to_config()
        == spec.orbit(X, HALF, 1, 2, "line")[-1]
    )


@pytest.mark.parametrize(
    ("call", "word"),
    [
        (lambda: spec.lifetime(JAM, 5.0, 6.0, HALF), "n must be a whole number"),
        (lambda: spec.basin_by_theorem(JAM, 5.0, 6.0, HALF), "n must be a whole number"),
        (lambda: spec.lifetime_by_theorem(JAM, 5, 6.0, HALF), "m must be a whole number"),
        (lambda: spec.weight(JAM, 0.5, 6, HALF), "n must be a whole number"),
        (lambda: spec.density(JAM, 0.5, 3), "n must be a whole number"),
        (lambda: spec.n_holes(JAM, 0, "6"), "m must be a whole number"),
        (lambda: spec.jam_history(JAM, 5, True, HALF, 1, 3), "m must be a whole number"),
        (lambda: spec.basin_by_dynamics(JAM, 5, None, HALF), "m must be a whole number"),
    ],
)
def test_segment_ends_must_be_whole_numbers(call: Callable[[], object], word: str) -> None:
    refused(call, word)


def test_a_ragged_batch_and_a_zero_denominator() -> None:
    refused(lambda: impl.batch_step([[0, -1], [0]], 1, 2, 2), "X must be a (B, L) integer array")
    refused(lambda: impl.from_batch(np.array([[0, -1]]), 0), "q must be a whole number >= 1")
    refused(lambda: impl.from_batch(np.array([[0, -1]]), 0.5), "q must be a whole number")
    refused(lambda: impl.to_batch(None, HALF), "configs:")  # type: ignore[arg-type]


def test_render_refuses_what_is_no_velocity() -> None:
    refused(lambda: spec.render(["x"], HALF), "site 0: cannot read 'x'")
    refused(lambda: spec.render([Fraction(-1, 2)], HALF), "site 0: entry -1/2 is neither")
    refused(lambda: spec.render(X, HALF, sep=3), "sep must be a str")  # type: ignore[arg-type]
    refused(lambda: spec.render_signed([(0, 1)], HALF, 3, 0), "stop = 0 is below start = 3")


@pytest.mark.parametrize(
    ("particles", "reading", "word"),
    [
        (None, "figure", "particles:"),
        ([5], "figure", "particle 0: expected a (site, velocity) pair"),
        ([(0.5, 0)], "figure", "particle 0: site must be a whole number"),
        ([(0, 0), "ab"], "figure", "particle 1: expected a (site, velocity) pair"),
        ({(0, 0)}, "figure", "has no order"),
        ([(0, 0)], ["figure"], "reading must be 'literal' or 'figure'"),
        ([(0, 0)], None, "reading must be 'literal' or 'figure'"),
    ],
)
def test_signed_step_refuses_malformed_particles_and_readings(
    particles: object, reading: object, word: str
) -> None:
    refused(lambda: spec.signed_step(particles, HALF, 1, reading), word)  # type: ignore[arg-type]
    if reading == "figure":
        refused(lambda: spec.signed_admissible(particles), word)  # type: ignore[arg-type]


def test_run_with_records_beyond_memory_is_refused_before_running() -> None:
    ring = impl.Ring.from_config(X, HALF)
    message = refused(lambda: ring.run(10**11, record=True), "memory")
    assert "TiB" in message and "max_memory=" in message
    assert ring.time == 0  # nothing ran
    assert ring.run(3, record=True, max_memory=10**6).time == 3  # lifted, and small anyway
    refused(lambda: ring.run(10, record=True, max_memory=100), "more than the limit of 100 B")


def test_to_config_of_a_huge_ring_is_refused() -> None:
    ring = impl.Ring.from_arrays([0], [0], 2**40, 1)
    refused(lambda: ring.to_config(), "to_config() of 1099511627776 sites", "TiB", "max_memory=")
    assert ring.n_particles == 1 and ring.run(5).time == 5  # the state itself is fine


# --- valid input that was refused --------------------------------------------------------------


def test_numpy_integers_are_step_counts() -> None:
    want = spec.orbit(X, HALF, 1, 5)[-1]
    assert impl.run(X, HALF, steps=np.int64(5)) == want
    assert spec.orbit(X, HALF, 1, np.int64(5))[-1] == want
    assert (
        impl.Ring.from_config(X, HALF).run(np.int64(2)).to_config() == spec.orbit(X, HALF, 1, 2)[-1]
    )
    batch, units = impl.to_batch([X], HALF)
    rows = impl.from_batch(impl.batch_run(batch, units.p, units.q, units.vq, np.int64(2)), units.q)
    assert rows == [spec.orbit(X, HALF, 1, 2)[-1]]
    assert spec.lifetime(JAM, 5, 6, HALF, horizon=np.int64(3)) is None  # it lives 4 steps
    assert spec.lifetime(JAM, np.int64(5), np.int64(6), HALF, horizon=np.int32(4)) == 4
    assert spec.travel(X, HALF, 1, np.uint8(3)) == spec.travel(X, HALF, 1, 3)
    assert impl.Ring.from_arrays(np.array([0, 3]), np.array([0, 1]), np.int64(6), HALF).length == 6
    refused(lambda: spec.orbit(X, HALF, 1, True), "steps must be a whole number")
    refused(lambda: spec.orbit(X, HALF, 1, 2.0), "steps must be a whole number")


# --- silently wrong ----------------------------------------------------------------------------


def test_parse_signed_origin_must_be_a_whole_number() -> None:
    refused(lambda: spec.parse_signed("1 . -1", HALF, origin=0.5), "origin must be a whole number")
    got = spec.parse_signed("1 . -1", HALF, origin=np.int64(3))
    assert got == ((3, 1), (5, -1)) and all(type(site) is int for site, _ in got)


def test_strategies_refuse_an_unknown_boundary() -> None:
    refused(lambda: model_inputs(boundary="torus"), "boundary must be 'ring' or 'line'")
    refused(lambda: admissible_configs(HALF, Fraction(1), "torus"), "boundary must be")


def test_a_set_is_not_a_configuration() -> None:
    refused(lambda: spec.step({0, -1}, HALF), "x: a set has no order")
    assert spec.step([0, -1], HALF) == spec.step((Fraction(0), spec.HOLE), HALF)


@pytest.mark.parametrize("digit", ["٣", "０", "²", "১"])
def test_unicode_digits_are_not_numbers(digit: str) -> None:
    refused(lambda: spec.parse(digit, HALF), "site 0: cannot read token")
    refused(lambda: spec.parse(f"0 {digit}/2 .", HALF), "site 1: cannot read token")
    refused(lambda: spec.step(spec.parse("0.", 1), digit), "a: cannot read", "ASCII digits")
    refused(lambda: spec.step(spec.parse("0.", 1), HALF, f"1/{digit}"), "v: cannot read")


@pytest.mark.parametrize(
    "value", ["1e999999999", "1e-999999999", "1e99999999", "-2.5E+1000", "1" * 300, "1e101"]
)
def test_huge_exponents_are_refused_before_any_arithmetic(value: str) -> None:
    """Fraction("1e999999999") would compute 10^999999999 (the CLI's hang): refused first."""
    start = time.perf_counter()
    refused(lambda: spec.step(X, value), "a: ")
    refused(lambda: spec.to_fraction(value, "v"), "v: ")
    assert time.perf_counter() - start < 5  # a bound on a hang, not a benchmark


def test_ordinary_number_strings_still_read() -> None:
    for text, value in [
        ("1/3", Fraction(1, 3)),
        ("0.25", Fraction(1, 4)),
        ("2e-1", Fraction(1, 5)),
    ]:
        assert spec.to_fraction(text, "a") == value
    assert spec.to_fraction(" 1e100 ".replace("100", "99"), "a") == 10**99


# --- unbounded work ----------------------------------------------------------------------------


def test_basin_by_theorem_is_not_quadratic_in_one_over_a() -> None:
    """30 s at a = 1/3000 before; now one pass, and a = 10^-12 is answered exactly."""
    a = Fraction(1, 3000)
    assert spec.basin_by_theorem(spec.parse("0", a), 0, 0, a) == 1 - 3000
    a = Fraction(1, 10**12)
    x = spec.parse("0 . . 0", a)
    k = spec.basin_by_theorem(x, 3, 3, a)
    # N_h(x[k, 3]) + 1 = W(x[k, 3]) = 2 w: the hole count left of site 0 makes up the rest.
    assert k is not None and spec.n_holes(x, k, 3) + 1 == spec.weight(x, k, 3, a) == 2 * 10**12


def test_orbit_beyond_memory_is_refused_with_the_estimate() -> None:
    message = refused(lambda: spec.orbit(X, HALF, 1, 10**12), "orbit: 1000000000001", "max_memory=")
    assert "TiB" in message or "PiB" in message
    assert len(spec.orbit(X, HALF, 1, 3, max_memory=10**6)) == 4


def test_spec_time_average_velocity_has_a_default_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    """a = 10^-9: the lone particle needs 10^9 steps to reach velocity 1; by default the
    spec gives up after SPEC_MAX_UPDATES // L steps with a message saying how to go on."""
    assert not hasattr(spec, "MAX_WORK") and 0 < limits.SPEC_MAX_UPDATES < 10**9
    monkeypatch.setattr(averages, "SPEC_MAX_UPDATES", 2000)  # keep the test short
    x, a = spec.parse("0.", 1), Fraction(1, 10**9)
    refused(lambda: spec.time_average_velocity(x, a), "max_steps:", "within 1000 steps")
    refused(lambda: spec.time_average_velocity(x, a, max_steps=10), "within 10 steps")
    refused(lambda: spec.time_average_velocity(x, a, max_steps=0), "max_steps must be")
    refused(lambda: spec.time_average_velocity(x, a, max_steps=10**15), "memory", "max_memory=")
    assert spec.time_average_velocity(X, HALF, max_steps=100) == HALF


def test_impl_time_average_velocity_has_a_default_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(impl_state, "ENGINE_MAX_WORK", 65 * 1000)  # 1000 steps for one particle
    x, a = spec.parse("0.", 1), Fraction(1, 10**9)
    refused(lambda: impl.time_average_velocity(x, a), "max_steps:", "within 1000 steps")
    refused(lambda: impl.Ring.from_config(x, a).time_average_velocity(), "within 1000 steps")
    refused(lambda: impl.time_average_velocity(x, a, max_steps=7), "within 7 steps")
    assert impl.time_average_velocity(X, HALF) == spec.time_average_velocity(X, HALF)


def test_impl_run_stops_at_ctrl_c() -> None:
    """impl.run(steps=10^12) ran one kernel call that Ctrl-C could not interrupt; the
    kernels now run in chunks and a KeyboardInterrupt arrives within a second or so."""
    code = (
        "import sys\n"
        "from blank_traffic import impl, spec\n"
        "x = spec.parse('01..1.', '1/2')\n"
        "impl.run(x, '1/2', steps=10)\n"  # compile (or load the cache) first
        "print('ready', flush=True)\n"
        "impl.run(x, '1/2', steps=10**12, max_work=10**15)\n"  # lift the work limit
        "print('finished', flush=True)\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
    assert "finished" not in out
    assert proc.returncode != 0 and "KeyboardInterrupt" in err


def test_lifetime_with_the_default_horizon_has_a_work_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    """a = 10^-9: the proven bound w (m + 1) is 10^9 steps, and the jam `0` lives that
    long; by default the spec stops after SPEC_MAX_UPDATES // L steps and says how to go on."""
    monkeypatch.setattr(importlib.import_module("blank_traffic.spec.jams"), "SPEC_MAX_UPDATES", 50)
    a = Fraction(1, 10**9)
    x = spec.parse("0", a)
    refused(lambda: spec.lifetime(x, 0, 0, a), "horizon: J(t) is still alive after 50 steps")
    refused(lambda: spec.basin_by_dynamics(x, 0, 0, a), "pass horizon=")
    assert spec.lifetime(x, 0, 0, a, horizon=60) is None  # an explicit horizon is followed
    assert spec.lifetime(JAM, 5, 6, HALF) == 4  # short lives are unaffected
    assert spec.lifetime(spec.parse("0", HALF), 0, 0, HALF, v=HALF) is None  # v < 1: for ever
