"""The edges of issue 17 that the campaign (tests/slow/test_campaign.py) counts, each with
its message or result pinned: --from checked by its schema, the scheduler's address, the
report subcommand, options beside --from, fd's default densities, the constructions at
their boundary, the strategies' InvalidArgument, spec.lifetime for v < 1, the empty ring,
a progress bar that closes itself."""

from __future__ import annotations

import io
import json
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest
from blank_traffic.experiments import schema
from blank_traffic.experiments.common import load, ring_count
from blank_traffic.spec import ModelError
from blank_traffic.spec import constructions as cons
from blank_traffic.support.progress import Progress
from blank_traffic.support.sweep import check_scheduler, parse_scheduler

from blank_traffic import spec
from blank_traffic.cli import main

HALF = Fraction(1, 2)


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def outputs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("outputs")
    files = {}
    for kind, argv in (
        ("fd", ["fd", "--length", "8", "--densities", "1/4,1/2", "--seeds", "2"]),
        ("hysteresis", ["hysteresis", "--length", "5", "--protocol", "random", "--seeds", "2"]),
        ("atlas", ["atlas", "--max-length", "3"]),
    ):
        path = folder / f"{kind}.json"
        assert main([*argv, "--json", str(path)]) == 0
        files[kind] = path
    return files


def test_our_outputs_pass_both_validators(outputs: dict[str, Path]) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    for kind, path in outputs.items():
        data = json.loads(path.read_text())
        jsonschema.Draft202012Validator.check_schema(schema.SCHEMAS[kind])
        jsonschema.validate(data, schema.SCHEMAS[kind])
        assert schema.first_error(data, schema.SCHEMAS[kind]) is None


def _corrupt(data: Any, where: list[Any], value: Any) -> Any:
    copy = json.loads(json.dumps(data))
    node = copy
    for key in where[:-1]:
        node = node[key]
    if value is KeyError:
        del node[where[-1]]
    else:
        node[where[-1]] = value
    return copy


CORRUPTIONS = [
    ("fd", ["points"], 5, "points: expected array, got 5"),
    ("fd", ["points"], [], "points: expected at least 1 entries, got 0"),
    ("fd", ["points", 0, "V"], "1e999999999", "points[0].V: expected an exact number"),
    ("fd", ["points", 0, "V"], "-1/2", "points[0].V: expected a number >= 0"),
    ("fd", ["points", 0, "density"], "3/2", "points[0].density: expected a number <= 1"),
    ("fd", ["parameters", "a"], "0", "parameters.a: expected a number > 0"),
    ("fd", ["parameters", "length"], True, "parameters.length: expected integer, got True"),
    ("fd", ["random_starts", 0, "wilson95"], ["0.1"], "wilson95: expected at least 2"),
    ("fd", ["parameters"], KeyError, "parameters: missing"),
    ("hysteresis", ["loops"], [], "loops: expected at least 1 entries, got 0"),
    ("hysteresis", ["loops", 0, "up", 0, "density"], "1e999999999", "loops[0].up[0].density"),
    ("hysteresis", ["loops", 0, "leave_up"], 0.5, "loops[0].leave_up: expected string"),
    ("hysteresis", ["loops", 0, "seed"], -1, "loops[0].seed: expected at least 0"),
    ("atlas", ["beyond_fd"], {}, "beyond_fd: expected array"),
    ("atlas", ["rings_per_second"], "fast", "rings_per_second: expected number"),
    ("atlas", ["densities", 0, "V", 0], None, "densities[0].V[0]: expected string, got None"),
]


@pytest.mark.parametrize(("kind", "where", "value", "message"), CORRUPTIONS)
def test_a_bad_field_is_named_and_both_validators_agree(
    kind: str, where: list[Any], value: Any, message: str, outputs: dict[str, Path], tmp_path: Path
) -> None:
    data = _corrupt(json.loads(outputs[kind].read_text()), where, value)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ModelError, match="^--from .*bad.json: ") as err:
        load(str(path), kind)
    assert message in str(err.value) and "\n" not in str(err.value)
    jsonschema = pytest.importorskip("jsonschema")
    if "expected a number" not in message:  # the bounds of "p/q" are our own keyword
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(data, schema.SCHEMAS[kind])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('{"kind": "blank-traffic fd"}', "parameters: missing"),
        ("[" * 200_000 + "]" * 200_000, "nested too deeply"),
        ('{"kind": "blank-traffic fd", "x": NaN}', "NaN is not a JSON number"),
        ("1" * 5000, "not a JSON file"),
        ("", "not a JSON file"),
        ('{"kind": "blank-traffic atlas"}', "not the output of 'blank-traffic fd --json'"),
    ],
)
def test_broken_files_are_one_line(text: str, message: str, tmp_path: Path) -> None:
    path = tmp_path / "f.json"
    path.write_text(text)
    with pytest.raises(ModelError, match=message):
        load(str(path), "fd")


