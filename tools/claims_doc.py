"""Regenerate docs/CLAIMS.md from the claims registry and proofs/manifest.json
(blank_traffic.search.docs).

  .venv/bin/python tools/claims_doc.py [--out FILE]

tests/fast/test_search_manifest.py fails when the checked-in file differs from what this writes.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from checkout import ROOT, run_script


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--out",
        default=str(ROOT / "docs" / "CLAIMS.md"),
        metavar="FILE",
        help="file to write (default: the checkout's docs/CLAIMS.md)",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from blank_traffic.search.docs import write_claims
    from blank_traffic.support.output import check_writable

    check_writable(args.out, "--out")
    write_claims(args.out)
    print(args.out)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the script on ``argv`` (default: the command line); the exit status."""
    return run_script("tools/claims_doc.py", __doc__ or "", register, argv)


if __name__ == "__main__":
    raise SystemExit(main())
