"""The commands fd, hysteresis and atlas end to end on small rings: the JSON is exact and
equal to the spec, the pictures are written, bad arguments give one line and status 2."""

from __future__ import annotations

import itertools
import json
import sys
from fractions import Fraction
from pathlib import Path
from typing import Any

import blank_traffic.spec as spec
import pytest
from blank_traffic.spec.constructions import start

from blank_traffic.cli import main

HALF = Fraction(1, 2)


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def read(path: Path) -> dict[str, Any]:
    return json.loads(path.read_text())


def test_fd_points_equal_the_spec(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "fd.json"
    code, text, _ = run(
        [
            "fd",
            "--a",
            "1/2",
            "--length",
            "12",
            "--densities",
            "0.1:0.9:0.1",
            "--starts",
            "free,jammed,random,random-velocities,perturbed",
            "--seeds",
            "3",
            "--json",
            str(out),
            "--png",
            str(tmp_path / "fd.png"),
            "--svg",
            str(tmp_path / "fd.svg"),
        ],
        capsys,
    )
    assert code == 0 and text.startswith("fd: a = 1/2")
    data = read(out)
    assert data["kind"] == "blank-traffic fd"
    assert data["provenance"]["command"].startswith("blank-traffic fd --a 1/2")
    assert data["gamma1"] == "1/3" and data["gamma2"] == "1/2"
    assert (tmp_path / "fd.png").stat().st_size > 1000
    assert (tmp_path / "fd.svg").stat().st_size > 1000
    points = data["points"]
    # 0.1:0.9:0.1 on 12 sites: N = 1, 2, 4, 5, 6, 7, 8, 10, 11 (0.3 -> 4 and 0.4 -> 5 ...)
    assert len({p["particles"] for p in points}) == len({p["density"] for p in points})
    assert {p["family"] for p in points} == {
        "free",
        "jammed",
        "random",
        "random-velocities",
        "perturbed",
    }
    for p in points:
        rho = Fraction(p["density"])
        assert rho == Fraction(p["particles"], 12)
        x = start(p["family"], rho, 12, HALF, 1, p["seed"] or 0)
        assert Fraction(p["V"]) == spec.time_average_velocity(x, HALF, 1)
        assert p["fd"] == [str(f) for f in sorted(spec.fundamental_diagram(rho, HALF))]
        assert p["on_fd"] is True  # Theorem 3.1 on rings of 12 sites
        orbit = spec.orbit(x, HALF, 1, p["transient"] + p["period"])
        later, first = orbit[-1], orbit[p["transient"]]
        assert later in {first[s:] + first[:s] for s in range(12)}
        assert spec.orbit(first, HALF, 1, p["exact_period"])[-1] == first
    for skipped in data["skipped"]:
        assert skipped["family"] in ("free", "perturbed")
        assert Fraction(skipped["density"]) > spec.gamma2()
    for row in data["random_starts"]:
        mine = [
            p for p in points if p["family"] == row["family"] and p["density"] == row["density"]
        ]
        assert row["rings"] == len(mine) == 3
        assert row["upper"] == sum(p["V"] == "1" for p in mine)
    # --from redraws without rerunning and does not rewrite the JSON
    before = out.read_text()
    code, _, _ = run(["fd", "--from", str(out), "--png", str(tmp_path / "again.png")], capsys)
    assert code == 0 and (tmp_path / "again.png").stat().st_size > 1000
    assert out.read_text() == before


def test_hysteresis_records_replay_in_the_spec(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for protocol in ("gentle", "random"):
        out = tmp_path / f"{protocol}.json"
        args = ["hysteresis", "--a", "1/3", "--length", "14", "--protocol", protocol]
        code, text, _ = run([*args, "--seeds", "2", "--json", str(out)], capsys)
        assert code == 0 and "leaves the upper branch" in text
        data = read(out)
        assert len(data["loops"]) == (2 if protocol == "random" else 1)
        for lp in data["loops"]:
            up, down = lp["up"], lp["down"]
            assert [r["particles"] for r in up] == list(range(1, 14))
            assert [r["particles"] for r in down] == list(range(12, 0, -1))
            for r in up + down:
                x = spec.parse(r["start"], Fraction(1, 3))
                assert spec.density(x) == Fraction(r["density"])
                assert Fraction(r["V"]) == spec.time_average_velocity(x, Fraction(1, 3))
            leave = next((r["density"] for r in up if r["V"] != "1"), None)
            back = next((r["density"] for r in down if r["V"] == "1"), None)
            assert (lp["leave_up"], lp["return_down"]) == (leave, back)
    (tmp_path / "loop.png").unlink(missing_ok=True)
    code, _, _ = run(
        ["hysteresis", "--from", str(tmp_path / "random.json"), "--svg", str(tmp_path / "l.svg")],
        capsys,
    )
    assert code == 0 and (tmp_path / "l.svg").stat().st_size > 1000


def test_gentle_addition_follows_its_definition() -> None:
    """Empty ring of 8: the first particle at (8 - 1)//2 = 3 with min{v, 7} = 1; the next
    in the middle of the 7 holes from site 4, at 4 + 3 = 7."""
    from blank_traffic.experiments.hysteresis import loop

    up = loop(("1/2", "1", 8, "gentle", 0))["up"]
    assert up[0]["start"] == ". . . 1 . . . ."
    assert up[1]["start"] == ". . . 1 . . . 1"


def brute_atlas(a: Fraction, v: int, max_length: int) -> dict[str, set[str]]:
    q = a.denominator
    grid = [spec.HOLE, *(Fraction(k, q) for k in range(v * q + 1))]
    found: dict[str, set[str]] = {}
    for length in range(1, max_length + 1):
        seen = set()
        for x in itertools.product(grid, repeat=length):
            if not any(e >= 0 for e in x) or not spec.is_admissible(x, v):
                continue
            canon = min(x[r:] + x[:r] for r in range(length))
            if canon in seen:
                continue
            seen.add(canon)
            rho = str(spec.density(x))
            found.setdefault(rho, set()).add(str(spec.time_average_velocity(x, a, v)))
    return found


def test_atlas_equals_the_spec_on_every_small_ring(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "atlas.json"
    code, text, _ = run(
        ["atlas", "--a", "1/2", "--v", "2", "--max-length", "5", "--json", str(out)], capsys
    )
    assert code == 0 and "rings/s" in text
    data = read(out)
    assert data["rings"] == 200  # rotation classes of admissible rings of 1..5 sites
    want = brute_atlas(HALF, 2, 5)
    assert {row["density"]: set(row["V"]) for row in data["densities"]} == want
    assert data["beyond_fd"]
    for row in data["beyond_fd"]:
        x = spec.parse(row["ring"], HALF)
        assert len(x) == row["length"]
        assert str(spec.time_average_velocity(x, HALF, 2)) == row["V"]
        assert Fraction(row["V"]) not in spec.fundamental_diagram(Fraction(row["density"]), HALF, 2)
        smaller = brute_atlas(HALF, 2, row["length"] - 1) if row["length"] > 1 else {}
        assert row["V"] not in smaller.get(row["density"], set())


@pytest.mark.parametrize(
    "args, message",
    [
        (["fd", "--densities", "0:0.5:0.1", "--length", "10"], "outside (0, 1)"),
        (["fd", "--densities", "1.2", "--length", "10"], "outside (0, 1)"),
        (["fd", "--densities", "0.01", "--length", "10"], "too small for the density"),
        (["fd", "--starts", "free,bernoulli", "--length", "10"], "unknown start"),
        (["fd", "--starts", "free", "--v", "3/2", "--length", "10"], "needs a whole --v"),
        (["fd", "--a", "0", "--length", "10"], "must be positive"),
        (["fd", "--length", "10", "--scheduler", "nowhere"], "--scheduler"),
        (["fd", "--length", "10", "--json", "/no/such/dir/x.json"], "does not exist"),
        (["hysteresis", "--protocol", "shy", "--length", "10"], "unknown protocol"),
        (["hysteresis", "--length", "2"], "at least 3"),
        (["atlas", "--v", "9", "--max-length", "18"], "leave int64"),
    ],
)
def test_bad_arguments_give_one_line(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(args, capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and message in err


def test_from_a_file_that_is_not_ours(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    other = tmp_path / "other.json"
    other.write_text('{"kind": "something else"}')
    garbage = tmp_path / "garbage.json"
    garbage.write_text("not json")
    hyst = tmp_path / "h.json"
    main(["hysteresis", "--length", "6", "--json", str(hyst)])
    capsys.readouterr()
    for path, cmd in ((other, "fd"), (garbage, "fd"), (hyst, "fd"), (tmp_path / "none", "atlas")):
        code, _, err = run([cmd, "--from", str(path), "--png", str(tmp_path / "x.png")], capsys)
        assert code == 2 and err.count("\n") == 1 and "--from" in err
    assert not (tmp_path / "x.png").exists()


def test_without_matplotlib_a_picture_is_refused_before_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """One rule for every command (issue 17, item 10): a picture without matplotlib is
    exit status 2 and one line naming the extra, before any work (as simulate --png)."""
    for name in [m for m in sys.modules if m.split(".")[0] == "matplotlib"]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib: ImportError
    out = tmp_path / "fd.json"
    main(["fd", "--length", "10", "--densities", "0.5", "--json", str(out)])
    capsys.readouterr()
    for argv in (
        ["fd", "--length", "10", "--densities", "0.5", "--json", str(tmp_path / "n.json")],
        ["fd", "--from", str(out)],
        ["hysteresis", "--length", "6"],
        ["atlas", "--max-length", "3"],
    ):
        code, _, err = run([*argv, "--png", str(tmp_path / "p.png")], capsys)
        assert code == 2, argv
        assert err.count("\n") == 1 and "pip install 'blank-traffic[plot]'" in err
    assert not (tmp_path / "p.png").exists() and not (tmp_path / "n.json").exists()


def test_space_time_writes_png_and_svg(tmp_path: Path) -> None:
    from blank_traffic.support import plot

    states = spec.orbit(spec.parse("01..1.", HALF), HALF, 1, 6)
    for name in ("st.png", "st.svg"):
        plot.space_time(states, HALF, 1, str(tmp_path / name))
        assert (tmp_path / name).stat().st_size > 1000
    with pytest.raises(spec.ModelError, match=".png or .svg"):
        plot.space_time(states, HALF, 1, str(tmp_path / "st.pdf"))
