"""Tables for docs/HYSTERESIS.md from the JSON files of the commands (the subcommand
``blank-traffic report``, ``blank_traffic/cli/report.py``).

``blank-traffic report loops FILE...``: one row per hysteresis file (a, L, protocol, the
leave/return densities; for several seeds their mean and range).
``blank-traffic report starts FILE...``: the random-start fractions of fd files, one row per
(a, L, family, density) inside (gamma_1, gamma_2).
``blank-traffic report starts-figure OUT.png FILE...``: their picture.
Every file is checked against its schema before use (``experiments/schema.py``).
"""

from __future__ import annotations

from fractions import Fraction
from statistics import mean, pstdev
from typing import Any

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


if __name__ == "__main__":  # the module form of earlier releases: say where it went
    import sys

    print(
        "blank-traffic: error: python -m blank_traffic.experiments.report is now the "
        "subcommand: blank-traffic report " + " ".join(sys.argv[1:]),
        file=sys.stderr,
    )
    raise SystemExit(2)
