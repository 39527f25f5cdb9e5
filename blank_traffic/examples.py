"""``blank-traffic examples``: the paper's worked examples (``blank_traffic.paper.examples``,
where they live) with the exhaustive engine's minimal counterexamples, which the paper, below
every engine, cannot find itself (``minimal_counterexample``, given to its ``compute``)."""

from __future__ import annotations

from fractions import Fraction

from blank_traffic.paper import examples as paper
from blank_traffic.paper.examples import BY_NAME, E17_ENGINE, EXAMPLES, Example, Result, by_name

__all__ = [
    "BY_NAME",
    "E17_ENGINE",
    "EXAMPLES",
    "Example",
    "Result",
    "by_name",
    "compute",
    "listing",
    "minimal_counterexample",
    "show",
]

listing = paper.listing


def minimal_counterexample(claim: str, max_sites: int, a: str | None = None) -> str:
    """The exhaustive engine's answer for ``claim`` on instances of at most ``max_sites``
    sites, at ``a`` or the claim's own values of a (blank-traffic search CLAIM --max-sites N
    [--a A]): the minimal counterexample and the count searched, or the domain searched."""
    from blank_traffic.search import engines
    from blank_traffic.search.describe import describe_instance
    from blank_traffic.search.registry import BY_ID

    a_values = None if a is None else [Fraction(a)]
    result = engines.run(BY_ID[claim], "exhaustive", max_sites=max_sites, a_values=a_values)
    if result.counterexample is None:
        return f"no counterexample in {result.domain}"
    return f"{describe_instance(result.counterexample)}; {result.instances} instances searched"


def compute(example: Example) -> Result:
    """``paper.examples.compute`` with the exhaustive engine."""
    return paper.compute(example, minimal_counterexample)


def show(example: Example) -> list[str]:
    """``paper.examples.show`` with the exhaustive engine."""
    return paper.show(example, minimal_counterexample)
