"""The subcommands ``fd``, ``hysteresis`` and ``atlas``: parse, validate, run, write.

Only the standard library and blank_traffic.spec are imported at module level; the
engine, matplotlib and Dask are imported when a command needs them.
"""

from __future__ import annotations

import argparse
from typing import Any

from blank_traffic.experiments.work import atlas_work
from blank_traffic.spec import ModelError
from blank_traffic.spec.limits import COMMAND_MAX_SITE_STEPS, refuse_work, ring_site_steps


def add_outputs(parser: argparse.ArgumentParser, name: str) -> None:
    parser.add_argument(
        "--png", metavar="FILE", help="write the picture as PNG (FILE ends in .png)"
    )
    parser.add_argument(
        "--svg", metavar="FILE", help="write the picture as SVG (FILE ends in .svg)"
    )
    parser.add_argument(
        "--json",
        metavar="FILE",
        help="write the exact data as JSON ('-' or /dev/stdout: to stdout, the summary to "
        "stderr); with --from, a copy of the file read, once it is checked",
    )
    parser.add_argument(
        "--from",
        dest="source",
        metavar="FILE",
        help=f"redraw from a JSON file of 'blank-traffic {name} --json' without rerunning "
        "(checked against its schema first; no run parameters beside it)",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the sweep on the Dask cluster at ADDRESS, tcp://HOST:PORT (e.g. "
        "tcp://127.0.0.1:8786)",
    )


def check_outputs(args: argparse.Namespace, name: str) -> None:
    """Every output before any work (docs/DESIGN.md, Outputs): writable, pictures named
    with their suffix and drawable (matplotlib installed), no two on one path; the
    scheduler's address well formed."""
    from blank_traffic.support.output import check_outputs as check_files

    outputs = [("--json", args.json), ("--png", args.png), ("--svg", args.svg)]
    if args.source is not None:
        outputs.insert(0, ("--from", args.source))  # never overwrite the file being read
    check_files(outputs, {"--png": ["png"], "--svg": ["svg"]})
    if args.png is not None or args.svg is not None:
        from blank_traffic.support.extras import require

        require("matplotlib", f"{name} {'--png' if args.png else '--svg'}")
    if args.scheduler is not None:
        from blank_traffic.support.sweep import check_scheduler

        check_scheduler(args.scheduler)


def resolve(args: argparse.Namespace, defaults: dict[str, Any]) -> None:
    """The run parameters: refused beside --from (they would be ignored), else each given
    value or its default."""
    given = [k for k in defaults if getattr(args, k) is not None]
    if args.source is not None:
        extra = given + [k for k in ("scheduler",) if getattr(args, k) is not None]
        if extra:
            options = ", ".join("--" + k.replace("_", "-") for k in extra)
            raise ModelError(
                f"--from {args.source} redraws a saved run; {options} would be ignored: "
                "drop them, or drop --from to run again"
            )
        return
    for key, value in defaults.items():
        if getattr(args, key) is None:
            setattr(args, key, value)


def write_outputs(args: argparse.Namespace, data: dict[str, Any], draw: Any) -> None:
    """The JSON (with --from: the checked copy), then the pictures."""
    from blank_traffic.support.output import write_json

    if args.json is not None:
        write_json(args.json, data)
    for path in (args.png, args.svg):
        if path is not None:
            draw(data, path)


def count(name: str, least: int = 1) -> Any:
    """An argparse type: a whole number >= ``least`` read by the one integer parser of the
    command line (``blank_traffic.cli.whole``: ASCII digits, no sign, underscore or
    Unicode digit, or a power of ten like 1e12), the message naming ``name``."""

    def read(text: str) -> int:
        from blank_traffic.cli import whole

        value: int = whole(name, least)(text)
        return value

    read.__name__ = "whole"
    return read


def add_work_limit(parser: argparse.ArgumentParser) -> None:
    from blank_traffic.cli import add_max_work

    add_max_work(
        parser,
        "each ring of L sites counted as L (L + ceil(v/a)), its way to the periodic regime",
        default=None,
    )


#: Defaults of the run parameters of each command (None on the parser, so that a value
#: given beside --from is seen and refused).
FD_DEFAULTS: dict[str, Any] = {
    "a": "1/2",
    "v": "1",
    "length": 1000,
    "densities": None,  # the grid DEFAULT_DENSITIES, the densities L can hold
    "starts": "free,jammed,random,perturbed",
    "seeds": 1,
    "seed": 0,
    "max_work": COMMAND_MAX_SITE_STEPS,
}
DEFAULT_DENSITIES = "0.02:0.98:0.02"


