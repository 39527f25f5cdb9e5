"""The one manifest (proofs/manifest.json, schema proofs/manifest.schema.json): for every
claim and engine the verdict, the bound as structured fields and, when refuted, the
counterexample.  Symbolic entries come from the proofs checks (``blank-traffic prove``);
exhaustive and random entries from the search's quick tier (``blank-traffic search --all``).
``python tools/manifest.py`` (in a checkout) writes it; ``make verify`` compares against it."""

from __future__ import annotations

import json
import sys
import time
from fractions import Fraction
from pathlib import Path
from typing import Any

from blank_traffic.paper.claims import Claim, Result

MANIFEST = Path(__file__).resolve().parent.parent / "proofs" / "manifest.json"
SCHEMA = MANIFEST.with_name("manifest.schema.json")

#: Random examples per claim in each tier.
EXAMPLES = {"quick": 25, "full": 400}
#: Extra sites of the full tier over a claim's default (quick) size.
FULL_EXTRA = 2

Entry = dict[str, Any]

#: Why the full tier's exhaustive entries carry no nonvacuous count and no sensitivity
#: verdict: both are properties of the quick domains, pinned in the manifest and checked by
#: ``make verify``; the spec would evaluate each of the full tier's larger domains again.
FULL_UNANNOTATED = (
    "not computed in the full tier: nonvacuous and sensitivity are checked on the quick "
    "tier's domains (proofs/manifest.json)"
)


def load(path: Path | None = None) -> dict[str, Any]:
    """The manifest as data (the installed package's copy by default)."""
    if path is None:
        from importlib import resources

        text = resources.files("blank_traffic.proofs").joinpath("manifest.json").read_text()
        return json.loads(text)
    return json.loads(path.read_text(encoding="utf-8"))


def entry_key(entry: Entry) -> tuple[str, str, str]:
    return (entry["claim"], entry["engine"], entry.get("check") or entry.get("tier") or "")


def tier_sites(claim: Claim, tier: str) -> int:
    return claim.domain.max_sites + (FULL_EXTRA if tier == "full" else 0)


def search_entry(
    claim: Claim, result: Result, tier: str, sites: int, examples: int | None
) -> Entry:
    """A manifest entry of an exhaustive or random run."""
    from .describe import instance_json

    avals, vvals = claim.domain.a_values, claim.domain.v_values
    bounds: dict[str, Any] = {
        "max_sites": sites,
        "a_values": [str(a) for a in avals],
        "v_values": [str(v) for v in vvals],
        "w_range": [min(_w(a) for a in avals), max(_w(a) for a in avals)],
        "instances": result.instances,
    }
    if examples is not None:
        bounds["examples"] = examples
        bounds["seed"] = _seed()
    elif claim.id == "signed-nonnegative:figure":
        from .signed import max_steps_to_nonnegative

        bounds["max_steps_to_nonnegative"] = {
            f"{a} {v}": max_steps_to_nonnegative(a, v, sites, "figure")[0]
            for a in avals
            for v in vvals
        }
    return {
        "claim": claim.id,
        "label": claim.label,
        "engine": result.engine,
        "check": None,
        "tier": tier,
        "verdict": result.verdict,
        "domain": result.domain,
        "bound": f"<= {sites} sites",
        "bounds": bounds,
        "counterexample": instance_json(result.counterexample, claim),
        **(
            {"nonvacuous": result.nonvacuous, "sensitivity": result.sensitivity}
            if result.engine == "exhaustive"
            else {}
        ),
    }


def _w(a: Fraction) -> int:
    from blank_traffic.spec import w

    return w(0, a)


def _seed() -> int:
    from .engines import RANDOM_SEED

    return RANDOM_SEED


def symbolic_entry(claim_id: str, record: dict[str, Any]) -> Entry:
    """A manifest entry of one proofs check (its record from proofs.run.run_check)."""
    from blank_traffic.proofs.checks import BY_ID

    check = BY_ID[record["id"]]
    bounds = dict(check.bounds)
    bounds["solver_queries"] = record.get("queries", 0)
    return {
        "claim": claim_id,
        "label": check.label,
        "engine": "symbolic",
        "check": check.id,
        "tier": None,
        "verdict": record["verdict"],
        "domain": check.domain,
        "bound": check.bound,
        "bounds": bounds,
        "counterexample": record["counterexample"],
    }


def claim_of_check() -> dict[str, str]:
    from .registry import CLAIMS

    return {ident: c.id for c in CLAIMS for ident in c.symbolic}


