"""The documented work limits (issue 10): each refusal names the estimate and how to lift
the limit, and lifting it lets a small valid run through.  The campaign
(tests/slow/test_campaign.py) holds the calls of the issue; these check the messages."""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import re
from collections.abc import Callable
from fractions import Fraction

import pytest
from blank_traffic.spec import ModelError, limits

from blank_traffic import spec

np = pytest.importorskip("numpy")
impl = pytest.importorskip("blank_traffic.impl")
impl_state = pytest.importorskip("blank_traffic.impl.state")
averages = pytest.importorskip("blank_traffic.spec.averages")

HALF = Fraction(1, 2)
X = spec.parse("01..1.0.", HALF)  # 8 sites, 4 particles


def refused(call: Callable[[], object], *words: str) -> str:
    with pytest.raises(ModelError) as err:
        call()
    message = str(err.value)
    assert message and "\n" not in message, message
    for word in words:
        assert word in message, message
    return message


# --- impl.Units -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["p", "q", "vq"])
@pytest.mark.parametrize(
    "bad", [None, b"1", math.inf, math.nan, object(), "\u0663", "", 0.5, True, 0, -1]
)
def test_units_refuses_what_is_not_a_whole_number_at_least_one(name: str, bad: object) -> None:
    args = {"p": 1, "q": 2, "vq": 2, name: bad}
    refused(lambda: impl.Units(**args), f"{name} must be a whole number >= 1")


def test_units_keeps_numpy_integers_as_int_and_refuses_int64_overflow() -> None:
    units = impl.Units(np.int64(1), np.int32(3), np.uint8(6))
    assert (units.p, units.q, units.vq) == (1, 3, 6) and type(units.q) is int
    assert units.a == Fraction(1, 3) and units.v == 2
    refused(lambda: impl.Units(1, 2**63, 2), "q (the common denominator", "int64")
    refused(lambda: impl.Units(2**62, 2, 2**62), "v q + a q", "int64")


# --- spec.travel ----------------------------------------------------------------------------


def test_travel_refuses_more_work_than_max_work_before_the_first_step() -> None:
    message = refused(
        lambda: spec.travel(X, HALF, 1, 2**63), "travel: 9223372036854775808 steps of 8 sites"
    )
    assert "7.38e+19 site updates" in message and "(SPEC_MAX_UPDATES)" in message
    assert "max_work=" in message
    refused(
        lambda: spec.travel(X, HALF, 1, 10**5000), "integer of about 5001 digits", "about 10^500"
    )
    refused(lambda: spec.travel(X, HALF, 1, 10, max_work=79), "80 site updates", "(max_work)")
    refused(lambda: spec.travel(X, HALF, 1, 1, max_work=0), "max_work must be a whole number")


def test_travel_limit_can_be_lifted() -> None:
    steps = limits.SPEC_MAX_UPDATES // len(X) + 1  # just beyond the default
    refused(lambda: spec.travel(X, HALF, 1, steps), "(SPEC_MAX_UPDATES)")
    assert spec.travel(X, HALF, 1, 10, max_work=80) == spec.travel(X, HALF, 1, 10)
    # impl.Ring agrees with the lifted spec run (the long run itself is impl's)
    lifted = spec.travel(X, HALF, 1, 3000, max_work=8 * 3000)
    ring = impl.Ring.from_config(X, HALF).run(3000)
    assert list(lifted) == ring.travel.tolist()


def test_messages_survive_integers_too_large_to_print() -> None:
    refused(lambda: spec.orbit(X, HALF, 1, 10**5000), "integer of about 5001 digits", "max_memory=")
    refused(lambda: spec.orbit(X, HALF, 1, -(10**5000)), "steps must be a whole number >= 0")
    assert limits.count_text(999_999) == "999999" and limits.count_text(10**6) == "1e+06"
    assert limits.size_text(10**400) == "10^400 B"


# --- impl.run, Ring.run, batch_run ----------------------------------------------------------


def test_run_refuses_more_work_than_max_work() -> None:
    message = refused(
        lambda: impl.run(X, HALF, 1, 10**12), "run: 1e+12 steps", "(ENGINE_MAX_WORK)", "max_work="
    )
    assert f"{(4 + impl_state.STEP_COST) * 10**12:.3g} particle updates" in message
    refused(
        lambda: impl.Ring.from_config(X, HALF).run(100, max_work=10), "6800 particle", "(max_work)"
    )


