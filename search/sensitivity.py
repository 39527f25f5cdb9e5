"""Checks that can fail, by construction (issue 18, section 3): for an exhaustive result, how
many of the instances it examined are real tests of the claim, and whether the claim's
sensitivity variant is refuted in the same domain.

- ``nonvacuous``: the number of instances examined where ``Claim.nonvacuous`` holds (the
  hypothesis holds and the conclusion is not already implied by the way the instance was
  built).  A claim with 0 examined nothing: ``blank-traffic search --all --check-manifest``
  (``make verify``) fails on it.
- ``sensitivity``: the claim's ``Variant`` (its statement perturbed in a documented way) run
  by the exhaustive engine over the claim's own domain; its verdict must be
  "counterexample".  A variant that survives means the check could not tell the sentence
  from a wrong one (mutation testing for claims), and ``make verify`` fails.

A user's claim (``search --claim MODULE:NAME``) declares neither: every instance counts, and
its sensitivity is reported as absent (None), not as a failure.  Both are computed with the
spec (the claims' predicates), never with a fast path.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import replace
from fractions import Fraction
from typing import Any

from blank_traffic.paper.claims import Claim, Result

#: The verdict every sensitivity variant must meet.
KILLED = "counterexample"
#: The most instances a result may have for both to be computed: the spec evaluates every
#: one of them again (a few thousand per second), so a larger domain (the fast path's, say
#: Theorem 2.1 at 16 sites) would take the search's seconds to days.  A count, not a time.
ANNOTATE_MAX = 10**5


def listed(claim: Claim) -> bool:
    """Whether the claim's instances are listed (a construction or signed particles)."""
    return claim.domain.construction is not None or claim.domain.signed


def examined_sites(result: Result, sites: int) -> int:
    """The largest size the exhaustive engine searched: it stops after the first layer with
    a counterexample, whose size is the least counterexample's."""
    cx = result.counterexample
    return sites if cx is None else len(cx.config)


def count_nonvacuous(
    claim: Claim,
    result: Result,
    sites: int,
    a_s: tuple[Fraction, ...],
    v_s: tuple[Fraction, ...],
) -> int:
    """The instances of the result's domain where ``claim.nonvacuous`` holds (every instance
    when the claim declares none).  Raises RuntimeError when the instances counted here are
    not those the result examined (a bug)."""
    test = claim.nonvacuous
    if test is None:
        return result.instances
    if listed(claim):
        from .engines import listed_instances

        instances = listed_instances(claim, sites, a_s, v_s)[: result.instances]
        return sum(1 for inst in instances if test(inst))
    from . import enumerate as en
    from .exhaustive import Shard, Tally, spec_chunk

    def not_a_test(inst: Any) -> bool:
        return not test(inst)

    census = replace(claim, holds=not_a_test, batch=None, nonvacuous=None, variant=None)
    tally = Tally()
    # the layers the engine searched (search.exhaustive.search): sizes 1..S, each a up to
    # its own cap (Domain.fewer_sites) of the sites asked for
    for size in range(1, examined_sites(result, sites) + 1):
        for boundary in claim.domain.boundaries:
            for a in a_s:
                if size > claim.domain.sites_for(a, sites):
                    continue
                for v in v_s:
                    grid = en.make_grid(a, v, en.grid_q(a, v_s))
                    lay = en.layer(boundary, size, grid)
                    shard = Shard(census, boundary, size, grid, 0, lay.count, False)
                    tally = tally.merge(spec_chunk(shard))
    if tally.instances != result.instances:
        raise RuntimeError(
            f"claim {claim.id}: counted {tally.instances} instances for nonvacuous, the result "
            f"examined {result.instances} (a bug, please report it)"
        )
    return tally.failures


def run_variant(
    claim: Claim, sites: int, a_s: tuple[Fraction, ...], v_s: tuple[Fraction, ...]
) -> dict[str, Any] | None:
    """The claim's variant run by the exhaustive engine over the claim's domain of ``sites``
    sites: {"variant", "kind", "text", "verdict", "counterexample"} (None: no variant)."""
    variant = claim.variant
    if variant is None:
        return None
    from .describe import instance_json
    from .engines import run

    mutant = replace(claim, holds=variant.holds, batch=None, nonvacuous=None, variant=None)
    found = run(mutant, "exhaustive", max_sites=sites, a_values=a_s, v_values=v_s)
    return {
        "variant": variant.name,
        "kind": variant.kind,
        "text": variant.text,
        "verdict": found.verdict,
        "counterexample": instance_json(found.counterexample, mutant),
    }


def annotate(
    claim: Claim,
    result: Result,
    max_sites: int | None = None,
    a_values: Iterable[Fraction] | None = None,
    v_values: Iterable[Fraction] | None = None,
) -> Result:
    """``result`` (exhaustive, from ``engines.run`` with these arguments) with ``nonvacuous``
    and ``sensitivity`` filled in; other engines' results, and results out of time, as
    they are; a result of more than ``ANNOTATE_MAX`` instances with ``unannotated`` saying
    why neither was computed."""
    if result.engine != "exhaustive" or result.verdict == "unknown":
        return result
    if result.instances > ANNOTATE_MAX:
        return replace(
            result,
            unannotated=(
                f"not computed: {result.instances} instances, more than the {ANNOTATE_MAX} "
                "the spec evaluates again for them; ask for fewer sites to see both"
            ),
        )
    from .engines import parameters

    a_s, v_s = parameters(claim, a_values, v_values)
    sites = claim.domain.max_sites if max_sites is None else max_sites
    return replace(
        result,
        nonvacuous=count_nonvacuous(claim, result, sites, a_s, v_s),
        sensitivity=run_variant(claim, sites, a_s, v_s),
    )


def problems(
    claim_id: str, nonvacuous: int | None, sensitivity: dict[str, Any] | None
) -> list[str]:
    """Why an exhaustive entry of a registry claim fails ``make verify``: no real test among
    its instances, no sensitivity variant, or a variant that survived."""
    out = []
    if nonvacuous is not None and nonvacuous == 0:
        out.append(
            f"{claim_id}: none of the instances examined is a real test of the claim "
            "(nonvacuous 0): enlarge its domain"
        )
    if sensitivity is None:
        out.append(f"{claim_id}: the claim has no sensitivity variant (paper/registry/)")
    elif sensitivity["verdict"] != KILLED:
        out.append(
            f"{claim_id}: its sensitivity variant {sensitivity['variant']!r} "
            f"({sensitivity['text']}) is not refuted ({sensitivity['verdict']}): the check "
            "cannot tell the sentence from a wrong one; enlarge its domain"
        )
    return out


def entry_problems(entries: Sequence[dict[str, Any]]) -> list[str]:
    """``problems`` of every exhaustive manifest entry of a registry claim."""
    from .registry import BY_ID

    out: list[str] = []
    for e in entries:
        if e["engine"] == "exhaustive" and e["claim"] in BY_ID:
            out += problems(e["claim"], e.get("nonvacuous"), e.get("sensitivity"))
    return out