def default_densities(length: int) -> list[Any]:
    """The grid 0.02:0.98:0.02 without the densities a ring of ``length`` sites cannot
    hold (rounding to no particle or to a full ring): chosen to fit L, as the user gave
    none."""
    from blank_traffic.experiments.common import parse_densities, ring_count

    fit = []
    for rho in parse_densities(DEFAULT_DENSITIES):
        try:
            ring_count(rho, length)
        except ModelError:
            continue
        fit.append(rho)
    if not fit:
        raise ModelError(
            f"--length {length} holds no density of the default grid {DEFAULT_DENSITIES}; "
            "use --length 2 or more"
        )
    return fit


def cmd_fd(args: argparse.Namespace) -> int:
    from blank_traffic.experiments.common import load, parameters, parse_densities, ring_count
    from blank_traffic.experiments.fd import (
        RANDOM_FAMILIES,
        check_starts,
        fundamental_diagram_experiment,
    )
    from blank_traffic.support import plot

    resolve(args, FD_DEFAULTS)
    check_outputs(args, "fd")
    if args.source is not None:
        data = load(args.source, "fd")
    else:
        a, v = parameters(args.a, args.v)
        if args.densities is None:
            densities = default_densities(args.length)
        else:
            densities = parse_densities(args.densities)
        starts = check_starts(args.starts, v)
        rings = len(densities) * sum(args.seeds if s in RANDOM_FAMILIES else 1 for s in starts)
        refuse_work(rings * ring_site_steps(args.length, a, v), f"fd: {rings} rings", args.max_work)
        for rho in densities:
            ring_count(rho, args.length)
        data = fundamental_diagram_experiment(
            a,
            v,
            args.length,
            densities,
            starts,
            args.seeds,
            args.seed,
            args.scheduler,
            max_work=args.max_work,
        )
    write_outputs(args, data, plot.fd_figure)
    summarize_fd(data)
    return 0


def summarize_fd(data: dict[str, Any]) -> None:
    """One line for the diagram, one per random family and density in (gamma_1, gamma_2)."""
    from fractions import Fraction

    p = data["parameters"]
    points = data["points"]
    off = sum(1 for x in points if not x["on_fd"])
    print(
        f"fd: a = {p['a']}, v = {p['v']}, L = {p['length']}: {len(points)} exact points, "
        f"{off} off (e:00); gamma_1 = {data['gamma1']}, gamma_2 = {data['gamma2']}"
    )
    g1, g2 = Fraction(data["gamma1"]), Fraction(data["gamma2"])
    for row in data["random_starts"]:
        if not g1 < Fraction(row["density"]) < g2:
            continue
        print(
            f"  {row['family']:17} rho = {row['density']:>8}: upper branch {row['upper']}/"
            f"{row['rings']}, 95% [{row['wilson95'][0]}, {row['wilson95'][1]}]"
        )


def register_fd(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "The fundamental diagram by experiment (Fig. 3): for each density and start family "
        "the exact time-average velocity V of a ring (cycle detection), beside (e:00)."
    )
    parser.add_argument("--a", help="acceleration a, e.g. 1/2 (default 1/2)")
    parser.add_argument("--v", help="maximal velocity v (default 1)")
    parser.add_argument("--length", type=count("--length"), help="ring length L (default 1000)")
    parser.add_argument(
        "--densities",
        help="start:stop:step or a comma list, each in (0, 1); rho stands for the ring "
        "with round(rho L) particles (default 0.02:0.98:0.02, the densities L can hold)",
    )
    parser.add_argument(
        "--starts",
        help="comma list of free, jammed, random, random-velocities, perturbed "
        "(default free,jammed,random,perturbed)",
    )
    parser.add_argument(
        "--seeds", type=count("--seeds"), help="rings per density of each random start (default 1)"
    )
    parser.add_argument(
        "--seed", type=count("--seed", 0), help="first seed of the random starts (default 0)"
    )
    add_work_limit(parser)
    add_outputs(parser, "fd")
    parser.set_defaults(run=cmd_fd)


HYSTERESIS_DEFAULTS: dict[str, Any] = {
    "a": "1/2",
    "v": "1",
    "length": 1000,
    "protocol": "gentle",
    "seed": 0,
    "seeds": 1,
    "max_work": COMMAND_MAX_SITE_STEPS,
}