def test_run_limit_can_be_lifted() -> None:
    per_step = 4 + impl_state.STEP_COST
    refused(lambda: impl.run(X, HALF, 1, 100, max_work=100 * per_step - 1), "max_work")
    assert impl.run(X, HALF, 1, 100, max_work=100 * per_step) == spec.orbit(X, HALF, 1, 100)[-1]


def test_batch_run_refuses_more_work_than_max_work_and_can_be_lifted() -> None:
    batch, units = impl.to_batch([X, X], HALF)
    message = refused(
        lambda: impl.batch_run(batch, units.p, units.q, units.vq, 2**63), "batch_run:", "max_work="
    )
    assert "particle updates" in message and "(ENGINE_MAX_WORK)" in message
    per_step = batch.size + impl_state.STEP_COST
    refused(lambda: impl.batch_run(batch, 1, 2, 2, 5, max_work=5 * per_step - 1), "(max_work)")
    out = impl.batch_run(batch, 1, 2, 2, 5, max_work=5 * per_step)
    assert impl.from_batch(out, units.q) == [spec.orbit(X, HALF, 1, 5)[-1]] * 2


# --- time_average_velocity: the default cap for a tiny a ------------------------------------


def test_spec_time_average_velocity_refuses_a_tiny_a_after_the_quick_budget() -> None:
    """ceil(v/a) = 10^6 steps from rest, beyond the default cap SPEC_MAX_UPDATES // L: the search
    stops after SPEC_QUICK_UPDATES // L steps and says why."""
    x = spec.parse("0.0.", 1)
    quick = limits.SPEC_QUICK_UPDATES // 4
    message = refused(
        lambda: spec.time_average_velocity(x, Fraction(1, 10**6)),
        f"within {quick} steps",
        f"SPEC_MAX_UPDATES // L = {limits.SPEC_MAX_UPDATES // 4}",
        "ceil(v/a) = 1e+06 steps",
        "pass a larger max_steps",
    )
    assert message.startswith("max_steps:")


def test_spec_quick_budget_applies_only_beyond_the_default_cap(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(averages, "SPEC_MAX_UPDATES", 400)  # a default cap of 100 steps at L = 4
    monkeypatch.setattr(averages, "SPEC_QUICK_UPDATES", 40)  # 10 steps
    x = spec.parse("0.0.", 1)
    refused(lambda: spec.time_average_velocity(x, Fraction(1, 200)), "within 10 steps", "= 200")
    # lifted: an explicit max_steps searches as far as it says
    lifted = spec.time_average_velocity(x, Fraction(1, 200), max_steps=1000)
    assert lifted == impl.time_average_velocity(x, Fraction(1, 200))
    # ceil(v/a) = 50 within the cap: the whole default cap is searched, as before
    assert spec.time_average_velocity(x, Fraction(1, 50)) == impl.time_average_velocity(
        x, Fraction(1, 50)
    )


@pytest.mark.parametrize("backend", impl.available())
def test_impl_time_average_velocity_refuses_a_tiny_a_after_the_quick_budget(backend: str) -> None:
    x = spec.parse("0.0.", 1)
    ring = impl.Ring.from_config(x, Fraction(1, 10**12), backend=backend)
    cost = impl_state.NUMPY_STEP_COST if backend == "numpy" else impl_state.STEP_COST
    quick = limits.ENGINE_QUICK_WORK // (2 + cost)
    refused(ring.time_average_velocity, f"within {quick} steps", "ceil(v/a) = 1e+12", "max_steps")


def test_impl_quick_budget_can_be_lifted(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(impl_state, "ENGINE_MAX_WORK", 66 * 100)  # 100 steps for two particles
    monkeypatch.setattr(impl_state, "ENGINE_QUICK_WORK", 66 * 10)
    x, a = spec.parse("0.0.", 1), Fraction(1, 200)
    ring = impl.Ring.from_config(x, a, backend="numba" if "numba" in impl.available() else "numpy")
    if ring.kernels.name == "numba":
        refused(ring.time_average_velocity, "within 10 steps", "ceil(v/a) = 200")
    assert ring.time_average_velocity(max_steps=1000) == spec.time_average_velocity(x, a)


# --- the command line -----------------------------------------------------------------------


def cli(argv: list[str]) -> tuple[int, str]:
    from blank_traffic.cli import main

    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exit_:
            code = exit_.code if isinstance(exit_.code, int) else 2
    return code, err.getvalue()


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["atlas", "--max-length", "1000000000000"], ["atlas up to", "estimated at over"]),
        (
            ["fd", "--length", "6", "--densities", "1/3", "--seeds", "4611686018427387904"],
            ["fd: 4611686018427387907 rings is estimated at"],
        ),
        (
            ["fd", "--length", "6", "--densities", "1/3", "--seeds", "1e12"],
            ["fd: 1000000000003 rings"],
        ),
        (["fd", "--length", "9223372036854775808", "--densities", "1/3"], ["fd: 4 rings"]),
        (["hysteresis", "--length", "1e12"], ["hysteresis: 1 loops of 1999999999997 rings"]),
        (["hysteresis", "--length", "1_000"], ["--length must be a whole number >= 1 (ASCII"]),
        (["hysteresis", "--length", "\u0663"], ["--length must be a whole number"]),
        (["fd", "--seed", "-1"], ["--seed must be a whole number"]),
        (["atlas", "--max-length", "0"], ["--max-length must be a whole number >= 1"]),
        (["atlas", "--max-length", "3", "--max-work", "105"], ["106 site-steps", "--max-work"]),
        # an empty file name was read as "no file": prove then ran every check
        (["prove", "num-part", "--json", ""], ["--json is empty"]),
        (["search", "num-part", "--json", " "], ["--json is empty"]),
        (["simulate", "0.", "--a", "1/2", "--json", ""], ["--json is empty"]),
        (["fd", "--length", "6", "--densities", "1/3", "--png", ""], ["--png is empty"]),
    ],
)
def test_experiments_refuse_in_one_line(argv: list[str], words: list[str]) -> None:
    code, err = cli(argv)
    assert code == 2 and len(err.splitlines()) == 1, (code, err)
    for word in words:
        assert word in err, err
    if "site-steps" in err:
        assert "pass a larger --max-work" in err


