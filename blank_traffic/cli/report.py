"""``blank-traffic report TABLE FILE...``: the tables and the picture of
``blank_traffic.experiments.report`` with the command line's error handling (a bad input is
one line and exit status 2)."""

from __future__ import annotations

import argparse

from blank_traffic.experiments.common import load
from blank_traffic.experiments.report import loops, starts
from blank_traffic.spec import ModelError


def cmd_report(args: argparse.Namespace) -> int:
    """``blank-traffic report TABLE FILE...``."""
    from blank_traffic.support.output import check_outputs

    if args.table == "starts-figure":
        if not args.files:
            raise ModelError(
                "report starts-figure OUT.png FILE...: give the fd JSON files to draw after "
                "the picture's name"
            )
        check_outputs(
            [*(("FILE", path) for path in args.files), ("OUT", args.out)],
            {"OUT": ["png", "svg"]},
        )
        from blank_traffic.support.extras import require

        require("matplotlib", "report starts-figure")
        from blank_traffic.support import plot

        plot.random_starts_figure(
            [load(path, "fd", "report starts-figure") for path in args.files], args.out
        )
        return 0
    files = [args.out, *args.files]  # for loops and starts the first FILE is no output
    print("\n".join((loops if args.table == "loops" else starts)(files)))
    return 0


def register_report(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "Tables and a picture for docs/HYSTERESIS.md from the JSON files of fd and "
        "hysteresis: 'loops FILE...' one row per hysteresis file (the leave/return "
        "densities); 'starts FILE...' the random-start fractions of fd files inside "
        "(gamma_1, gamma_2); 'starts-figure OUT.png FILE...' their picture."
    )
    parser.epilog = (
        "examples:\n  blank-traffic report loops h1.json h2.json\n"
        "  blank-traffic report starts-figure starts.png fd1.json fd2.json"
    )
    parser.add_argument(
        "table",
        choices=["loops", "starts", "starts-figure"],
        help="which table: loops, starts or starts-figure (see above)",
    )
    parser.add_argument(
        "out", metavar="FILE", help="the first JSON file (starts-figure: the picture OUT)"
    )
    parser.add_argument("files", nargs="*", default=[], metavar="FILE", help="more JSON files")
    parser.set_defaults(run=cmd_report)
