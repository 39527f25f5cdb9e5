"""``blank-traffic vectors generate|trace`` and ``blank-traffic conformance``."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from blank_traffic.cli.experiments import count
from blank_traffic.spec import ModelError


def register_vectors(parser: argparse.ArgumentParser) -> None:
    """``vectors generate [--out DIR]``, ``vectors trace [--out FILE]``."""
    parser.description = (
        "Conformance vectors generated from the spec, and the traceability table of the "
        "paper's labels."
    )
    sub = parser.add_subparsers(dest="vectors_command", required=True)
    gen = sub.add_parser(
        "generate", help="write ring.json, line.json, signed.json (schema.json is kept by hand)"
    )
    gen.description = "Regenerate the conformance vectors from the spec (deterministic)."
    gen.add_argument(
        "--out", default="vectors", help="folder to write into (default: vectors, must exist)"
    )
    gen.set_defaults(run=cmd_generate)
    trace = sub.add_parser("trace", help="write docs/TRACEABILITY.md from the code")
    trace.description = "Regenerate docs/TRACEABILITY.md: one row per label of the paper."
    trace.add_argument(
        "--out",
        default="docs/TRACEABILITY.md",
        help="file to write (default: docs/TRACEABILITY.md)",
    )
    trace.set_defaults(run=cmd_trace)


def cmd_generate(args: argparse.Namespace) -> int:
    from pathlib import Path

    from blank_traffic.reference.vectors import write
    from blank_traffic.support.output import check_writable

    if not args.out.strip():  # Path("") is the current folder: say so rather than write there
        raise ModelError("--out is empty; give the folder to write into, e.g. --out vectors")
    check_writable(Path(args.out) / "ring.json", "--out")  # missing, unwritable, name too long
    for path in write(args.out):
        print(path)
    return 0


def cmd_trace(args: argparse.Namespace) -> int:
    from blank_traffic.reference.trace import ROOT, render
    from blank_traffic.support.output import check_writable, write_text

    if not (ROOT / "docs" / "ERRATA.md").is_file():
        raise ModelError(
            "vectors trace reads the repository (docs/, tests/); run it in a checkout, "
            f"not from an installed package ({ROOT})"
        )
    check_writable(args.out, "--out")
    write_text(args.out, render())
    print(args.out)
    return 0


#: Longest timeout accepted (a day): longer is a typo, and select() refuses huge values.
MAX_SECONDS = 86400.0


def seconds(name: str, zero: bool = False) -> Any:
    """An argparse type: a finite number of seconds > 0 (>= 0 with ``zero``), at most a
    day; nan, inf and 1e309 (inf once read) are refused with one line naming ``name``."""

    def read(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        low_ok = value >= 0 if zero else value > 0
        if not (math.isfinite(value) and low_ok and value <= MAX_SECONDS):
            least = ">= 0" if zero else "> 0"
            raise argparse.ArgumentTypeError(
                f"{name} must be a number of seconds {least} and at most {MAX_SECONDS:g} "
                f"(a day), got {text[:30]!r}"
            )
        return value

    read.__name__ = "seconds"
    return read


def ops_list(text: str) -> frozenset[str]:
    """--require OP,...: names of the protocol's ops."""
    from blank_traffic.reference.conformance import OPS

    names = frozenset(part.strip() for part in text.split(",") if part.strip())
    unknown = sorted(names - set(OPS))
    if unknown or not names:
        raise argparse.ArgumentTypeError(
            f"--require takes ops separated by commas, one of {', '.join(OPS)}; "
            f"got {', '.join(unknown) or repr(text)}"
        )
    return names


USAGE = (
    "blank-traffic conformance [--vectors DIR] [--only FLAG] [--timeout S] "
    "[--startup-timeout S] [--max-restarts N] [--max-timeouts N] [--max-failures N] "
    "[--require OP,... | --require-all] [--report FILE] [--verbose] -- COMMAND [ARGS...]"
)