def test_experiments_work_limit_can_be_lifted(tmp_path: object) -> None:
    code, err = cli(["atlas", "--a", "1/2", "--v", "2", "--max-length", "3", "--max-work", "715"])
    assert code == 0, err
    code, err = cli(["hysteresis", "--length", "4", "--max-work", "10"])
    assert code == 2 and "more than --max-work 10" in err
    code, err = cli(["hysteresis", "--length", "4", "--max-work", "1000"])
    assert code == 0, err


# --- one work limit for every command (issue 16) --------------------------------------------

COMMANDS = ["simulate", "search", "fd", "hysteresis", "atlas"]


def max_work_action(command: str) -> argparse.Action:
    from blank_traffic.cli import build_parser

    parser = build_parser(command)
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return next(a for a in sub.choices[command]._actions if "--max-work" in a.option_strings)


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_has_the_one_max_work_default_and_help(command: str) -> None:
    """--max-work of every command: default COMMAND_MAX_SITE_STEPS (on the parser, or
    resolved from the command's defaults where --from must see what was given), the same
    help, the default shown from the constant."""
    from blank_traffic.cli import experiments as cli_experiments

    action = max_work_action(command)
    resolved = {
        "fd": cli_experiments.FD_DEFAULTS,
        "hysteresis": cli_experiments.HYSTERESIS_DEFAULTS,
        "atlas": cli_experiments.ATLAS_DEFAULTS,
    }
    if command in resolved:
        assert action.default is None
        assert resolved[command]["max_work"] == limits.COMMAND_MAX_SITE_STEPS
    else:
        assert action.default == limits.COMMAND_MAX_SITE_STEPS
    assert limits.COMMAND_MAX_SITE_STEPS == 10**10
    help_text = action.help or ""
    assert help_text.startswith("refuse, before it starts, a run estimated at more than N site")
    assert help_text.endswith("; default 10^10)")
    assert action.type is not None and action.type("1e12") == 10**12


SHAPE = re.compile(
    r"blank-traffic: error: (?P<what>.+) is estimated at (over )?(?P<need>\S+) site-steps, "
    r"more than --max-work (?P<limit>\S+); (?P<hint>.+), or pass a larger --max-work\n"
)


