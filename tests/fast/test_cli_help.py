"""Help that teaches: every help page, of every subcommand the parser has (EXTENSIONS too),
fits 100 columns, describes every option, mentions each one, and carries no markup."""

from __future__ import annotations

import argparse
import re

import pytest
from blank_traffic.support.output import PAPER

from blank_traffic import __version__
from blank_traffic.cli import EXTENSIONS, build_parser, main, plain, summary_line


def subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """The parser's subcommands, read from the parser itself (so later ones are included)."""
    found: dict[str, argparse.ArgumentParser] = {}
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, child in action.choices.items():
                found[name] = child
                found.update({f"{name} {k}": v for k, v in subparsers(child).items()})
    return found


PARSER = build_parser()
PAGES = {"": PARSER, **subparsers(PARSER)}


def test_every_extension_is_a_subcommand() -> None:
    assert {name for name, _ in EXTENSIONS} <= set(PAGES)
    assert {"simulate", "examples", "prove"} <= set(PAGES)


@pytest.mark.parametrize("name", sorted(PAGES))
def test_help_page_fits_describes_and_mentions_every_option(
    name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    parser = PAGES[name]
    assert main([*name.split(), "--help"]) == 0
    text = capsys.readouterr().out
    assert text == parser.format_help()
    too_wide = [line for line in text.splitlines() if len(line) > 100]
    assert not too_wide, f"{name or 'top level'}: lines over 100 columns: {too_wide}"
    assert parser.description and parser.description.strip(), f"{name}: no description"
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            continue
        assert action.help and action.help.strip(), f"{name}: {action.dest} has no help"
        if action.option_strings:
            assert max(action.option_strings, key=len) in text, f"{name}: {action.dest}"
        else:
            metavar = action.metavar if isinstance(action.metavar, str) else action.dest
            assert metavar in text, f"{name}: positional {metavar} not shown"
    for mark in ("``", ":func:", ":class:", ":mod:", "**"):
        assert mark not in text, f"{name}: markup {mark!r} in the help"
    assert not re.search(r"^\s*\.\. [a-z-]+::", text, re.M), f"{name}: an RST directive"


def test_top_level_lists_each_subcommand_on_one_line_and_three_examples(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["--help"]) == 0
    text = capsys.readouterr().out
    for name, child in subparsers(PARSER).items():
        if " " in name:
            continue
        line = re.compile(rf"^    {name} +{re.escape(summary_line(child.description))}$", re.M)
        assert line.search(text), (name, summary_line(child.description))
        assert summary_line(child.description)
    examples = text[text.index("examples:") :]
    commands = re.findall(r"^  (blank-traffic .+)$", examples, re.M)
    assert len(commands) >= 3


def test_the_top_level_examples_run(capsys: pytest.CaptureFixture[str]) -> None:
    """The examples of the top-level help are real: the simulate and examples ones run, and
    the prove one names a check of the manifest."""
    text = PARSER.format_help()
    commands = re.findall(r"^  blank-traffic (.+)$", text, re.M)
    ran = 0
    for command in commands:
        argv = command.split()
        if argv[0] == "prove":
            from blank_traffic.cli.prove import load_manifest

            assert all(i in load_manifest() for i in argv[1:] if not i.startswith("-"))
            continue
        assert main(argv) == 0, command
        ran += 1
    assert ran >= 2
    out = capsys.readouterr().out
    assert "01..1.\na.1..0\n1..1.0\n.1..0a\n" in out  # the Introduction's rows
    assert "[" in out and "(" in out  # basins and jams marked


def test_simulate_help_explains_the_notation() -> None:
    text = PAGES["simulate"].format_help()
    for token in ("'.' is a hole", "'a' the acceleration", "'3/4'", "'-1' and '-a'", "compact"):
        assert token in text
    assert "01..1." in text and "'0 1 . . 2/3 .'" in text


def test_version_prints_the_version_and_the_paper(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--version"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0] == f"blank-traffic {__version__}"
    assert " ".join(PAPER.split()) in " ".join(out.split()) and "arXiv:math/0408240" in out
    assert max(len(line) for line in out.splitlines()) <= 100


def test_plain_removes_markup() -> None:
    assert plain("``blank-traffic prove`` runs :func:`run_check`") == (
        "'blank-traffic prove' runs run_check"
    )
    assert summary_line("``blank-traffic prove [ID]``: run the checks.  More.") == "run the checks"


def test_no_subcommand_is_one_line_and_status_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "SUBCOMMAND" in err


def test_the_command_line_imports_no_heavy_module() -> None:
    """Help, version and examples work without the extras: nothing heavy loads on import."""
    import subprocess
    import sys

    code = (
        "import sys, blank_traffic.cli as c; c.build_parser().format_help(); "
        "print(sorted(m for m in ('numpy', 'numba', 'z3', 'sympy', 'matplotlib', 'dask') "
        "if m in sys.modules))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_a_command_loads_only_its_own_subcommand() -> None:
    """simulate loads none of the other subcommands' modules nor their layers (issue 16;
    with every subcommand's module imported up front it entered 28 project files, now 15)."""
    import subprocess
    import sys

    code = (
        "import io, contextlib, sys, blank_traffic.cli as c\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert c.main(['simulate', '01..1.', '--a', '1/2']) == 0\n"
        "print(sorted(m for m in sys.modules if m.startswith('blank_traffic.')"
        " and m.split('.')[1] in ('cli', 'search', 'proofs', 'experiments', 'reference', 'impl')))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "['blank_traffic.cli']"
    assert main(["fd", "--help"]) == 0  # the others still parse when named
