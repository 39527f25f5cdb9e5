"""`blank-traffic search` and `blank-traffic prove` through main(argv), in-process: a user's
own claim end to end, listings, JSON with provenance, the prove table on screen, and the
bad-input reproducers of issue 10 (one line on stderr, exit status 2, before any work)."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import pytest

from blank_traffic.cli import main

USER_MODULE = '''
from blank_traffic.spec import density, gamma1, jams, step, time_average_velocity


def rest_start_jams(inst):
    """Starting from rest above gamma_1, a ring ends on the jammed branch (V < 1)."""
    x = inst.config
    if inst.boundary != "ring" or any(z > 0 for z in x) or not 0 < density(x) < 1:
        return True
    if density(x) <= gamma1(inst.a, inst.v):
        return True
    return time_average_velocity(x, inst.a, inst.v) < 1


def always(inst):
    return True
'''


@pytest.fixture
def user_module(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> str:
    (tmp_path / "my_conjectures.py").write_text(textwrap.dedent(USER_MODULE))
    monkeypatch.syspath_prepend(str(tmp_path))
    return "my_conjectures"


def test_user_claim_end_to_end(
    user_module: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "found.json"
    argv = ["search", "--claim", f"{user_module}:rest_start_jams", "--max-sites", "6"]
    code = main([*argv, "--a", "1/3", "--json", str(out)])
    text = capsys.readouterr().out
    assert code == 1
    assert "verdict  counterexample" in text
    assert "counterexample  . 0   (a = 1/3, v = 1, ring)" in text
    assert "replay   blank-traffic simulate '. 0' --a 1/3 --v 1 --boundary ring" in text
    report = json.loads(out.read_text())
    assert report["provenance"]["command"].startswith("blank-traffic search --claim")
    assert report["result"]["counterexample"]["config"] == ". 0"
    assert report["result"]["engine"] == "exhaustive"


def test_user_claim_that_holds(user_module: str, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["search", "--claim", f"{user_module}:always", "--max-sites", "3"])
    text = capsys.readouterr().out
    assert code == 0
    assert "no counterexample in this domain (" in text and "proved" not in text


def test_search_list_names_every_claim(capsys: pytest.CaptureFixture[str]) -> None:
    from blank_traffic.search.registry import CLAIMS

    assert main(["search", "--list"]) == 0
    text = capsys.readouterr().out
    assert all(c.id in text for c in CLAIMS)
    assert max(len(line) for line in text.splitlines()) <= 100


@pytest.mark.parametrize(
    "argv",
    [
        ["search", "no-such-claim"],
        ["search", "thm-2.1", "--budget", "inf"],
        ["search", "thm-2.1", "--budget", "nan"],
        ["search", "thm-2.1", "--a", "1/2,,1"],
        ["search", "thm-2.1", "--a", "2"],
        ["search", "thm-2.1", "--max-sites", "0"],
        ["search", "thm-2.1", "--json", "/nonexistent/x.json"],
        ["search", "thm-2.1", "--scheduler", "nowhere"],
        ["search", "--claim", "no_such_module_xyz:f"],
        ["search", "--claim", "nocolon"],
        ["search", "jam-growth", "--engine", "random"],
    ],
)
def test_search_bad_input_is_one_line(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("blank-traffic: error:")


def test_search_json_records_the_domain(tmp_path: Path) -> None:
    out = tmp_path / "r.json"
    assert main(["search", "thm-2.1-corrected", "--max-sites", "3", "--json", str(out)]) == 0
    result = json.loads(out.read_text())["result"]
    assert result["verdict"] == "no-counterexample" and result["instances"] > 0
    assert "at most 3 sites" in result["domain"]


# --- prove on screen (issue 11) and its reproducers (issue 10) -------------------------------


def test_prove_list(capsys: pytest.CaptureFixture[str]) -> None:
    from blank_traffic.proofs.checks import CHECKS

    assert main(["prove", "--list"]) == 0
    text = capsys.readouterr().out
    assert all(c.id in text for c in CHECKS)
    assert max(len(line) for line in text.splitlines()) <= 100


def test_prove_table_fits_and_shows_counterexamples(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["prove", "thm-4.1-count", "fd-branches", "num-part"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert max(len(line) for line in lines) <= 100
    assert lines[0].split()[:3] == ["id", "verdict", "label"]
    row = next(i for i, line in enumerate(lines) if line.startswith("thm-4.1-count"))
    below = lines[row + 1 :]
    cx = next(line for line in below if "counterexample:" in line)
    assert ". 0   (a = 1/2, v = 1, line, jam x[1, 1])" in cx
    replay = next(line for line in below if "replay:" in line)
    assert "blank-traffic simulate '. 0' --a 1/2 --v 1 --boundary line" in replay


def test_prove_quiet_prints_only_failures(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["prove", "fd-branches", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""


def test_prove_exit_status_says_whether_the_manifest_holds(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from blank_traffic.cli import prove as prove_cli

    real = prove_cli.load_manifest()
    changed = {k: dict(v, verdict="verified-bounded") for k, v in real.items()}
    monkeypatch.setattr(prove_cli, "load_manifest", lambda: changed)
    assert main(["prove", "fd-branches", "--quiet"]) == 1
    captured = capsys.readouterr()
    assert "fd-branches" in captured.out and "manifest mismatch" in captured.err


@pytest.mark.parametrize("value", ["inf", "nan", "1e309", "-1", "0"])
def test_prove_timeout_refused(value: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["prove", "num-part", "--timeout", value]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--timeout" in err[0]


def test_prove_json_path_checked_before_any_check(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from blank_traffic.cli import prove as prove_cli

    def boom(*args: object) -> None:
        raise AssertionError("a check ran before the --json path was checked")

    monkeypatch.setattr(prove_cli, "run_check", boom)
    assert main(["prove", "num-part", "--json", "/nonexistent/x.json"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--json" in err[0]


def test_prove_json_has_provenance(tmp_path: Path) -> None:
    out = tmp_path / "report.json"
    assert main(["prove", "num-part", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["provenance"]["software"] == "blank-traffic"
    assert [r["id"] for r in report["checks"]] == ["num-part"]
    assert report["checks"][0]["verdict"] == "proved"
