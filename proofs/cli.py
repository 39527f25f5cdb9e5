"""``blank-traffic prove [ID ...] [--json FILE] [--timeout SECONDS] [--check-manifest]``:
run the formal checks, print one table (id, label, verdict, bound, seconds), write the
JSON report, and compare verdicts and bounds with proofs/manifest.json."""

from __future__ import annotations

import argparse
import json
import sys
import time
from importlib import resources
from typing import TYPE_CHECKING, Any

from blank_traffic.spec import ModelError

if TYPE_CHECKING:
    from .verdicts import Check

Record = dict[str, Any]


def run_check(check: Check, timeout: float) -> Record:
    """One check's record; a counterexample is replayed by the spec before it is reported."""
    from .replay import REPLAYS, replay
    from .verdicts import REFUTED, Budget

    start = time.monotonic()
    budget = Budget(timeout)
    outcome = check.run(budget)
    seconds = round(time.monotonic() - start, 2)
    if outcome.verdict == REFUTED:
        if outcome.counterexample is None or check.id not in REPLAYS:
            raise AssertionError(f"{check.id}: refuted without a counterexample the spec replays")
        if not replay(check.id, outcome.counterexample):
            raise AssertionError(
                f"{check.id}: the spec does not confirm the counterexample "
                f"{outcome.counterexample}; the encoding disagrees with the spec"
            )
    return {
        "id": check.id,
        "label": check.label,
        "verdict": outcome.verdict,
        "bound": check.bound,
        "seconds": seconds,
        "queries": budget.queries,
        "counterexample": outcome.counterexample,
    }


def load_manifest() -> dict[str, Record]:
    text = resources.files("blank_traffic.proofs").joinpath("manifest.json").read_text()
    return {entry["id"]: entry for entry in json.loads(text)["checks"]}


def manifest_mismatches(records: list[Record], manifest: dict[str, Record], complete: bool):
    """Lines naming every verdict or bound that differs from the manifest."""
    problems = []
    for record in records:
        expected = manifest.get(record["id"])
        if expected is None:
            problems.append(f"{record['id']}: not in proofs/manifest.json")
            continue
        for key in ("verdict", "bound"):
            if record[key] != expected[key]:
                problems.append(
                    f"{record['id']}: {key} is {record[key]!r}, the manifest says {expected[key]!r}"
                )
    if complete:
        ran = {r["id"] for r in records}
        problems += [f"{i}: in the manifest but no such check" for i in manifest if i not in ran]
    return problems


def table(records: list[Record]) -> list[str]:
    head = ("id", "label", "verdict", "bound", "seconds")
    rows = [head] + [
        (r["id"], r["label"], r["verdict"], r["bound"], f"{r['seconds']:.2f}") for r in records
    ]
    widths = [max(len(row[c]) for row in rows) for c in range(4)]
    out = []
    for row in rows:
        cells = [row[c].ljust(widths[c]) for c in range(4)] + [row[4].rjust(7)]
        out.append("  ".join(cells).rstrip())
    return out


def selected(ids: list[str]) -> list[Check]:
    from .checks import BY_ID, CHECKS  # z3 and sympy load only when checks run

    unknown = [i for i in ids if i not in BY_ID]
    if unknown:
        raise ModelError(f"no check named {', '.join(unknown)}; the checks are: {', '.join(BY_ID)}")
    return [BY_ID[i] for i in ids] if ids else list(CHECKS)


def cmd_prove(args: argparse.Namespace) -> int:
    if args.timeout <= 0:
        raise ModelError(f"--timeout must be positive, got {args.timeout}")
    checks = selected(args.ids)
    records = []
    for check in checks:
        records.append(run_check(check, args.timeout))
        print(f"  {check.id}: {records[-1]['verdict']}", file=sys.stderr, flush=True)
    for line in table(records):
        print(line)
    print(f"total {sum(r['seconds'] for r in records):.2f} s")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(records, handle, indent=2)
            handle.write("\n")
    if args.check_manifest:
        problems = manifest_mismatches(records, load_manifest(), complete=not args.ids)
        if problems:
            for line in problems:
                print(f"blank-traffic prove: manifest mismatch: {line}", file=sys.stderr)
            print(
                "blank-traffic prove: a verdict or bound changed; if that is intended, "
                "update proofs/manifest.json with it",
                file=sys.stderr,
            )
            return 1
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    """Fill the ``prove`` sub-command's parser."""
    parser.description = __doc__
    parser.add_argument("ids", nargs="*", metavar="ID", help="checks to run (default: all)")
    parser.add_argument("--json", metavar="FILE", help="write the report as JSON to FILE")
    parser.add_argument(
        "--timeout",
        type=float,
        default=300.0,
        metavar="SECONDS",
        help="time budget of each check; a check out of time is 'unknown' (default 300)",
    )
    parser.add_argument(
        "--check-manifest",
        action="store_true",
        help="fail when a verdict or bound differs from proofs/manifest.json",
    )
    parser.set_defaults(run=cmd_prove)
