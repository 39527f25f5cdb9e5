"""Regenerate docs/TRACEABILITY.md, one row per label of the paper, from the code
(blank_traffic.reference.trace reads paper/labels.json, the docstrings, tests/, the
manifest, the vectors and docs/ERRATA.md of the checkout).

  .venv/bin/python tools/traceability.py [--out FILE] [--labels-from TEX]

With ``--labels-from`` the paper's LaTeX source (blank-2005-hysteresis.tex, arXiv:math/0408240)
first rewrites paper/labels.json, the labels the table is made of.

tests/fast/test_reference_trace.py fails when the checked-in file differs from what this writes.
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
    parser.add_argument(
        "--labels-from",
        metavar="TEX",
        help="first rewrite paper/labels.json from the paper's LaTeX source",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from blank_traffic.reference.trace import labels_document, render
    from blank_traffic.spec import ModelError
    from blank_traffic.support.output import check_writable, write_text

    check_writable(args.out, "--out")
    if args.labels_from is not None:
        try:
            tex = Path(args.labels_from).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise ModelError(f"--labels-from {args.labels_from}: cannot read it ({exc})") from None
        labels = ROOT / "paper" / "labels.json"
        write_text(labels, json.dumps(labels_document(tex), indent=1) + "\n")
        print(labels)
    write_text(args.out, render())
    print(args.out)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the script on ``argv`` (default: the command line); the exit status."""
    return run_script("tools/traceability.py", __doc__ or "", register, argv)


if __name__ == "__main__":
    raise SystemExit(main())
