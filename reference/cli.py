"""``blank-traffic vectors generate|trace`` and ``blank-traffic conformance``."""

from __future__ import annotations

import argparse
import sys

from blank_traffic.experiments.cli import count
from blank_traffic.spec import ModelError


def register_vectors(parser: argparse.ArgumentParser) -> None:
    """``vectors generate [--out DIR]``, ``vectors trace [--out FILE]``."""
    parser.description = (
        "Conformance vectors generated from the spec, and the traceability table of the "
        "paper's labels."
    )
    sub = parser.add_subparsers(dest="vectors_command", required=True)
    gen = sub.add_parser("generate", help="write ring.json, line.json, signed.json, schema.json")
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

    from blank_traffic.output import check_writable

    from .vectors import write

    if not args.out.strip():  # Path("") is the current folder: say so rather than write there
        raise ModelError("--out is empty; give the folder to write into, e.g. --out vectors")
    check_writable(Path(args.out) / "ring.json", "--out")  # missing, unwritable, name too long
    for path in write(args.out):
        print(path)
    return 0


def cmd_trace(args: argparse.Namespace) -> int:
    from blank_traffic.output import check_writable, write_text

    from .trace import ROOT, render

    if not (ROOT / "docs" / "ERRATA.md").is_file():
        raise ModelError(
            "vectors trace reads the repository (docs/, tests/); run it in a checkout, "
            f"not from an installed package ({ROOT})"
        )
    check_writable(args.out, "--out")
    write_text(args.out, render())
    print(args.out)
    return 0


def register_conformance(parser: argparse.ArgumentParser) -> None:
    """``conformance [--vectors DIR] [--only FLAG] [--timeout S] -- COMMAND [ARGS...]``."""
    parser.description = (
        "Run another implementation as a subprocess speaking the JSON-lines protocol of "
        "docs/CONFORMANCE.md and check it against the vectors; exit status 1 on any failure."
    )
    parser.add_argument(
        "--vectors", default=None, help="folder of the vectors (default: the installed ones)"
    )
    parser.add_argument("--only", default=None, metavar="FLAG", help="run only tests with FLAG")
    parser.add_argument(
        "--timeout",
        type=float,
        default=10.0,
        help="seconds to wait for each response before a restart (default 10)",
    )
    parser.add_argument(
        "--startup-timeout",
        type=float,
        default=30.0,
        help="extra seconds a fresh process may take for its first answer (default 30)",
    )
    parser.add_argument(
        "--max-restarts",
        type=count("--max-restarts", 0),
        default=20,
        help="give up after this many restarts in a row without a response (default 20)",
    )
    parser.add_argument("--report", default=None, metavar="FILE", help="write a JSON report")
    parser.add_argument(
        "--verbose", action="store_true", help="print every tcId, not only failures"
    )
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- COMMAND [ARGS...]")
    parser.set_defaults(run=cmd_conformance)


def cmd_conformance(args: argparse.Namespace) -> int:
    from .conformance import FAIL, check, report_json, report_lines
    from .vectors import load

    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        raise ModelError("conformance needs the adapter's command after --, e.g. -- ./blank_step")
    if args.timeout <= 0:
        raise ModelError(f"--timeout must be positive, got {args.timeout}")
    if args.startup_timeout < 0:
        raise ModelError(f"--startup-timeout must be >= 0, got {args.startup_timeout}")
    if args.report is not None:
        from blank_traffic.output import check_writable

        check_writable(args.report, "--report")
    vectors = load(args.vectors)
    results, not_run = check(
        command, vectors, args.only, args.timeout, args.max_restarts, args.startup_timeout
    )
    for line in report_lines(results, not_run, args.verbose):
        print(line)
    sys.stdout.flush()
    if args.report is not None:
        from blank_traffic.output import write_json

        write_json(args.report, report_json(results, not_run))
    return 1 if not_run or any(r.verdict == FAIL for r in results) else 0
