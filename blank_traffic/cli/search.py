"""Hunt a counterexample to a claim of the paper, or to your own conjecture.

Examples:
  blank-traffic search --list
  blank-traffic search thm-2.1 --max-sites 5 --a 1/2,1/3
  blank-traffic search fd --engine random --budget 30 --json search-fd.json
  blank-traffic search --claim my_module:my_claim --max-sites 6

A claim is decided by an engine: exhaustive (every admissible instance up to --max-sites
sites, velocities on the grid of multiples of 1/q, q the denominator of a), random
(Hypothesis, seeded, shrunk) or symbolic (the z3/sympy checks of blank-traffic prove).
The verdict is printed with the minimal counterexample in the paper's notation and the
command that replays it; a search that finds nothing says in which domain.  Exit status:
0 no counterexample, 1 counterexample (or refuted), 2 bad input (an empty domain too),
3 unknown (out of time), 4 your claim failed (it raised, or returned something that is not a
bool: its traceback, then one line with the instance and the command that replays it).
"""

from __future__ import annotations

import argparse
import math
import sys
import textwrap
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from blank_traffic.cli.experiments import count
from blank_traffic.search.describe import (
    describe_instance,
    instance_json,
    reading_of,
    replay_command,
)
from blank_traffic.spec import ModelError, positive
from blank_traffic.spec.limits import COMMAND_MAX_SITE_STEPS

if TYPE_CHECKING:
    from blank_traffic.paper.claims import Claim, Result

WIDTH = 100


def parse_values(text: str | None, option: str) -> tuple[Fraction, ...] | None:
    """A comma-separated list of positive rationals, e.g. "1/2,1/3"."""
    if text is None:
        return None
    parts = [p.strip() for p in text.split(",")]
    if not all(parts):
        raise ModelError(f"{option}: give positive rationals separated by commas, e.g. 1/2,1/3")
    out = []
    for p in parts:
        try:
            out.append(positive(p, option))
        except ModelError as err:
            raise ModelError(f"{option}: {err}") from None
    return tuple(out)


def check_budget(value: float | None, option: str = "--budget") -> float | None:
    """A positive, finite number of seconds (inf, nan and 1e309 are refused)."""
    if value is None:
        return None
    if not math.isfinite(value) or value <= 0:
        raise ModelError(f"{option} must be a positive finite number of seconds, got {value}")
    return value


def user_claim(spec_text: str, max_sites: int | None) -> Claim:
    """``module:name``: the user's claim, loaded and guarded (``search.user.load``)."""
    from blank_traffic.search.user import load

    return load(spec_text, max_sites)


def find_claim(args: argparse.Namespace) -> Claim:
    from blank_traffic.search.registry import BY_ID

    if args.claim_ref is not None:
        return user_claim(args.claim_ref, args.max_sites)
    if args.claim is None:
        raise ModelError(
            "search needs a CLAIM (see blank-traffic search --list) or --claim MODULE:NAME"
        )
    if args.claim not in BY_ID:
        raise ModelError(f"no claim named {args.claim}; blank-traffic search --list shows them all")
    return BY_ID[args.claim]


def result_json(result: Result, claim: Claim) -> dict[str, Any]:
    return {
        "claim": result.claim,
        "label": claim.label,
        "engine": result.engine,
        "verdict": result.verdict,
        "domain": result.domain,
        "instances": result.instances,
        "seconds": result.seconds,
        "counterexample": instance_json(result.counterexample, claim),
        **(
            {
                "nonvacuous": result.nonvacuous,
                "sensitivity": result.sensitivity,
                **({"unannotated": result.unannotated} if result.unannotated else {}),
            }
            if result.engine == "exhaustive"
            else {}
        ),
    }


def report(result: Result, claim: Claim) -> list[str]:
    """The lines printed for one result."""
    wrap = textwrap.TextWrapper(width=WIDTH, subsequent_indent="    ")
    lines = [f"claim    {claim.id}: {claim.label}", f"engine   {result.engine}"]
    lines += wrap.wrap(f"domain   {result.domain}")
    noun = "solver queries" if result.engine == "symbolic" else "instances"
    if result.verdict == "no-counterexample":
        verdict = f"no counterexample in this domain ({result.instances} {noun})"
    else:
        verdict = result.verdict
    lines.append(f"verdict  {verdict}")
    lines.append(f"{noun} {result.instances}, {result.seconds:.2f} s")
    if result.counterexample is not None:
        lines.append(f"counterexample  {describe_instance(result.counterexample)}")
        lines.append(f"replay   {replay_command(result.counterexample, reading_of(claim))}")
    if result.nonvacuous is not None:
        lines.append(f"nonvacuous  {result.nonvacuous} of the instances are real tests")
    if result.unannotated is not None:
        lines += wrap.wrap(f"nonvacuous and sensitivity  {result.unannotated}")
    elif result.engine == "exhaustive" and result.verdict != "unknown":
        s = result.sensitivity
        shown = (
            "absent (the claim declares no variant)"
            if s is None
            else (
                f"{s['variant']} ({s['text']}): {s['verdict']}"
                + (f" at {s['counterexample']['config']}" if s["counterexample"] else "")
            )
        )
        lines += wrap.wrap(f"sensitivity  {shown}")
    return lines


EXIT = {"counterexample": 1, "refuted": 1, "unknown": 3}


def list_lines() -> list[str]:
    """``search --list``: id, label, engines, the sentence."""
    from blank_traffic.search.registry import CLAIMS

    out = []
    wrap = textwrap.TextWrapper(width=WIDTH, initial_indent="    ", subsequent_indent="    ")
    for c in CLAIMS:
        out.append(f"{c.id}  [{', '.join(c.engines)}]")
        out += wrap.wrap(c.label)
        out += wrap.wrap(f'"{c.sentence}"')
    return out


