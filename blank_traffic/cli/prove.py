"""Run the formal checks (z3, sympy) of the paper's claims and compare with the manifest.

The checks are the symbolic engine of blank-traffic search; their expected verdicts and
bounds are recorded in proofs/manifest.json.

Examples:
  blank-traffic prove --list
  blank-traffic prove adm-preservation thm-2.1
  blank-traffic prove --quiet --json proofs-report.json
  blank-traffic prove --check-certificate proofs/certificates/ba-weight-corrected-a1_2.json

Each check is proved (for all inputs: by locality, symbolically, or for every window
length by a complete automaton), verified-bounded (within the bound
shown), refuted (a counterexample the spec confirms, printed under the table with the
command that replays it) or unknown (out of time).  The exit status is 0 when every verdict
and bound is the manifest's, 1 when one differs, 2 on bad input.  The every-length checks
(ids ending in :grid-a=A, docs/PROOFS.md) write certificates to proofs/certificates/;
--check-certificate re-verifies one (exit 0 when it proves its claim, 1 when rejected).
"""

from __future__ import annotations

import argparse
import math
import sys
import textwrap
import time
from typing import TYPE_CHECKING

from blank_traffic.spec import ModelError

if TYPE_CHECKING:
    from blank_traffic.proofs.verdicts import Check

from blank_traffic.proofs.run import TIMEOUT, Record, run_check

WIDTH = 100


def check_certificate(path: str) -> int:
    """``prove --check-certificate PATH``: re-verify a certificate (proofs/certificate.py);
    0 when it proves its claim, 1 when it is rejected, 2 when it cannot be read."""
    from blank_traffic.proofs.certificate import CertificateError, check

    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as err:
        raise ModelError(
            f"--check-certificate {path}: cannot read it ({err}); name a certificate file "
            "such as proofs/certificates/ba-weight-corrected-a1_2.json"
        ) from None
    start = time.monotonic()
    try:
        summary = check(text)
    except CertificateError as err:
        print(f"blank-traffic prove: --check-certificate {path}: rejected: {err}", file=sys.stderr)
        return 1
    print(
        f"{path}: proves {summary['claim']} at a = {summary['a']} for every window length "
        f"({summary['states']} states, {summary['transitions']} transitions, "
        f"{time.monotonic() - start:.2f} s)"
    )
    return 0


def load_manifest() -> dict[str, Record]:
    """The symbolic entries of proofs/manifest.json by check id."""
    from blank_traffic.search.manifest import load

    return {e["check"]: e for e in load()["entries"] if e["engine"] == "symbolic"}


def manifest_mismatches(
    records: list[Record], manifest: dict[str, Record], complete: bool
) -> list[str]:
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


