"""Rewrite proofs/manifest.json, the expected verdict and bound of every claim and engine:
run every formal check (the symbolic entries, as blank-traffic prove does) and the quick
tier of the search (the exhaustive and random entries, as blank-traffic search --all does).

  .venv/bin/python tools/manifest.py [--timeout SECONDS | --search-only]

Long: it runs every check (thm-2.1-corrected alone takes minutes; make manifest gives each
check the budget of make proofs).  A check out of time is refused (raise --timeout), not
written.  --search-only keeps the checks as recorded and reruns only the search.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from checkout import run_script


def register(parser: argparse.ArgumentParser) -> None:
    from blank_traffic.proofs.run import TIMEOUT

    from blank_traffic.cli.reference import seconds

    parser.add_argument(
        "--timeout",
        type=seconds("--timeout"),
        default=None,
        metavar="SECONDS",
        help=f"time budget of each check (default {TIMEOUT:g})",
    )
    parser.add_argument(
        "--search-only",
        action="store_true",
        help="keep the recorded checks, rerun only the search's quick tier",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import sys

    from blank_traffic.proofs.run import TIMEOUT
    from blank_traffic.search import manifest
    from blank_traffic.spec import ModelError

    if args.search_only and args.timeout is not None:
        raise ModelError("--search-only runs no check, so it ignores --timeout; drop one")
    if args.search_only:
        entries = [e for e in manifest.load()["entries"] if e["engine"] == "symbolic"]
    else:
        entries = manifest.run_symbolic(args.timeout or TIMEOUT, log=sys.stderr)
    unknown = [e["check"] for e in entries if e["verdict"] == "unknown"]
    if unknown:
        raise ModelError(f"{', '.join(unknown)} ran out of time; raise --timeout")
    entries += manifest.run_search_tier("quick", log=sys.stderr)
    manifest.validate({"comment": "", "schema": "manifest.schema.json", "entries": entries})
    manifest.write(entries)
    print(f"wrote {manifest.MANIFEST} ({len(entries)} entries)")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the script on ``argv`` (default: the command line); the exit status."""
    return run_script("tools/manifest.py", __doc__ or "", register, argv)


if __name__ == "__main__":
    raise SystemExit(main())