def cmd_search(args: argparse.Namespace) -> int:
    from blank_traffic.support.output import check_writable, provenance, write_json

    if args.list:
        for line in list_lines():
            print(line)
        return 0
    if args.all:
        from blank_traffic.search.manifest import run_tier

        if args.json is not None:
            check_writable(args.json, "--json")
        return run_tier(
            args.tier, check=args.check_manifest, json_path=args.json, scheduler=args.scheduler
        )
    budget = check_budget(args.budget)
    a_values = parse_values(args.a, "--a")
    v_values = parse_values(args.v, "--v")
    if args.max_sites is not None and args.max_sites < 1:
        raise ModelError(f"--max-sites must be at least 1, got {args.max_sites}")
    if args.json is not None:
        check_writable(args.json, "--json")
    if args.scheduler is not None:
        from blank_traffic.support.sweep import check_scheduler

        check_scheduler(args.scheduler)
    claim = find_claim(args)
    from blank_traffic.search.engines import run
    from blank_traffic.search.user import CLAIM_FAILED, ClaimFailure

    engine = args.engine or claim.engines[0]
    check_engine_options(args, engine)
    try:
        result = run(
            claim,
            engine,
            max_sites=args.max_sites,
            a_values=a_values,
            v_values=v_values,
            budget=budget,
            scheduler=args.scheduler,
            seed=args.seed,
            max_work=args.max_work,
            **({} if args.examples is None else {"examples": args.examples}),
        )
    except ClaimFailure as failure:
        sys.stderr.writelines(failure.lines)
        inst = failure.instance
        print(
            f"blank-traffic: error: claim {failure.claim_id} {failure.reason}, on "
            f"{describe_instance(inst)}; replay: {replay_command(inst, reading_of(claim))}",
            file=sys.stderr,
        )
        return CLAIM_FAILED
    if result.verdict == "no-counterexample" and result.instances == 0:
        raise ModelError(
            f"claim {claim.id}: its domain holds no instance ({result.domain}); a search of "
            "nothing proves nothing: widen --max-sites, --a, --v or the claim's Domain"
        )
    from blank_traffic.search.sensitivity import annotate  # nonvacuous and sensitivity (issue 18)

    result = annotate(claim, result, args.max_sites, a_values, v_values)
    for line in report(result, claim):
        print(line)
    if args.json is not None:
        write_json(args.json, {"provenance": provenance(), "result": result_json(result, claim)})
    return EXIT.get(result.verdict, 0)


def check_engine_options(args: argparse.Namespace, engine: str) -> None:
    """Options that the chosen engine would ignore are refused, not dropped."""
    ignored = []
    if engine != "random" and args.examples is not None:
        ignored.append("--examples")
    if engine != "random" and args.seed != DEFAULT_SEED:
        ignored.append("--seed")
    if engine != "exhaustive" and args.scheduler is not None:
        ignored.append("--scheduler")
    if args.check_manifest:
        ignored.append("--check-manifest (it needs --all)")
    if ignored:
        raise ModelError(
            f"--engine {engine} does not use {', '.join(ignored)}; drop it or choose the "
            "engine that does"
        )


DEFAULT_SEED = 20050411


def register(parser: argparse.ArgumentParser) -> None:
    """Fill the ``search`` sub-command's parser."""
    parser.description = __doc__
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.add_argument("claim", nargs="?", metavar="CLAIM", help="a claim id (see --list)")
    parser.add_argument(
        "--list", action="store_true", help="list every claim: id, engines, label, sentence"
    )
    parser.add_argument(
        "--claim",
        dest="claim_ref",
        metavar="MODULE:NAME",
        help="your own claim: a function of one Instance returning a bool, or a Claim",
    )
    parser.add_argument(
        "--engine",
        choices=["exhaustive", "random", "symbolic"],
        help="engine (default: the claim's first)",
    )
    parser.add_argument(
        "--max-sites", type=count("--max-sites"), metavar="N", help="largest configuration searched"
    )
    parser.add_argument("--a", metavar="LIST", help="accelerations searched, e.g. 1/2,1/3")
    parser.add_argument("--v", metavar="LIST", help="maximal velocities searched, e.g. 1,2")
    parser.add_argument(
        "--budget", type=float, metavar="SECONDS", help="time limit; out of time is 'unknown'"
    )
    parser.add_argument("--json", metavar="FILE", help="write the result with provenance as JSON")
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run exhaustive shards on a Dask cluster, e.g. tcp://host:8786",
    )
    parser.add_argument(
        "--seed", type=count("--seed", 0), default=DEFAULT_SEED, help="seed of the random engine"
    )
    from blank_traffic.cli import add_max_work

    add_max_work(
        parser,
        "each instance of L sites counted as L (L + ceil(v/a)), a prefix walked by shared "
        "suffixes as L + ceil(v/a)",
        default=COMMAND_MAX_SITE_STEPS,
    )
    parser.add_argument(
        "--examples",
        type=count("--examples"),
        metavar="N",
        help="examples of the random engine (default 300)",
    )
    parser.add_argument(
        "--all", action="store_true", help="run every claim with every search engine (see --tier)"
    )
    parser.add_argument(
        "--tier", choices=["quick", "full"], default="quick", help="bounds of --all"
    )
    parser.add_argument(
        "--check-manifest",
        action="store_true",
        help="with --all: fail when a result differs from proofs/manifest.json",
    )
    parser.set_defaults(run=cmd_search)