def cmd_hysteresis(args: argparse.Namespace) -> int:
    from blank_traffic.experiments.common import load, parameters
    from blank_traffic.experiments.hysteresis import check_protocol, hysteresis_experiment
    from blank_traffic.support import plot

    resolve(args, HYSTERESIS_DEFAULTS)
    check_outputs(args, "hysteresis")
    if args.source is not None:
        data = load(args.source, "hysteresis")
    else:
        a, v = parameters(args.a, args.v)
        protocol = check_protocol(args.protocol)
        if args.length < 3:
            raise ModelError(f"--length must be at least 3 for a loop, got {args.length}")
        loops = args.seeds if protocol == "random" else 1
        rings = loops * (2 * args.length - 3)  # up to L - 1 particles and back to one
        need = rings * ring_site_steps(args.length, a, v)
        refuse_work(
            need, f"hysteresis: {loops} loops of {2 * args.length - 3} rings", args.max_work
        )
        seeds = [args.seed + k for k in range(loops)]
        data = hysteresis_experiment(
            a, v, args.length, protocol, seeds, args.scheduler, max_work=args.max_work
        )
    write_outputs(args, data, plot.loop_figure)
    p = data["parameters"]
    for lp in data["loops"]:
        print(
            f"hysteresis: a = {p['a']}, L = {p['length']}, {p['protocol']}"
            + (f" seed {lp['seed']}" if lp["seed"] is not None else "")
            + f": leaves the upper branch at rho = {lp['leave_up']} going up, returns at "
            f"rho = {lp['return_down']} coming down (gamma_1 = {data['gamma1']}, "
            f"gamma_2 = {data['gamma2']})"
        )
    return 0


def register_hysteresis(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "The hysteresis loop: an adiabatic density sweep on one ring, one particle added "
        "at a time up to rho = 1 - 1/L, then removed back to one particle; after each "
        "change the ring runs to its periodic regime and the exact V is recorded. "
        "gentle: add in the middle of the longest run of holes (ties: the smallest first "
        "site) with the velocity min{v, room} the map A would give, cap the particle "
        "behind as A would; remove the leader of the longest jam (ties: the smallest first "
        "site), else the particle at the smallest site. maximal: add in the longest run "
        "of holes leaving the particle behind exactly [v] holes (the upper branch as far "
        "as single insertions can follow it, L/(v + 1)), remove as gentle. "
        "random: add at a uniformly random "
        "hole with velocity 0 (capping the particle behind), remove a uniformly random "
        "particle."
    )
    parser.add_argument("--a", help="acceleration a (default 1/2)")
    parser.add_argument("--v", help="maximal velocity v (default 1)")
    parser.add_argument("--length", type=count("--length"), help="ring length L (default 1000)")
    parser.add_argument("--protocol", help="gentle, maximal or random (default gentle)")
    parser.add_argument(
        "--seed", type=count("--seed", 0), help="seed of the random protocol (default 0)"
    )
    parser.add_argument(
        "--seeds",
        type=count("--seeds"),
        help="random protocol: loops with seeds SEED, SEED + 1, ... (default 1)",
    )
    add_work_limit(parser)
    add_outputs(parser, "hysteresis")
    parser.set_defaults(run=cmd_hysteresis)


ATLAS_DEFAULTS: dict[str, Any] = {
    "a": "1/2",
    "v": "2",
    "max_length": 10,
    "max_work": COMMAND_MAX_SITE_STEPS,
}


def cmd_atlas(args: argparse.Namespace) -> int:
    from blank_traffic.experiments.atlas import atlas_experiment, check_atlas
    from blank_traffic.experiments.common import load, parameters
    from blank_traffic.support import plot

    resolve(args, ATLAS_DEFAULTS)
    check_outputs(args, "atlas")
    if args.source is not None:
        data = load(args.source, "atlas")
    else:
        a, v = parameters(args.a, args.v)
        if args.max_length <= 62:  # base^max_length is cheap here: the hard limits first
            check_atlas(a, v, args.max_length)
        need = atlas_work(a, v, args.max_length, args.max_work)
        refuse_work(need, f"atlas up to {args.max_length} sites", args.max_work, at_least=True)
        check_atlas(a, v, args.max_length)
        data = atlas_experiment(a, v, args.max_length, args.scheduler, max_work=args.max_work)
    write_outputs(args, data, plot.atlas_figure)
    p = data["parameters"]
    extra = data["beyond_fd"]
    print(
        f"atlas: a = {p['a']}, v = {p['v']}, rings up to {p['max_length']} sites: "
        f"{data['rings']} rings (one per rotation), {len(extra)} values of V beyond (e:00)"
        + (f", {data['rings_per_second']:.3g} rings/s" if "rings_per_second" in data else "")
    )
    return 0


def register_atlas(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "v > 1: every admissible ring of at most --max-length sites (velocities on the "
        "grid of multiples of 1/q within [0, v], q the denominator of a; one ring per "
        "rotation class), every distinct time-average velocity per density, and for each "
        "value (e:00) does not give the smallest ring that produces it."
    )
    parser.add_argument("--a", help="acceleration a (default 1/2)")
    parser.add_argument("--v", help="maximal velocity v (default 2)")
    parser.add_argument(
        "--max-length",
        type=count("--max-length"),
        help="largest ring length (default 10)",
    )
    add_work_limit(parser)
    add_outputs(parser, "atlas")
    parser.set_defaults(run=cmd_atlas)