def test_from_with_run_parameters_or_a_copy(
    outputs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    source = str(outputs["fd"])
    code, _, err = run(["fd", "--from", source, "--length", "1000"], capsys)
    assert code == 2 and "--length would be ignored" in err
    code, _, err = run(["fd", "--from", source, "--scheduler", "tcp://127.0.0.1:1"], capsys)
    assert code == 2 and "--scheduler would be ignored" in err
    copy = tmp_path / "copy.json"
    code, out, _ = run(["fd", "--from", source, "--json", str(copy)], capsys)
    assert code == 0 and json.loads(copy.read_text()) == json.loads(Path(source).read_text())
    assert out.startswith("fd: a = 1/2")
    code, _, err = run(["fd", "--from", source, "--json", source], capsys)
    assert code == 2 and "name the same path" in err


def test_fd_default_densities_fit_the_length(capsys: pytest.CaptureFixture[str]) -> None:
    from blank_traffic.cli.experiments import default_densities

    fit = default_densities(20)
    assert Fraction(1, 50) not in fit and Fraction(1, 20) not in fit  # 0.4, 1.0 particles
    assert Fraction(3, 50) in fit and Fraction(47, 50) in fit
    assert all(1 <= ring_count(rho, 20) <= 19 for rho in fit)
    code, out, _ = run(["fd", "--length", "20", "--starts", "jammed"], capsys)
    assert code == 0 and "fd: a = 1/2, v = 1, L = 20" in out
    code, _, err = run(["fd", "--length", "1"], capsys)
    assert code == 2 and "holds no density of the default grid" in err
    code, _, err = run(["fd", "--length", "20", "--densities", "1/50"], capsys)
    assert code == 2 and "too small for the density 1/50" in err  # given: refused as before


@pytest.mark.parametrize(
    ("address", "message"),
    [
        ("foo://127.0.0.1:1", "the transport 'foo' is not supported"),
        ("tls://127.0.0.1:8786", "the transport 'tls' is not supported"),
        ("ucx://127.0.0.1:8786", "the transport 'ucx' is not supported"),
        ("inproc://x", "the transport 'inproc' is not supported"),
        ("tcp://127.0.0.1", "expected tcp://HOST:PORT with a port number"),
        ("tcp://127.0.0.1:x", "expected tcp://HOST:PORT with a port number"),
        ("tcp://127.0.0.1:0", "the port must be 1 to 65535"),
        ("tcp://127.0.0.1:65536", "the port must be 1 to 65535"),
        ("127.0.0.1:8786", "expected an address such as"),
        (5, "expected an address such as"),
    ],
)
def test_scheduler_addresses(address: object, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        check_scheduler(address)


def test_good_scheduler_addresses_parse() -> None:
    assert parse_scheduler("tcp://127.0.0.1:8786") == ("127.0.0.1", 8786)
    assert parse_scheduler("tcp://[::1]:8786") == ("::1", 8786)
    assert parse_scheduler("tcp://scheduler-0.local:1") == ("scheduler-0.local", 1)
    assert parse_scheduler(None) is None


def test_a_dead_scheduler_is_refused_at_once(capsys: pytest.CaptureFixture[str]) -> None:
    """Nobody listens on port 1: one line, well before Dask's own 10 s timeout (the
    connection is tried before distributed is imported)."""
    import time

    began = time.monotonic()
    code, _, err = run(["fd", "--length", "6", "--scheduler", "tcp://127.0.0.1:1"], capsys)
    assert code == 2 and "cannot connect" in err and err.count("\n") == 1
    assert time.monotonic() - began < 8


def test_report_is_a_subcommand_with_one_line_errors(
    outputs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(["report", "loops", str(outputs["hysteresis"])], capsys)
    assert code == 0 and out.startswith("| a | L | protocol |") and "| random | 2 |" in out
    for argv, message in (
        (["report"], "required"),
        (["report", "loops", str(tmp_path / "none.json")], "no such file"),
        (["report", "starts", str(outputs["hysteresis"])], "not the output of 'blank-traffic fd"),
        (["report", "starts-figure", "x.png"], "give the fd JSON files"),
        (["report", "starts-figure", "x.jpg", str(outputs["fd"])], "must end in .png or .svg"),
    ):
        code, out, err = run(argv, capsys)
        assert code == 2 and err.count("\n") == 1 and message in err, (argv, err)
        assert out == ""  # the usage no longer goes to stdout
    import subprocess
    import sys

    old = [sys.executable, "-m", "blank_traffic.experiments.report", "loops", "h.json"]
    done = subprocess.run(old, capture_output=True, text=True, check=False, cwd=tmp_path)
    assert done.returncode == 2 and done.stdout == ""  # the old module form says where it went
    assert done.stderr.count("\n") == 1 and "blank-traffic report loops h.json" in done.stderr


def test_constructions_at_their_boundary() -> None:
    np = pytest.importorskip("numpy")
    assert cons.start("jammed", HALF, np.int64(4), HALF) == cons.jammed(HALF, 4)
    for thunk, message in (
        (lambda: cons.start("jammed", HALF, 8, "garbage"), "a: cannot read 'garbage'"),
        (lambda: cons.random(HALF, 8, None), "seed must be a whole number >= 0, got None"),
        (lambda: cons.random(HALF, 8, True), "seed must be a whole number >= 0, got True"),
        (lambda: cons.random(HALF, 8, -3), "seed must be a whole number >= 0, got -3"),
        (lambda: cons.start("random", HALF, 8, HALF, seed=-3), "got -3"),
        (lambda: cons.perturbation([Fraction(-2), Fraction(0)], HALF), "velocity -2"),
        (lambda: cons.free(HALF, 10**12), "more than 100000000 sites"),
        (lambda: cons.start(None, HALF, 8, HALF), "start must be one of"),
    ):
        with pytest.raises(ModelError, match=message):
            thunk()
    assert cons.random(HALF, 8, 3) != cons.random(HALF, 8, 4)


def test_ring_count_sweep_and_atlas_at_their_boundary() -> None:
    pytest.importorskip("numpy")
    from blank_traffic.experiments.atlas import atlas_experiment
    from blank_traffic.experiments.hysteresis import Sweep

    with pytest.raises(ModelError, match=r"rho must be a density in \(0, 1\), got 0"):
        ring_count(0, 10)
    with pytest.raises(ModelError, match="--max-length must be a whole number >= 1, got 0"):
        atlas_experiment(HALF, 2, 0)
    with pytest.raises(ModelError, match="too large to enumerate"):
        atlas_experiment(HALF, 2, 10**30)
    state = Sweep(HALF, Fraction(1), 3)
    with pytest.raises(ModelError, match="the ring has no particle"):
        state.remove_gentle()
    for _ in range(3):
        state.add_gentle()
    with pytest.raises(ModelError, match="the ring of 3 sites is full"):
        state.add_gentle()


def test_strategies_refuse_with_invalid_argument() -> None:
    from hypothesis.errors import InvalidArgument

    from blank_traffic import strategies

    for thunk, message in (
        (lambda: strategies.rationals(-1), "max_value must be a rational >= 0"),
        (lambda: strategies.rationals(0, positive=True), "no rational n/d > 0"),
        (lambda: strategies.rationals("x"), "max_value: cannot read 'x'"),
        (lambda: strategies.ring_batches(min_rings=0), "min_rings"),
        (lambda: strategies.admissible_configs(HALF, 1, min_size=3, max_size=2), "min_size 3"),
    ):
        with pytest.raises(InvalidArgument, match=message):
            thunk()
        with pytest.raises(ModelError):  # and the project's convention too
            thunk()


def test_lifetime_for_v_below_one_is_none_at_once() -> None:
    """For v < 1 every [x_i] = 0: no particle moves, J(t) = J for ever; decided without
    running the horizon (10^12 steps ran for ever); the arguments are still checked."""
    import time

    jam = spec.parse(".....00", HALF)
    began = time.monotonic()
    assert spec.lifetime(jam, 5, 6, HALF, v=HALF, horizon=10**12) is None
    assert time.monotonic() - began < 1
    for state in spec.orbit(jam, HALF, v=HALF, steps=5, boundary="line"):
        assert [i for i, x in enumerate(state) if x >= 0] == [5, 6]  # no particle moves
    with pytest.raises(ModelError, match="not a jam"):
        spec.lifetime(jam, 4, 6, HALF, v=HALF)
    with pytest.raises(ModelError, match="horizon must be a whole number"):
        spec.lifetime(jam, 5, 6, HALF, v=HALF, horizon=-1)


def test_the_empty_ring_is_the_specs_empty_configuration() -> None:
    """A ring of 0 sites: the spec accepts the empty configuration (T maps it to itself,
    no jam), so the engine does too, and every question it cannot answer is refused."""
    impl = pytest.importorskip("blank_traffic.impl")
    ring = impl.Ring.from_arrays([], [], 0, HALF)
    assert ring.n_jams() == 0 == len(spec.jams((), "ring"))
    assert ring.run(3).to_config() == () == spec.orbit((), HALF, steps=3)[-1]
    with pytest.raises(ModelError, match="no particles"):
        ring.time_average_velocity()
    with pytest.raises(ModelError, match="no particles"):
        spec.time_average_velocity((), HALF)


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_progress_bar_closes_itself_at_its_total() -> None:
    stream = _Terminal()
    bar = Progress(3, "hysteresis", stream=stream, delay=0.0)
    for _ in range(3):
        bar.update()
    text = stream.getvalue()
    assert text.endswith("3/3\n") and text.count("\n") == 1
    bar.close()  # once only
    assert stream.getvalue() == text
