"""Regenerate the conformance vectors vectors/ring.json, vectors/line.json and
vectors/signed.json from the spec (blank_traffic.reference.vectors; vectors/schema.json is
kept by hand).

  .venv/bin/python tools/vectors.py [--out DIR]

Deterministic.  The tcIds already published are kept: those of DIR's files when it has
them all, else those of the checkout's.  tests/slow/test_reference_vectors.py fails when the
checked-in files differ from what this writes.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from checkout import ROOT, run_script


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--out",
        default=str(ROOT / "vectors"),
        metavar="DIR",
        help="folder to write into, which must exist (default: the checkout's vectors/)",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from blank_traffic.reference.vectors import write
    from blank_traffic.spec import ModelError
    from blank_traffic.support.output import check_writable

    if not args.out.strip():  # Path("") is the current folder: say so rather than write there
        raise ModelError("--out is empty; give the folder to write into, e.g. --out vectors")
    check_writable(Path(args.out) / "ring.json", "--out")  # missing, unwritable, name too long
    for path in write(args.out):
        print(path)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the script on ``argv`` (default: the command line); the exit status."""
    return run_script("tools/vectors.py", __doc__ or "", register, argv)


if __name__ == "__main__":
    raise SystemExit(main())