def widths(records: list[Record]) -> tuple[int, int, int, int]:
    """Column widths (id, verdict, label, bound) that keep a row within 100 columns."""
    ids = max([2, *(len(r["id"]) for r in records)])
    verdict = max([len("verdict"), *(len(r["verdict"]) for r in records)])
    rest = WIDTH - ids - verdict - 7 - 2 * 4
    label = max(12, rest // 2)
    return ids, verdict, label, max(12, rest - label)


def record_rows(record: Record, cols: tuple[int, int, int, int]) -> list[str]:
    """One check's rows: id, verdict and seconds on the first, label and bound wrapped."""
    ids, verdict, label_w, bound_w = cols
    labels = textwrap.wrap(record["label"], label_w) or [""]
    bounds = textwrap.wrap(record["bound"], bound_w) or [""]
    out = []
    for n in range(max(len(labels), len(bounds))):
        first = n == 0
        cells = [
            (record["id"] if first else "").ljust(ids),
            (record["verdict"] if first else "").ljust(verdict),
            (labels[n] if n < len(labels) else "").ljust(label_w),
            (bounds[n] if n < len(bounds) else "").ljust(bound_w),
            f"{record['seconds']:7.2f}" if first else "",
        ]
        out.append("  ".join(cells).rstrip())
    return out


def counterexample_lines(record: Record) -> list[str]:
    """Under a refuted check: its counterexample in the paper's notation and the command
    that replays it."""
    from blank_traffic.search.describe import describe_instance, replay_command
    from blank_traffic.search.engines import as_instance

    cx = record["counterexample"]
    if cx is None:
        return []
    inst = as_instance(cx)
    reading = record["id"].rsplit(":", 1)[-1] if inst.particles is not None else None
    extra = f", segment [{cx['segment'][0]}, {cx['segment'][1]}]" if "segment" in cx else ""
    extra += f", t <= {cx['steps']}" if "steps" in cx else ""
    return [
        f"    counterexample: {describe_instance(inst)}{extra}",
        f"    replay: {replay_command(inst, reading)}",
    ]


def table(records: list[Record]) -> list[str]:
    """The table, at most 100 columns, with each refuted check's counterexample under it."""
    cols = widths(records)
    ids, verdict, label_w, bound_w = cols
    head = "  ".join(
        [
            "id".ljust(ids),
            "verdict".ljust(verdict),
            "label".ljust(label_w),
            "bound".ljust(bound_w),
            "seconds",
        ]
    )
    out = [head]
    for r in records:
        out += record_rows(r, cols)
        out += counterexample_lines(r)
    return out


def selected(ids: list[str]) -> list[Check]:
    """The checks named (check ids, or claim ids standing for all their checks)."""
    from blank_traffic.search.registry import BY_ID as CLAIMS
    from blank_traffic.support.extras import require

    require("z3", "blank-traffic prove")
    require("sympy", "blank-traffic prove")
    from blank_traffic.proofs.checks import BY_ID, CHECKS  # z3 and sympy load only when checks run

    chosen: list[Check] = []
    unknown = []
    for i in ids:
        if i in BY_ID:
            chosen.append(BY_ID[i])
        elif i in CLAIMS and CLAIMS[i].symbolic:
            chosen += [BY_ID[c] for c in CLAIMS[i].symbolic]
        else:
            unknown.append(i)
    if unknown:
        raise ModelError(
            f"no check named {', '.join(unknown)}; blank-traffic prove --list shows the checks: "
            f"{', '.join(BY_ID)}"
        )
    return chosen if ids else list(CHECKS)


def check_timeout(value: float) -> float:
    """A positive finite number of seconds (inf, nan and 1e309 are refused)."""
    if not math.isfinite(value) or value <= 0:
        raise ModelError(f"--timeout must be a positive finite number of seconds, got {value}")
    return value


def list_lines() -> list[str]:
    """``prove --list``: each check's id, its claim and label."""
    from blank_traffic.search.manifest import claim_of_check

    owner = claim_of_check()
    listed, note = check_labels()
    width = max(len(ident) for ident, _ in listed)
    out = []
    for ident, label in listed:
        text = f"{label} (claim {owner.get(ident, '-')})"
        lines = textwrap.wrap(text, WIDTH - width - 2) or [""]
        out.append(f"{ident.ljust(width)}  {lines[0]}")
        out += [" " * (width + 2) + line for line in lines[1:]]
    return out + ([note] if note else [])


def check_labels() -> tuple[list[tuple[str, str]], str]:
    """Each check's (id, label): from the registry, or, where its solvers (the ``[proofs]``
    extra) are not installed, from the checks' records in proofs/manifest.json, saying so."""
    from importlib.util import find_spec

    if all(find_spec(name) is not None for name in ("z3", "sympy")):
        from blank_traffic.proofs.checks import CHECKS

        return [(c.id, c.label) for c in CHECKS], ""
    from blank_traffic.search.manifest import load

    entries = [e for e in load()["entries"] if e["engine"] == "symbolic"]
    note = (
        "(the checks as recorded in proofs/manifest.json; running them needs z3 and sympy: "
        "pip install 'blank-traffic[proofs]')"
    )
    return [(e["check"], e["label"]) for e in entries], note


def refuse_ignored(args: argparse.Namespace) -> None:
    """Options that would be silently ignored beside others, refused in one line (issue
    17, item 8)."""
    others = [("ids", args.ids), ("--json", args.json), ("--quiet", args.quiet)]
    extra = [option for option, value in others if value]
    if args.list and extra:
        raise ModelError(f"--list ignores {', '.join(extra)}; drop them, or drop --list")


def cmd_prove(args: argparse.Namespace) -> int:
    from blank_traffic.support.output import check_writable, provenance, write_json

    timeout = check_timeout(args.timeout)
    refuse_ignored(args)
    if args.json is not None:
        check_writable(args.json, "--json")
    if args.check_certificate is not None:
        return check_certificate(args.check_certificate)
    if args.list:
        for line in list_lines():
            print(line)
        return 0
    checks = selected(args.ids)
    records = []
    for check in checks:
        records.append(run_check(check, timeout))
        if not args.quiet:
            print(f"  {check.id}: {records[-1]['verdict']}", file=sys.stderr, flush=True)
    problems = manifest_mismatches(records, load_manifest(), complete=not args.ids)
    failing = {p.split(":", 1)[0] for p in problems} if args.quiet else None
    shown = [
        r for r in records if failing is None or r["id"] in failing or r["verdict"] == "unknown"
    ]
    if shown or not args.quiet:
        for line in table(shown):
            print(line)
    if not args.quiet:
        print(f"total {sum(r['seconds'] for r in records):.2f} s")
    if args.json is not None:
        write_json(args.json, {"provenance": provenance(), "checks": records})
    for line in problems:
        print(f"blank-traffic prove: manifest mismatch: {line}", file=sys.stderr)
    if problems:
        print(
            "blank-traffic prove: a verdict or bound changed; if that is intended, rewrite "
            "the manifest with python tools/manifest.py in a checkout",
            file=sys.stderr,
        )
        return 1
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    """Fill the ``prove`` sub-command's parser."""
    parser.description = __doc__
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.add_argument(
        "ids", nargs="*", metavar="ID", help="checks (or claims) to run (default: all; see --list)"
    )
    parser.add_argument("--list", action="store_true", help="list the checks with their labels")
    parser.add_argument("--json", metavar="FILE", help="write the report with provenance as JSON")
    parser.add_argument(
        "--timeout",
        type=float,
        default=TIMEOUT,
        metavar="SECONDS",
        help=f"time budget of each check; a check out of time is 'unknown' (default {TIMEOUT:g})",
    )
    parser.add_argument("--quiet", action="store_true", help="print only checks that fail")
    parser.add_argument(
        "--check-manifest",
        action="store_true",
        help="kept for scripts: the comparison with proofs/manifest.json always runs",
    )
    parser.add_argument(
        "--check-certificate",
        metavar="PATH",
        help="re-verify the certificate of an every-length proof (docs/PROOFS.md) and exit",
    )
    parser.set_defaults(run=cmd_prove)
