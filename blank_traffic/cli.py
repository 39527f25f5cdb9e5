"""The command line: ``blank-traffic simulate ...``.  Model errors become one line on
stderr and exit status 2, never a traceback."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from blank_traffic.extras import require
from blank_traffic.output import set_command
from blank_traffic.proofs.cli import register as register_prove
from blank_traffic.search.cli import register as register_search
from blank_traffic.spec import HOLE, ModelError, orbit, parse, render


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"blank-traffic: error: {message}\n")


def space_time_diagram(config: str, a: str, v: str, steps: int, boundary: str) -> list[str]:
    """One line per time step in the paper's notation (as in Fig. 2); on the line every
    row is padded with holes to the widest one, and all rows share one separator."""
    states = orbit(parse(config, a), a, v, steps, boundary)
    width = max(len(s) for s in states)
    rows = [render(s + (HOLE,) * (width - len(s)), a, " ") for s in states]
    if all(len(token) == 1 for row in rows for token in row.split()):
        return [row.replace(" ", "") for row in rows]
    return rows


def cmd_simulate(args: argparse.Namespace) -> int:
    if args.random is not None:
        require("numpy", "simulate --random")
        from blank_traffic.impl.cli import simulate_random

        return simulate_random(args)
    if args.config is None or not args.config.strip():
        raise ModelError(
            "simulate needs a non-empty CONFIG, e.g. blank-traffic simulate 01..1. --a 1/2"
        )
    for row in space_time_diagram(args.config, args.a, args.v, args.steps, args.boundary):
        print(row)
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="blank-traffic", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = sub.add_parser("simulate", help="print the space-time diagram of a configuration")
    sim.add_argument("config", nargs="?", help="configuration in the paper's notation, e.g. 01..1.")
    sim.add_argument("--a", required=True, help="acceleration, e.g. 1/2")
    sim.add_argument("--v", default="1", help="maximal velocity (default 1)")
    sim.add_argument("--steps", type=int, default=10, help="number of steps (default 10)")
    sim.add_argument("--boundary", choices=["ring", "line"], default="ring")
    sim.add_argument(
        "--random",
        nargs=2,
        type=int,
        metavar=("N", "L"),
        help="run N random particles on L sites with the fast engine; print a summary",
    )
    sim.add_argument("--seed", type=int, default=0, help="random seed for --random")
    sim.set_defaults(run=cmd_simulate)
    for name, register in EXTENSIONS:
        register(sub.add_parser(name, help=f"{name} (see --help)"))
    return parser


#: Further sub-commands: (name, function that fills its parser and sets ``run``).
EXTENSIONS: list[tuple[str, Callable[[argparse.ArgumentParser], None]]] = [
    ("prove", register_prove),
    ("search", register_search),
]


def main(argv: Sequence[str] | None = None) -> int:
    arguments = list(sys.argv[1:] if argv is None else argv)
    set_command(arguments)
    args = build_parser().parse_args(arguments)
    try:
        return int(args.run(args))
    except ModelError as err:
        print(f"blank-traffic: error: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