def register_conformance(parser: argparse.ArgumentParser) -> None:
    """``conformance [options] -- COMMAND [ARGS...]`` (``USAGE``, docs/CONFORMANCE.md)."""
    parser.description = (
        "Run another implementation as a subprocess speaking the JSON-lines protocol of "
        "docs/CONFORMANCE.md and check it against the vectors; failures are printed as they "
        "come, with their input and a replay line.  Exit status 1 on any failure, when no "
        "request passed, or when the adapter was given up; 2 on bad arguments."
    )
    parser.add_argument(
        "--vectors", default=None, help="folder of the vectors (default: the installed ones)"
    )
    parser.add_argument("--only", default=None, metavar="FLAG", help="run only tests with FLAG")
    parser.add_argument(
        "--timeout",
        type=seconds("--timeout"),
        default=10.0,
        help="seconds to wait for each response before a restart (default 10)",
    )
    parser.add_argument(
        "--startup-timeout",
        type=seconds("--startup-timeout", zero=True),
        default=30.0,
        help="extra seconds fresh processes may take for their first answers, one allowance "
        "for the whole run, not renewed by a restart (default 30)",
    )
    parser.add_argument(
        "--max-restarts",
        type=count("--max-restarts", 0),
        default=20,
        help="give up after this many restarts in a row without a response (default 20)",
    )
    parser.add_argument(
        "--max-timeouts",
        type=count("--max-timeouts", 1),
        default=3,
        help="give up after this many timeouts in a row (default 3); a hanging adapter is "
        "given up within max-timeouts x (timeout + 1) + startup-timeout seconds",
    )
    parser.add_argument(
        "--max-failures",
        type=count("--max-failures", 1),
        default=None,
        metavar="N",
        help="stop after N failing tests",
    )
    need = parser.add_mutually_exclusive_group()
    need.add_argument(
        "--require",
        type=ops_list,
        default=frozenset(),
        metavar="OP,...",
        help="an unsupported answer to one of these ops fails its test (for a CI gate)",
    )
    need.add_argument(
        "--require-all", action="store_true", help="--require every op of the protocol"
    )
    parser.add_argument("--report", default=None, metavar="FILE", help="write a JSON report")
    parser.add_argument(
        "--verbose", action="store_true", help="print every tcId, not only failures"
    )
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- COMMAND [ARGS...]")
    parser.set_defaults(run=cmd_conformance)


class Progress:
    """Failures on stdout as they come; a progress line on stderr, only on a terminal."""

    def __init__(self, command: list[str]) -> None:
        self.command = command
        self.tty = sys.stderr.isatty()
        self.failed = 0
        self.shown = 0.0

    def __call__(self, result: Any, done: int, total: int) -> None:
        import time

        from blank_traffic.reference.conformance import FAIL, failure_lines

        if result.verdict == FAIL:
            self.failed += 1
            self.clear()
            print("\n".join(failure_lines(result, self.command)), flush=True)
        now = time.monotonic()
        if self.tty and (now - self.shown > 0.2 or done == total):
            self.shown = now
            sys.stderr.write(f"\r{done}/{total} tests, {self.failed} failing")
            sys.stderr.flush()

    def clear(self) -> None:
        if self.tty:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()


def cmd_conformance(args: argparse.Namespace) -> int:
    from blank_traffic.reference.conformance import (
        OPS,
        check,
        exit_status,
        give_up_bound,
        report_json,
        report_lines,
    )
    from blank_traffic.reference.vectors import load

    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        raise ModelError("conformance needs the adapter's command after --, e.g. -- ./blank_step")
    if args.report is not None:
        from blank_traffic.support.output import check_writable

        check_writable(args.report, "--report")
    vectors = load(args.vectors)
    require = frozenset(OPS) if args.require_all else args.require
    progress = Progress(command)
    run = check(
        command,
        vectors,
        args.only,
        args.timeout,
        args.max_restarts,
        args.startup_timeout,
        max_timeouts=args.max_timeouts,
        max_failures=args.max_failures,
        require=require,
        on_result=progress,
    )
    progress.clear()
    lines = report_lines(run.results, run.not_run, args.verbose, run)
    if run.stopped.startswith("gave up"):
        bound = give_up_bound(args.timeout, args.startup_timeout, args.max_timeouts)
        lines.append(
            f"(a hanging adapter is given up within {bound:g} s; this run took {run.seconds:.0f} s)"
        )
    for line in lines:
        print(line)
    sys.stdout.flush()
    if args.report is not None:
        from blank_traffic.support.output import write_json

        write_json(args.report, report_json(run.results, run.not_run, run))
    return exit_status(run)
