"""Tables for docs/HYSTERESIS.md from the JSON files of the commands (the subcommand
``blank-traffic report``, with the command line's error handling: a bad input is one line
and exit status 2; ``python -m blank_traffic.experiments.report`` runs the same).

``blank-traffic report loops FILE...``: one row per hysteresis file (a, L, protocol, the
leave/return densities; for several seeds their mean and range).
``blank-traffic report starts FILE...``: the random-start fractions of fd files, one row per
(a, L, family, density) inside (gamma_1, gamma_2).
``blank-traffic report starts-figure OUT.png FILE...``: their picture.
Every file is checked against its schema before use (``experiments/schema.py``).
"""

from __future__ import annotations

import argparse
import sys
from fractions import Fraction
from statistics import mean, pstdev
from typing import Any

from blank_traffic.spec import ModelError

from .common import load


def _summary(values: list[str | None]) -> str:
    known = [Fraction(v) for v in values if v is not None]
    missing = len(values) - len(known)
    if not known:
        return "never"
    if len(known) == 1 and not missing:
        return f"{known[0]} = {float(known[0]):.4f}"
    floats = [float(v) for v in known]
    text = f"{mean(floats):.4f} +- {pstdev(floats):.4f} [{min(known)}, {max(known)}]"
    return text + (f", {missing} never" if missing else "")


def loops(paths: list[str]) -> list[str]:
    rows = [
        "| a | L | protocol | loops | gamma_1 | gamma_2 | leaves going up | returns coming down |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for path in paths:
        data: dict[str, Any] = load(path, "hysteresis", "report loops")
        p = data["parameters"]
        lps = data["loops"]
        rows.append(
            f"| {p['a']} | {p['length']} | {p['protocol']} | {len(lps)} | {data['gamma1']} | "
            f"{data['gamma2']} | {_summary([lp['leave_up'] for lp in lps])} | "
            f"{_summary([lp['return_down'] for lp in lps])} |"
        )
    return rows


def starts(paths: list[str]) -> list[str]:
    rows = [
        "| a | L | family | rho | upper / rings | fraction | 95% Wilson |",
        "|---|---|---|---|---|---|---|",
    ]
    for path in paths:
        data: dict[str, Any] = load(path, "fd", "report starts")
        p = data["parameters"]
        g1, g2 = Fraction(data["gamma1"]), Fraction(data["gamma2"])
        for r in data["random_starts"]:
            if g1 < Fraction(r["density"]) < g2:
                rows.append(
                    f"| {p['a']} | {p['length']} | {r['family']} | {r['density']} | "
                    f"{r['upper']}/{r['rings']} | {float(Fraction(r['fraction'])):.3f} | "
                    f"[{r['wilson95'][0]}, {r['wilson95'][1]}] |"
                )
    return rows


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


def main(argv: list[str] | None = None) -> int:
    """``python -m blank_traffic.experiments.report ...``: ``blank-traffic report ...``."""
    from blank_traffic.cli import main as cli_main

    return cli_main(["report", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    raise SystemExit(main())
