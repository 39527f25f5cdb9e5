"""The maintainer commands live in tools/, not in the installed command line (issue 16):
the user help lists none of them, their old forms say in one line where they went, and the
scripts run from any folder with the checkout's paths and the command line's one-line
errors.  That each writer reproduces its checked-in file is tested beside the file's other
checks: tests/slow/test_reference_vectors.py, tests/fast/test_reference_trace.py and
tests/fast/test_search_manifest.py."""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import pytest

from blank_traffic.cli import EXTENSIONS, build_parser, main, moved

ROOT = Path(__file__).resolve().parents[2]
TOOLS = ("vectors", "traceability", "claims_doc", "manifest")

#: The options and subcommands that left, by the user help page that had them.
GONE = {
    (): ["vectors"],
    ("prove",): ["--write-manifest", "--search-only"],
    ("search",): ["--write-claims"],
}


@pytest.mark.parametrize("page", sorted(GONE))
def test_the_user_help_lists_no_maintainer_command(
    page: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*page, "--help"]) == 0
    text = capsys.readouterr().out
    assert "usage: blank-traffic" in text and "--help" in text
    for word in GONE[page]:
        assert word not in text, (page, word)
    assert "vectors" not in {name for name, _ in EXTENSIONS}


#: Old forms and the script each line must name.
OLD_FORMS = [
    (["vectors", "generate"], "python tools/vectors.py in a checkout"),
    (["vectors", "generate", "--out", "vectors"], "python tools/vectors.py in a checkout"),
    (["vectors", "trace"], "python tools/traceability.py in a checkout"),
    (["vectors", "trace", "--out", "docs/TRACEABILITY.md"], "python tools/traceability.py"),
    (["vectors"], "python tools/vectors.py or python tools/traceability.py"),
    (["vectors", "--help"], "python tools/vectors.py or python tools/traceability.py"),
    (["prove", "--write-manifest"], "python tools/manifest.py in a checkout"),
    (["prove", "--timeout", "60", "--write-manifest"], "python tools/manifest.py in"),
    (["prove", "--search-only"], "python tools/manifest.py --search-only in a checkout"),
    (["prove", "--write-manifest", "--search-only"], "python tools/manifest.py --search-only"),
    (["search", "thm-2.1", "--json", "x.json", "--write-claims", "C.md"], "tools/claims_doc.py"),
    (["search", "--write-claims", "docs/CLAIMS.md"], "python tools/claims_doc.py in a checkout"),
    (["search", "--write-claims=CLAIMS.md"], "python tools/claims_doc.py in a checkout"),
]


