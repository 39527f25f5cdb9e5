"""Regenerate docs/TRACEABILITY.md, one row per label of the paper, from the code
(blank_traffic.reference.trace reads reference/labels.json, the docstrings, tests/, the
manifest, the vectors and docs/ERRATA.md of the checkout).

  .venv/bin/python tools/traceability.py [--out FILE]

tests/test_reference_trace.py fails when the checked-in file differs from what this writes.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from checkout import ROOT, run_script


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--out",
        default=str(ROOT / "docs" / "TRACEABILITY.md"),
        metavar="FILE",
        help="file to write (default: the checkout's docs/TRACEABILITY.md)",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from blank_traffic.reference.trace import render
    from blank_traffic.support.output import check_writable, write_text

    check_writable(args.out, "--out")
    write_text(args.out, render())
    print(args.out)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the script on ``argv`` (default: the command line); the exit status."""
    return run_script("tools/traceability.py", __doc__ or "", register, argv)


if __name__ == "__main__":
    raise SystemExit(main())
