"""``blank-traffic simulate --random N L``: the engine's summary, checked against the spec."""

from __future__ import annotations

import io
from fractions import Fraction

import pytest

from blank_traffic import spec
from blank_traffic.cli import main
from blank_traffic.cli.simulate_random import chunk_size, random_state, run_chunks


def test_random_states_are_admissible_and_seeded() -> None:
    for boundary in ("ring", "line"):
        x = random_state(40, 90, Fraction(1, 3), Fraction(2), boundary, seed=5).to_config()
        assert spec.is_admissible(x, 2, boundary)
        assert sum(1 for xi in x if xi >= 0) == 40
        again = random_state(40, 90, Fraction(1, 3), Fraction(2), boundary, seed=5)
        assert again.to_config() == x
    other = random_state(40, 90, Fraction(1, 3), Fraction(2), "ring", seed=6)
    assert other.to_config() != random_state(40, 90, Fraction(1, 3), 2, "ring", 5).to_config()


@pytest.mark.parametrize("boundary", ["ring", "line"])
def test_summary_equals_the_spec_on_the_same_random_state(
    boundary: str, capsys: pytest.CaptureFixture[str]
) -> None:
    a, v, steps = Fraction(1, 2), Fraction(2), 30
    x = random_state(20, 60, a, v, boundary, seed=3).to_config()
    args = ["simulate", "--random", "20", "60", "--seed", "3", "--a", "1/2", "--v", "2"]
    assert main([*args, "--steps", str(steps), "--boundary", boundary]) == 0
    out = capsys.readouterr().out
    orbit = spec.orbit(x, a, v, steps, boundary)
    total = sum(spec.travel(x, a, v, steps, boundary))
    mean = Fraction(total, 20 * steps)
    flux = Fraction(total, 60 * steps)
    jams = len(spec.jams(orbit[-1], boundary))
    assert f"mean velocity  {float(mean):.6f}" in out
    assert f"flux           {float(flux):.6f}" in out
    assert f"jams at the end  {jams}\n" in out
    assert f"{float(spec.space_average_velocity(orbit[-1])):.6f}" in out


@pytest.mark.parametrize(
    ("extra", "text"),
    [
        (["--random", "50", "10"], "0 <= N <= L"),
        (["01.", "--random", "1", "3"], "either CONFIG or --random"),
        (["--random", "1", "3", "--steps", "-1"], "steps must be"),
        (["--random", "1", "3", "--v", "0"], "v must be positive"),
    ],
)
def test_bad_random_input_is_one_line_and_status_2(
    extra: list[str], text: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["simulate", "--a", "1/2", *extra]) == 2
    err = capsys.readouterr().err
    assert text in err and err.count("\n") == 1


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_runs_go_in_chunks_that_add_up_to_one_recorded_run() -> None:
    """The jams after each step, aggregated chunk by chunk, equal one recorded run; no
    per-step record is left behind (so 10^12 steps need no memory for records)."""
    a, v = Fraction(1, 3), Fraction(1)
    state = random_state(10_000, 30_000, a, v, "ring", seed=1)
    whole = state.copy().run(1000, record=True)
    stats = run_chunks(state, 1000, io.StringIO())
    assert chunk_size(state, 1000) == 200 and stats.chunks == [200] * 5
    assert state.time == 1000 and state.to_config() == whole.to_config()
    jams = whole.jams_per_step
    assert stats.steps == 1000 and stats.jams_total == int(jams.sum())
    assert (stats.jams_min, stats.jams_max) == (int(jams.min()), int(jams.max()))
    assert len(state.jams_per_step) == 0


def test_progress_bar_only_on_a_terminal() -> None:
    a, v = Fraction(1, 3), Fraction(1)
    for stream, shown in ((Terminal(), True), (io.StringIO(), False)):
        state = random_state(10_000, 30_000, a, v, "ring", seed=1)
        run_chunks(state, 1000, stream, delay=0.0)
        text = stream.getvalue()
        assert ("100% 1000/1000" in text) is shown
        assert (text == "") is not shown


def test_random_json_summary_is_exact_with_provenance(
    tmp_path: object, capsys: pytest.CaptureFixture[str]
) -> None:
    import json
    from pathlib import Path

    path = Path(str(tmp_path)) / "summary.json"
    a, v, steps = Fraction(1, 2), Fraction(2), 30
    argv = ["simulate", "--random", "20", "60", "--seed", "3", "--a", "1/2", "--v", "2"]
    assert main([*argv, "--steps", str(steps), "--json", str(path)]) == 0
    data = json.loads(path.read_text())
    x = random_state(20, 60, a, v, "ring", seed=3).to_config()
    total = sum(spec.travel(x, a, v, steps, "ring"))
    assert data["mean_velocity"] == str(Fraction(total, 20 * steps))
    assert data["total_distance"] == total and data["seed"] == 3
    assert data["provenance"]["command"].startswith("blank-traffic simulate --random 20 60")
    capsys.readouterr()
