"""Deciding a claim with one engine (issue 8, section 2): ``run(claim, engine, ...)``.

- ``exhaustive``: every instance of the domain up to a size, on the batch engine
  (``search.exhaustive``); claims about one construction (``Domain.construction``) and signed
  claims (``search.signed``) are evaluated here on every listed instance, in the order fewest
  sites, fewest particles, lexicographic, stopping at the first (hence minimal) failure.
- ``random``: Hypothesis with the project's strategies (blank_traffic.strategies), seeded,
  shrinking to a minimal counterexample; reproducible for a given seed.
- ``symbolic``: the z3/sympy checks of proofs/checks.py that encode the claim.

Every counterexample is replayed through the claim's predicate (written with the spec) before
it is reported; a search out of time is ``unknown``; a search that finds nothing is
``no-counterexample`` in the domain it names, never ``proved``.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any

from blank_traffic.paper.claims import ENGINES, Claim, Instance, Result
from blank_traffic.spec import HOLE, Config, ModelError, is_admissible, jams, n_particles

from .user import OutOfTime, Seen, watchdog

NO_CX = "no-counterexample"
CX = "counterexample"

#: The random engine's defaults: examples per run and the seed.
RANDOM_EXAMPLES = 300
RANDOM_SEED = 20050411  # the paper's date, April 11, 2005


@dataclass
class Budget:
    """Seconds left for one search (None: no limit)."""

    seconds: float | None
    start: float = field(default_factory=time.monotonic)

    def expired(self) -> bool:
        return self.seconds is not None and time.monotonic() - self.start >= self.seconds


def instance_key(inst: Instance) -> tuple[Any, ...]:
    """The order of minimal counterexamples: fewest sites, fewest particles, lexicographic
    (a hole, -1, before every velocity), then a, v, boundary and jam."""
    if inst.particles is not None:
        span = inst.particles[-1][0] - inst.particles[0][0] + 1 if inst.particles else 0
        return (span, len(inst.particles), inst.particles, inst.a, inst.v, inst.boundary)
    count = n_particles(inst.config, 0, len(inst.config) - 1)
    return (len(inst.config), count, inst.config, inst.a, inst.v, inst.boundary, inst.jam or ())


def parameters(
    claim: Claim,
    a_values: Iterable[Fraction] | None,
    v_values: Iterable[Fraction] | None,
) -> tuple[tuple[Fraction, ...], tuple[Fraction, ...]]:
    """The a and v searched: the given ones (checked against the claim's hypotheses) or the
    domain's defaults."""
    from blank_traffic.spec import positive

    dom = claim.domain
    avals = tuple(dom.a_values if a_values is None else (positive(a, "--a") for a in a_values))
    vvals = tuple(dom.v_values if v_values is None else (positive(v, "--v") for v in v_values))
    if not avals or not vvals:
        raise ModelError(f"{claim.id}: give at least one value of --a and of --v, e.g. 1/2")
    for a in avals:
        if not dom.a_ok(a):
            raise ModelError(f"--a {a}: outside the hypotheses of {claim.id} ({claim.label})")
    for v in vvals:
        if not dom.v_ok(v):
            raise ModelError(f"--v {v}: outside the hypotheses of {claim.id} ({claim.label})")
    return avals, vvals


def describe(
    claim: Claim,
    engine: str,
    max_sites: int,
    avals: tuple[Fraction, ...],
    vvals: tuple[Fraction, ...],
) -> str:
    """The domain searched, as text."""
    dom = claim.domain
    a_text = ", ".join(str(a) for a in avals)
    v_text = ", ".join(str(v) for v in vvals)
    params = f"a in {{{a_text}}}, v in {{{v_text}}}"
    if dom.construction is not None:
        what = f"the construction's instances up to {max_sites} sites"
    elif dom.signed:
        what = f"signed configurations of <= {max_sites} particles within {2 * max_sites} sites"
    else:
        what = f"{' and '.join(dom.boundaries)} configurations of <= {max_sites} sites"
        if dom.jam_claim:
            what += ", every jam"
    if engine == "exhaustive":
        return f"every {what}, velocities k/q in [0, v] (q the denominator of a), {params}"
    return f"random {what} (blank_traffic.strategies), {params}"


def replayed(claim: Claim, inst: Instance) -> Instance:
    """``inst``, after the spec confirms it refutes the claim."""
    if claim.holds(inst):
        if claim.batch is None:
            raise ModelError(undecided(claim, inst))
        raise AssertionError(
            f"{claim.id}: the engine reported a counterexample the spec does not confirm: {inst}"
        )
    return inst


def undecided(claim: Claim, inst: Instance) -> str:
    """The refusal of a claim that failed on ``inst`` and holds on it when asked again."""
    from .describe import describe_instance

    return (
        f"claim {claim.id} failed on {describe_instance(inst)} during the search and holds on "
        "it when asked again: a claim must give the same answer for the same instance "
        "(no randomness, clock or state kept between calls)"
    )


# --- listed instances (constructions, signed configurations) ---------------------------------


def listed_instances(
    claim: Claim, max_sites: int, avals: tuple[Fraction, ...], vvals: tuple[Fraction, ...]
) -> list[Instance]:
    """Every instance of a construction or signed claim, sorted by ``instance_key``."""
    dom = claim.domain
    out: list[Instance] = []
    for a in avals:
        for v in vvals:
            if dom.construction is not None:
                out.extend(dom.construction(a, v, max_sites))
            elif dom.signed:
                from .signed import signed_configs

                out.extend(
                    Instance((), a, v, "line", None, p) for p in signed_configs(a, v, max_sites)
                )
    return sorted((i for i in out if dom.instance_ok(i)), key=instance_key)


def search_listed(
    claim: Claim,
    max_sites: int,
    avals: tuple[Fraction, ...],
    vvals: tuple[Fraction, ...],
    budget: Budget,
) -> Result:
    """Evaluate the listed instances in order; the first failure is the minimal one."""
    from blank_traffic.support.progress import Progress

    start = time.monotonic()
    instances = listed_instances(claim, max_sites, avals, vvals)
    domain = describe(claim, "exhaustive", max_sites, avals, vvals)
    count = 0
    with Progress(len(instances), f"search {claim.id}") as bar:
        for inst in instances:
            if budget.expired():
                return Result(
                    claim.id, "exhaustive", "unknown", domain, count, elapsed(start), None
                )
            count += 1
            bar.update()
            if not claim.holds(inst):
                return Result(
                    claim.id, "exhaustive", CX, domain, count, elapsed(start), replayed(claim, inst)
                )
    return Result(claim.id, "exhaustive", NO_CX, domain, count, elapsed(start), None)


def elapsed(start: float) -> float:
    return round(time.monotonic() - start, 3)


# --- exhaustive ------------------------------------------------------------------------------


def search_exhaustive(
    claim: Claim,
    max_sites: int,
    avals: tuple[Fraction, ...],
    vvals: tuple[Fraction, ...],
    budget: Budget,
    scheduler: str | None,
) -> Result:
    """The exhaustive engine: listed instances here, enumerated ones on the batch engine."""
    if claim.domain.construction is not None or claim.domain.signed:
        return search_listed(claim, max_sites, avals, vvals, budget)
    try:
        from . import exhaustive
    except ImportError as err:  # pragma: no cover - until the engine lands
        raise ModelError(f"the exhaustive engine is not available here ({err})") from None
    from blank_traffic.support.progress import Progress

    with Progress(max_sites, f"search {claim.id} (sites)") as bar:
        result = exhaustive.search(
            claim,
            max_sites,
            avals,
            vvals,
            scheduler=scheduler,
            budget=budget.seconds,
            on_layer=lambda sites, instances, failures: bar.update(),
        )
    if result.counterexample is not None:
        replayed(claim, result.counterexample)
    return result


# --- random ----------------------------------------------------------------------------------


def random_instances(
    claim: Claim, max_sites: int, avals: tuple[Fraction, ...], vvals: tuple[Fraction, ...]
) -> Any:
    """The Hypothesis strategy of the claim's instances."""
    from blank_traffic.support.strategies import admissible_configs
    from hypothesis import assume
    from hypothesis import strategies as st

    dom = claim.domain
    listed_by: dict[tuple[Fraction, Fraction], list[Instance]] = {}
    if dom.construction is not None or dom.signed:
        listed_by = {
            (a, v): listed_instances(claim, max_sites, (a,), (v,)) for a in avals for v in vvals
        }

    @st.composite
    def build(draw: st.DrawFn) -> Instance:
        a = draw(st.sampled_from(avals))
        v = draw(st.sampled_from(vvals))
        if dom.construction is not None or dom.signed:
            listed = listed_by[(a, v)]
            assume(bool(listed))
            return draw(st.sampled_from(listed))
        boundary = draw(st.sampled_from(dom.boundaries))
        x = draw(admissible_configs(a, v, boundary, 1, max_sites, a.denominator))
        jam = None
        if dom.jam_claim:
            found = jams(x, boundary)
            assume(bool(found))
            jam = draw(st.sampled_from(found))
        inst = Instance(x, a, v, boundary, jam)
        assume(dom.instance_ok(inst))
        return inst

    return build()


def search_random(
    claim: Claim,
    max_sites: int,
    avals: tuple[Fraction, ...],
    vvals: tuple[Fraction, ...],
    budget: Budget,
    examples: int = RANDOM_EXAMPLES,
    seed: int = RANDOM_SEED,
) -> Result:
    """Hypothesis ``find``: the first failing instance, then ``shrink``; seeded, no example
    database.

    Only Hypothesis's generate phase runs, and it stops at the first failure
    (``report_multiple_bugs=False``): its shrink phase ends at a wall-time deadline and, with
    several bugs reported, generation goes on for a time that depends on the clock, so the
    counts and counterexamples would depend on the machine's load.  Generation itself counts
    examples, and ``shrink`` is deterministic, so the result depends only on the seed.
    """
    import random as stdlib_random

    from hypothesis import HealthCheck, Phase, find, settings
    from hypothesis.errors import NoSuchExample, Unsatisfiable

    domain = (
        describe(claim, "random", max_sites, avals, vvals) + f", {examples} examples, seed {seed}"
    )
    count = 0

    def fails(inst: Instance) -> bool:
        nonlocal count
        if budget.expired():
            raise OutOfTime
        count += 1
        return not claim.holds(inst)

    options = settings(
        max_examples=examples,
        database=None,
        deadline=None,
        suppress_health_check=list(HealthCheck),
        phases=(Phase.generate,),
        report_multiple_bugs=False,
    )
    try:
        found = find(
            random_instances(claim, max_sites, avals, vvals),
            fails,
            settings=options,
            random=stdlib_random.Random(seed),
        )
    except NoSuchExample:
        return Result(claim.id, "random", NO_CX, domain, count, elapsed(budget.start), None)
    except OutOfTime:
        note = out_of_time(budget.seconds)
        return Result(
            claim.id, "random", "unknown", domain + note, count, elapsed(budget.start), None
        )
    except Unsatisfiable:
        return Result(claim.id, "random", "unknown", domain, count, elapsed(budget.start), None)
    smallest = shrink(claim, replayed(claim, found))
    return Result(
        claim.id, "random", CX, domain, count, elapsed(budget.start), replayed(claim, smallest)
    )


def smaller(inst: Instance) -> Iterator[Config]:
    """Configurations one edit away: a site removed, a particle made a hole, a velocity set
    to 0."""
    x = inst.config
    for i in range(len(x)):
        if len(x) > 1:
            yield x[:i] + x[i + 1 :]
        if x[i] >= 0:
            yield x[:i] + (HOLE,) + x[i + 1 :]
            if x[i] > 0:
                yield x[:i] + (Fraction(0),) + x[i + 1 :]


def shrink(claim: Claim, inst: Instance) -> Instance:
    """Hypothesis shrinks the draws, not the configuration; finish greedily: while some
    configuration one edit away (``smaller``) still fails, within the domain and with a jam
    where the claim needs one, move to the least of them (``instance_key``)."""
    if inst.particles is not None or claim.domain.construction is not None:
        return inst
    dom = claim.domain
    while True:
        failing = []
        for y in smaller(inst):
            if not is_admissible(y, inst.v, inst.boundary):
                continue
            for jam in jams(y, inst.boundary) if dom.jam_claim else [None]:
                cand = Instance(y, inst.a, inst.v, inst.boundary, jam)
                if dom.instance_ok(cand) and not claim.holds(cand):
                    failing.append(cand)
        if not failing:
            return inst
        inst = min(failing, key=instance_key)


# --- symbolic --------------------------------------------------------------------------------


def as_instance(cx: dict[str, Any]) -> Instance:
    """A proofs counterexample (proofs/replay.py) as an Instance."""
    from blank_traffic.spec import parse

    a, v = Fraction(cx["a"]), Fraction(cx["v"])
    jam = tuple(cx["jam"]) if "jam" in cx else None
    if isinstance(cx["config"], list):
        particles = tuple((int(i), Fraction(z)) for i, z in cx["config"])
        return Instance((), a, v, cx["boundary"], None, particles)
    return Instance(parse(cx["config"], a), a, v, cx["boundary"], jam)


def search_symbolic(claim: Claim, budget: Budget) -> tuple[Result, list[dict[str, Any]]]:
    """Run the claim's proofs checks; the combined verdict and one record per check."""
    from blank_traffic.proofs.checks import BY_ID
    from blank_traffic.proofs.run import run_check

    start = time.monotonic()
    records = []
    for ident in claim.symbolic:
        remaining = (
            300.0 if budget.seconds is None else budget.seconds - (time.monotonic() - budget.start)
        )
        records.append(run_check(BY_ID[ident], max(remaining, 0.001)))
    verdicts = [r["verdict"] for r in records]
    refuted = [r for r in records if r["verdict"] == "refuted"]
    if refuted:
        verdict = "refuted"
    elif "unknown" in verdicts:
        verdict = "unknown"
    elif all(v == "proved" for v in verdicts):
        verdict = "proved"
    else:
        verdict = "verified-bounded"
    cx = as_instance(refuted[0]["counterexample"]) if refuted else None
    domain = "; ".join(f"{r['id']}: {BY_ID[r['id']].domain} ({r['bound']})" for r in records)
    queries = sum(int(r.get("queries", 0)) for r in records)
    return Result(claim.id, "symbolic", verdict, domain, queries, elapsed(start), cx), records


# --- dispatch --------------------------------------------------------------------------------


def run(
    claim: Claim,
    engine: str,
    max_sites: int | None = None,
    a_values: Iterable[Fraction] | None = None,
    v_values: Iterable[Fraction] | None = None,
    budget: float | None = None,
    scheduler: str | None = None,
    examples: int = RANDOM_EXAMPLES,
    seed: int = RANDOM_SEED,
    max_work: int | None = None,
) -> Result:
    """Decide ``claim`` with ``engine`` within the domain (defaults: the claim's own).

    Refused before any work (ModelError): an engine the claim does not have, parameters
    outside its hypotheses, a budget that is not a positive finite number of seconds, a
    seed or example count that is not a whole number, and a search estimated at more than
    ``max_work`` site-steps (``search_work``; default ``spec.limits.COMMAND_MAX_SITE_STEPS``,
    the default of every command's --max-work).  The budget ends the search wherever it is,
    inside a claim too (``search.user.watchdog``): then ``unknown``."""
    if engine not in ENGINES:
        raise ModelError(f"--engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    if engine not in claim.engines:
        raise ModelError(
            f"--engine {engine}: {claim.id} has the engines {', '.join(claim.engines) or 'none'}"
        )
    avals, vvals = parameters(claim, a_values, v_values)
    sites = claim.domain.max_sites if max_sites is None else max_sites
    if isinstance(sites, bool) or not isinstance(sites, int) or sites < 1:
        raise ModelError(f"--max-sites must be a whole number >= 1, got {sites!r}")
    check_options(budget, examples, seed)
    if engine != "symbolic":
        check_search_work(claim, engine, sites, avals, vvals, examples, max_work, scheduler)
    limit = Budget(budget)
    Seen.reset()
    try:
        with watchdog(budget):
            if engine == "symbolic":
                if max_sites is not None or a_values is not None or v_values is not None:
                    raise ModelError(
                        "--engine symbolic: the checks have their own bounds; "
                        "drop --max-sites, --a, --v"
                    )
                return search_symbolic(claim, limit)[0]
            if engine == "random":
                return search_random(claim, sites, avals, vvals, limit, examples, seed)
            return search_exhaustive(claim, sites, avals, vvals, limit, scheduler)
    except OutOfTime:
        domain = describe(claim, engine, sites, avals, vvals)
        seconds = elapsed(limit.start)
        return Result(
            claim.id, engine, "unknown", domain + out_of_time(budget), Seen.calls, seconds, None
        )


def out_of_time(budget: float | None) -> str:
    """The note of a search its budget ended, with the instance a user's claim was on."""
    note = f"; the budget of {budget} s ran out"
    if Seen.instance is not None:
        from .describe import describe_instance

        note += f" while the claim was evaluating {describe_instance(Seen.instance)}"
    return note


def check_options(budget: object, examples: object, seed: object) -> None:
    """The budget, the random engine's example count and seed, checked before any work."""
    import math

    if budget is not None and (
        isinstance(budget, bool)
        or not isinstance(budget, (int, float))
        or not math.isfinite(budget)
        or budget <= 0
    ):
        raise ModelError(f"--budget must be a positive finite number of seconds, got {budget!r}")
    if isinstance(examples, bool) or not isinstance(examples, int) or examples < 1:
        raise ModelError(f"--examples must be a whole number >= 1, got {examples!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ModelError(f"--seed must be a whole number >= 0, got {seed!r}")


def search_work(
    claim: Claim,
    engine: str,
    sites: int,
    avals: tuple[Fraction, ...],
    vvals: tuple[Fraction, ...],
    examples: int,
    stop: int,
    scheduler: str | None = None,
) -> int:
    """The estimate of a search in site-steps: every configuration of the domain, each of
    L sites counted as L (L + ceil(v/a)) site-steps (an orbit through a lap and the
    acceleration of a particle from rest to v; a jam claim evaluates at least one instance
    per configuration), summed until it passes ``stop``; the random engine's examples as
    configurations of the largest size.  Listed instances (constructions, signed
    configurations) are few by construction: 0.  A layer run by shared suffixes
    (``exhaustive.by_suffix``) walks each prefix of its length once, simulating one new
    particle: L + ceil(v/a) site-steps per prefix."""
    from . import enumerate as en

    dom = claim.domain
    if dom.construction is not None or dom.signed:
        return 0

    from blank_traffic.spec.limits import ring_site_steps as cost

    if engine == "random":
        return max(examples * cost(sites, a, v) for a in avals for v in vvals)
    from . import exhaustive

    fast = exhaustive.uses_fast_path(claim)
    total = 0
    for size in range(1, sites + 1):
        for boundary in dom.boundaries:
            for a in avals:
                for v in vvals:
                    grid = en.make_grid(a, v, en.grid_q(a, vvals))
                    lay = en.layer(boundary, size, grid)
                    if exhaustive.by_suffix(claim, lay, fast, scheduler):
                        from .suffix import prefixes

                        total += prefixes(grid, size) * (size + -(-v // a))
                    else:
                        total += lay.count * cost(size, a, v)
                    if total > stop:
                        return total
    return total


def check_search_work(
    claim: Claim,
    engine: str,
    sites: int,
    avals: tuple[Fraction, ...],
    vvals: tuple[Fraction, ...],
    examples: int,
    max_work: int | None,
    scheduler: str | None = None,
) -> None:
    """Refuse, before it starts, a search estimated at more than ``max_work`` (default
    ``spec.limits.COMMAND_MAX_SITE_STEPS``) site-steps (``spec.limits.refuse_work``)."""
    from blank_traffic.spec import limits

    limit = limits.command_limit(max_work, "--max-work")
    need = search_work(claim, engine, sites, avals, vvals, examples, limit, scheduler)
    limits.refuse_work(
        need,
        f"search {claim.id} --engine {engine} up to {sites} sites",
        limit,
        hint="ask for less (--max-sites, --a, --v)",
        at_least=engine == "exhaustive",
    )


def first_engine(claim: Claim) -> str:
    """The engine ``search`` uses when none is named: exhaustive when the claim has it."""
    return claim.engines[0]


def results_for(claim: Claim, engines: Iterable[str], **options: Any) -> Iterator[Result]:
    for engine in engines:
        yield run(claim, engine, **options)


def with_seconds(result: Result, seconds: float) -> Result:
    return replace(result, seconds=seconds)