@pytest.mark.parametrize(("argv", "script"), OLD_FORMS)
def test_an_old_form_names_its_script_in_one_line(
    argv: list[str],
    script: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1, err
    assert err.startswith("blank-traffic: error: ") and "maintainer command" in err, err
    assert script in err and "tools/README.md" in err, err
    assert list(tmp_path.iterdir()) == []  # nothing written


@pytest.mark.parametrize(
    "argv",
    [
        ["prove", "--list"],
        ["prove", "thm-2.1", "--json", "out.json"],
        ["search", "thm-2.1", "--json", "--write-claims.json"],  # a value, not the option
        ["search", "thm-2.1", "--json", "--write-claims"],  # a file named --write-claims
        ["prove", "thm-2.1", "--json", "--search-only"],
        ["conformance", "--", "vectors", "generate"],
        ["simulate", "vectors", "--a", "1/2"],
        ["examples", "vectors"],
        [],
    ],
)
def test_no_user_command_is_taken_for_an_old_form(argv: list[str]) -> None:
    assert moved(argv) is None, argv
    assert moved(["prove", *argv[1:], "--write-manifest"]) is not None  # the same, moved


def test_the_top_level_choices_are_the_user_commands() -> None:
    """argparse's own list (an unknown subcommand's error) names no maintainer command."""
    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert set(sub.choices) == {name for name, _ in EXTENSIONS}
    assert "vectors" not in sub.choices


@pytest.mark.parametrize("name", TOOLS)
def test_each_script_runs_from_any_folder(name: str, tmp_path: Path) -> None:
    """Each script's --help, run by python from another folder: it finds its sibling module and
    the package, prints its usage under its own name, and writes nothing."""
    done = subprocess.run(
        [sys.executable, str(ROOT / "tools" / f"{name}.py"), "--help"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(f"usage: tools/{name}.py") and done.stderr == ""
    assert max(len(line) for line in done.stdout.splitlines()) <= 100
    assert list(tmp_path.iterdir()) == []


def test_a_script_without_the_package_says_so_in_one_line(tmp_path: Path) -> None:
    """Run by a python that cannot import blank_traffic (-S: no site-packages, so no
    editable install): one line naming the venv to use, exit status 2."""
    done = subprocess.run(
        [sys.executable, "-S", str(ROOT / "tools" / "vectors.py")],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr, done.stderr
    assert "cannot import blank_traffic" in done.stderr and ".venv/bin/python" in done.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("name", "default"),
    [
        ("vectors", ROOT / "vectors"),
        ("traceability", ROOT / "docs" / "TRACEABILITY.md"),
        ("claims_doc", ROOT / "docs" / "CLAIMS.md"),
    ],
)
def test_the_writers_default_to_the_checkout_not_the_current_folder(
    name: str, default: Path, tool, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    parser = argparse.ArgumentParser()
    tool(name).register(parser)
    assert Path(parser.parse_args([]).out) == default
    assert default.exists()


def test_a_script_refuses_another_trees_package(
    tool, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A script whose blank_traffic is not its checkout's (another clone's venv, or a plain
    install) would read and write that tree: one line, exit status 2, before any work."""
    from blank_traffic.search import manifest

    script = tool("manifest")
    import checkout  # tools/checkout.py, the module the script uses

    monkeypatch.setattr(checkout, "ROOT", tmp_path / "clone")
    monkeypatch.setattr(manifest, "run_search_tier", lambda *a, **k: pytest.fail("ran"))
    monkeypatch.setattr(manifest, "write", lambda *a, **k: pytest.fail("wrote"))
    assert script.main(["--search-only"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1, err
    assert err.startswith("tools/manifest.py: error: the blank_traffic imported is the one in")
    assert str(ROOT) in err and "not this checkout's" in err


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--timeout", "nan"], ["--timeout must be a number of seconds > 0"]),
        (["--timeout", "0"], ["--timeout must be a number of seconds > 0"]),
        (["--timeout", "inf"], ["at most 86400"]),
        (["--timeout", "1e309"], ["at most 86400"]),
        (["--timeout", "-5"], ["--timeout must be"]),
        (["--timeout", "abc"], ["--timeout must be"]),
        (["--timeout"], ["expected one argument"]),
        (["--search-only", "--timeout", "60"], ["--search-only runs no check", "--timeout"]),
        (["thm-2.1"], ["unrecognized arguments: thm-2.1"]),
        (["--write-manifest"], ["unrecognized arguments: --write-manifest"]),
    ],
)
def test_the_manifest_script_refuses_bad_arguments_before_any_check(
    argv: list[str],
    words: list[str],
    tool,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Its argument errors (the full rewrite runs every check, so it is not run here)."""
    from blank_traffic.search import manifest

    for name in ("run_symbolic", "run_search_tier", "write"):
        monkeypatch.setattr(manifest, name, lambda *a, **k: pytest.fail("ran"))
    assert tool("manifest").main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1, err
    assert err.startswith("tools/manifest.py: error: "), err
    for word in words:
        assert word in err, err


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--out", ""], ["--out is empty"]),  # Path("") would be the current folder
        (["--out", " "], ["--out is empty"]),
        (["--out", "1" * 5000], ["--out 1111", "cannot write there"]),
        (["--out", "/nonexistent-folder"], ["--out /nonexistent-folder"]),
        (["--out"], ["expected one argument"]),
        (["extra"], ["unrecognized arguments: extra"]),
    ],
)
def test_the_vectors_script_refuses_a_bad_folder_before_generating(
    argv: list[str],
    words: list[str],
    tool,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    from blank_traffic.reference import vectors

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(vectors, "build_tests", lambda: pytest.fail("generated"))
    assert tool("vectors").main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1, err
    assert err.startswith("tools/vectors.py: error: "), err
    for word in words:
        assert word in err, err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["traceability", "claims_doc"])
def test_the_document_scripts_refuse_an_unwritable_path(
    name: str, tool, capsys: pytest.CaptureFixture[str]
) -> None:
    assert tool(name).main(["--out", "/nonexistent-folder/x.md"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1, err
    assert err.startswith(f"tools/{name}.py: error: --out /nonexistent-folder/x.md"), err


def test_the_labels_writer_refuses_an_unreadable_source_before_writing(
    tool, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--labels-from`` names the paper's LaTeX source; a missing one is one line, and neither
    paper/labels.json nor the table is touched."""
    labels = ROOT / "paper" / "labels.json"
    before = labels.read_bytes()
    out_file = tmp_path / "t.md"
    missing = tmp_path / "no-such.tex"
    assert tool("traceability").main(["--out", str(out_file), "--labels-from", str(missing)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1, err
    assert err.startswith(f"tools/traceability.py: error: --labels-from {missing}"), err
    assert labels.read_bytes() == before and not out_file.exists()