def run_search_tier(tier: str, scheduler: str | None = None, log: Any = None) -> list[Entry]:
    """Every claim with every search engine it has, at the tier's bounds."""
    from .engines import run
    from .registry import CLAIMS
    from .sensitivity import annotate

    out = []
    for claim in CLAIMS:
        for engine in ("exhaustive", "random"):
            if engine not in claim.engines:
                continue
            sites = tier_sites(claim, tier)
            examples = EXAMPLES[tier] if engine == "random" else None
            options: dict[str, Any] = {"max_sites": sites}
            if engine == "random":
                options["examples"] = examples
            else:
                options["scheduler"] = scheduler
            result = run(claim, engine, **options)
            if tier == "quick":
                result = annotate(claim, result, sites)  # exhaustive: nonvacuous, sensitivity
            if log is not None:
                print(
                    f"  {claim.id} {engine}: {result.verdict} ({result.instances}, "
                    f"{result.seconds:.1f} s)",
                    file=log,
                    flush=True,
                )
            entry = search_entry(claim, result, tier, sites, examples)
            if tier == "full" and engine == "exhaustive":
                entry["unannotated"] = FULL_UNANNOTATED
            out.append(entry)
    return out


def run_symbolic(timeout: float, ids: list[str] | None = None, log: Any = None) -> list[Entry]:
    from blank_traffic.proofs.checks import CHECKS
    from blank_traffic.proofs.run import run_check

    owner = claim_of_check()
    out = []
    for check in CHECKS:
        if ids and check.id not in ids:
            continue
        record = run_check(check, timeout)
        if log is not None:
            print(f"  {check.id}: {record['verdict']}", file=log, flush=True)
        out.append(symbolic_entry(owner[check.id], record))
    return out


COMPARED = ("verdict", "bound", "bounds", "counterexample", "nonvacuous", "sensitivity")


def mismatches(entries: list[Entry], manifest: dict[str, Any], complete: bool) -> list[str]:
    """Lines naming every verdict, bound, instance count or counterexample that differs from
    the manifest (and, when ``complete``, every manifest entry not run)."""
    recorded = {entry_key(e): e for e in manifest["entries"]}
    problems = []
    for entry in entries:
        key = entry_key(entry)
        name = ":".join(k for k in key if k)
        expected = recorded.get(key)
        if expected is None:
            problems.append(f"{name}: not in proofs/manifest.json")
            continue
        for field in COMPARED:
            got, want = entry.get(field), expected.get(field)
            if field == "counterexample" and entry["engine"] == "symbolic":
                continue  # z3 may pick another model; its replay is what counts
            if field == "bounds" and entry["engine"] == "symbolic":
                got = {k: v for k, v in (got or {}).items() if k != "solver_queries"}
                want = {k: v for k, v in (want or {}).items() if k != "solver_queries"}
            if got != want:
                problems.append(
                    f"{name}: {field} is {json.dumps(got)}, the manifest says {json.dumps(want)}"
                )
    if complete:
        ran = {entry_key(e) for e in entries}
        engines = {e["engine"] for e in entries}
        problems += [
            f"{':'.join(k for k in key if k)}: in the manifest but not run"
            for key, e in recorded.items()
            if key not in ran
            and e["engine"] in engines
            and (e.get("tier") in (None, entries[0].get("tier")))
        ]
    return problems


def write(entries: list[Entry], path: Path = MANIFEST) -> None:
    from blank_traffic.support.output import write_json

    data = {
        "comment": (
            "Expected verdict and bound of every claim and engine: symbolic entries from "
            "`blank-traffic prove`, exhaustive and random entries from the quick tier of "
            "`blank-traffic search --all`. Written by `python tools/manifest.py`; "
            "make verify fails when a verdict, bound, instance count or counterexample changes."
        ),
        "schema": "manifest.schema.json",
        "entries": entries,
    }
    write_json(path, data)


def validate(data: dict[str, Any]) -> None:
    """Raise jsonschema.ValidationError when ``data`` does not follow the schema."""
    import jsonschema

    jsonschema.validate(data, json.loads(SCHEMA.read_text(encoding="utf-8")))


def run_tier(tier: str, check: bool, json_path: str | None, scheduler: str | None) -> int:
    """``search --all``: run the tier, print one line per entry, compare when asked."""
    from blank_traffic.support.output import provenance, write_json

    start = time.monotonic()
    entries = run_search_tier(tier, scheduler, log=sys.stderr)
    for e in entries:
        cx = e["counterexample"]
        shown = "" if cx is None else f"  {cx['config']} (a = {cx['a']}, v = {cx['v']})"
        line = f"{e['claim']:30} {e['engine']:10} {e['verdict']:18} {e['bounds']['instances']:8}"
        print((line + shown)[:100])
    print(f"total {time.monotonic() - start:.1f} s")
    if json_path:
        write_json(json_path, {"provenance": provenance(), "entries": entries})
    if check:
        if tier != "quick":
            print("blank-traffic search: the manifest records the quick tier only", file=sys.stderr)
            return 2
        from .sensitivity import entry_problems

        vacuous = entry_problems(entries)  # issue 18: checks that can fail
        for line in vacuous:
            print(f"blank-traffic search: {line}", file=sys.stderr)
        problems = mismatches(entries, load(), complete=True)
        for line in problems:
            print(f"blank-traffic search: manifest mismatch: {line}", file=sys.stderr)
        if vacuous:
            return 1
        if problems:
            print(
                "blank-traffic search: a result changed; if intended, rewrite the manifest "
                "with python tools/manifest.py in a checkout",
                file=sys.stderr,
            )
            return 1
    return 0