@pytest.mark.parametrize(
    ("argv", "what", "need"),
    [
        (["simulate", "01..1.", "--a", "1/2", "--steps", "1e10"], "a diagram of 6 sites", "6e+10"),
        (["simulate", "--signed", "1 . 0", "--a", "1/2", "--steps", "1e10"], "a signed", "3e+10"),
        (
            ["simulate", "--random", "10", "1000000", "--a", "1/2", "--steps", "100000"],
            "--random 10 1000000 with 100000 steps",
            "1e+11",  # the ring's L sites x steps, not its 10 particles x steps
        ),
        (
            ["search", "thm-2.1-corrected", "--a", "1/2", "--max-sites", "18"],
            "search thm-2.1-corrected --engine exhaustive up to 18 sites",
            "2.37e+10",
        ),
        (["fd", "--length", "1000000"], "fd: 196 rings", "1.96e+14"),
        (["hysteresis", "--length", "100000"], "hysteresis: 1 loops of 199997 rings", "2e+15"),
        (["atlas", "--max-length", "18"], "atlas up to 18 sites", "1.38e+10"),  # summed to past it
    ],
)
def test_every_command_refuses_beyond_the_default_in_one_shape(
    argv: list[str], what: str, need: str
) -> None:
    code, err = cli(argv)
    found = SHAPE.fullmatch(err)
    assert code == 2 and found is not None, err
    assert found["what"].startswith(what) and found["need"] == need, err
    assert found["limit"] == "1e+10"


@pytest.mark.parametrize(
    ("argv", "need"),
    [
        (["simulate", "01..1.", "--a", "1/2", "--steps", "3"], 24),  # 6 sites x 4 rows
        (["simulate", "--signed", "1 . 0", "--a", "1/2", "--steps", "3"], 12),
        (["simulate", "--random", "2", "1000", "--a", "1/2", "--steps", "10"], 10_000),
        (["search", "thm-2.1-corrected", "--max-sites", "4"], 1866),
        (["fd", "--length", "6", "--densities", "1/3", "--starts", "free"], 48),  # 6 (6 + 2)
        (["hysteresis", "--length", "4"], 120),  # 5 rings of 4 (4 + 2)
        (["atlas", "--a", "1/2", "--v", "2", "--max-length", "3"], 715),
    ],
)
def test_every_command_runs_at_its_estimate_and_refuses_one_below(
    argv: list[str], need: int
) -> None:
    """The estimate is exact here: --max-work NEED - 1 is refused in the one shape with
    NEED in it, --max-work NEED lets the run through."""
    code, err = cli([*argv, "--max-work", str(need - 1)])
    found = SHAPE.fullmatch(err)
    assert code == 2 and found is not None, err
    assert found["need"] == str(need) and found["limit"] == str(need - 1), err
    code, err = cli([*argv, "--max-work", str(need)])
    assert code == 0, err


def test_the_experiments_pass_max_work_to_the_library(monkeypatch: pytest.MonkeyPatch) -> None:
    """fd, hysteresis and atlas hand --max-work to the library call, which refuses beyond
    its own max_work= (default COMMAND_MAX_SITE_STEPS): with that default patched below the
    run's estimate, the command still runs when --max-work allows it."""
    from blank_traffic.experiments.atlas import atlas_experiment
    from blank_traffic.experiments.fd import fundamental_diagram_experiment
    from blank_traffic.experiments.hysteresis import hysteresis_experiment

    monkeypatch.setattr(limits, "COMMAND_MAX_SITE_STEPS", 10)
    refused(lambda: hysteresis_experiment(HALF, 1, 4, "gentle", [0]), "more than max_work 10")
    refused(
        lambda: hysteresis_experiment(HALF, 1, 4, "gentle", [0], max_work=119),
        "1 loops is estimated at 120 site-steps, more than max_work 119",
        "pass a larger max_work",
    )
    assert hysteresis_experiment(HALF, 1, 4, "gentle", [0], max_work=120)["loops"]
    third = [Fraction(1, 3)]
    refused(lambda: fundamental_diagram_experiment(HALF, 1, 6, third, ["free"]), "max_work 10")
    assert fundamental_diagram_experiment(HALF, 1, 6, third, ["free"], max_work=48)["points"]
    refused(lambda: atlas_experiment(HALF, 2, 3, max_work=714), "over 715 site-steps")
    assert atlas_experiment(HALF, 2, 3, max_work=715)["rings"]
    for argv in (
        ["hysteresis", "--length", "4", "--max-work", "120"],
        ["fd", "--length", "6", "--densities", "1/3", "--starts", "free", "--max-work", "48"],
        ["atlas", "--a", "1/2", "--v", "2", "--max-length", "3", "--max-work", "715"],
    ):
        code, err = cli(argv)
        assert code == 0, (argv, err)
