"""The data every engine codes against: a concrete instance, a claim's hypotheses as data,
the claim itself (its predicate written with the spec), and an engine's result.

An engine never defines a claim: it enumerates (or samples, or encodes) instances within
the claim's ``Domain`` and evaluates ``Claim.holds`` on them (docs/DESIGN.md, "Claims").
Verdicts are those of docs/DESIGN.md ("Verdicts of formal checks"): a search that finds
nothing is ``no-counterexample`` within the domain it names, never ``proved``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from blank_traffic.spec import Config, ModelError

#: Every verdict an engine may report.
VERDICTS = (
    "counterexample",
    "no-counterexample",
    "proved",
    "verified-bounded",
    "refuted",
    "unknown",
)

#: Every engine a claim may name.
ENGINES = ("exhaustive", "random", "symbolic")

#: The values of a of the every-length automaton checks (proofs/automata.py); the registry
#: names one symbolic check per value (``paper.registry.common.grid_checks``).
GRID_A = ("1", "1/2", "1/3", "1/4", "2/3", "1/5")


def _always(_: object) -> bool:
    """The default hypothesis: every value is allowed."""
    return True


@dataclass(frozen=True)
class Instance:
    """One concrete input of a claim.

    ``config`` is a spec configuration: on the ring it is one period (space-periodic with
    period ``len(config)``), on the line the window of Z from site 0 (every other site a
    hole).  ``jam`` is, for jam claims, the jam x[n, m] the claim is about.
    """

    config: Config
    a: Fraction
    v: Fraction
    boundary: str  # "ring" | "line"
    jam: tuple[int, int] | None = None
    #: Signed claims only (Section 1 before the restriction to x_i >= 0): the particles as
    #: (site, velocity) pairs sorted by site, as spec.signed_step takes them; ``config`` is
    #: then the empty tuple.
    particles: tuple[tuple[int, Fraction], ...] | None = None


@dataclass(frozen=True)
class Domain:
    """A claim's hypotheses as data: which boundaries, which a and v (defaults searched and
    the hypotheses on them), how many sites by default (quick tier), whether each instance
    carries a jam (one instance per jam of the configuration), and further hypotheses."""

    boundaries: tuple[str, ...]
    a_values: tuple[Fraction, ...]
    v_values: tuple[Fraction, ...]
    max_sites: int
    a_ok: Callable[[Fraction], bool] = _always
    v_ok: Callable[[Fraction], bool] = _always
    jam_claim: bool = False
    instance_ok: Callable[[Instance], bool] = _always
    #: Signed claims: instances carry ``particles`` (signed velocities), not ``config``.
    signed: bool = False
    #: Claims about one construction of the paper: the instances for given (a, v, max_sites),
    #: listed instead of enumerated (every engine evaluates exactly these).
    construction: Callable[[Fraction, Fraction, int], tuple[Instance, ...]] | None = None
    #: (a, k): the exhaustive engine searches this a with k sites fewer than the others (a
    #: finer velocity grid costs more per site).
    fewer_sites: tuple[tuple[Fraction, int], ...] = ()
    #: Instances of the boundaries and sizes searched that ``instance_ok`` leaves out, and
    #: why (the exhaustive engine's domain text repeats it); "" when it leaves none out.
    excluded: str = ""

    def sites_for(self, a: Fraction, sites: int) -> int:
        """The most sites the exhaustive engine searches at ``a`` when asked for ``sites``."""
        return sites - dict(self.fewer_sites).get(a, 0)


@dataclass(frozen=True)
class Variant:
    """A sensitivity variant of a claim (mutation testing for claims, issue 18): the claim's
    statement perturbed in a documented way (``kind``: an off-by-one in a bound, a strict
    inequality made loose, one case dropped, a conclusion strengthened), which the claim's
    own quick-tier domain must refute; a variant that survives means the check could not
    tell the sentence from a wrong one.  ``holds`` is the perturbed predicate, written with
    the spec; ``enlarged`` says how the claim's quick-tier domain was enlarged to refute it
    ("" when the domain it had already did)."""

    name: str
    kind: str
    text: str
    holds: Callable[[Instance], bool]
    enlarged: str = ""


@dataclass(frozen=True)
class FastPath:
    """A claim's ``batch``: the name and arguments of a vectorised fast path, a token only.
    The exhaustive engine resolves it (``search.exhaustive.run_path``) to
    ``search.kernels.path_<name>(batch, *args)``, which returns one int8 per instance: 1 the
    claim holds, 0 it fails, -1 the instance is outside the claim's hypotheses
    (``Domain.instance_ok`` false).  Picklable, and it imports nothing."""

    name: str
    args: tuple[Any, ...] = ()


def theorem_2_1_path(cond: str) -> FastPath:
    """The fast path of Theorem 2.1 (t:life-time) on line jams, v = 1: tau(J) = W(BA(J))
    with BA by the printed algorithm (``cond="printed"``), the shifted (eq:life-cond)
    (``"shifted"``) or the corrected theorem (``"corrected"``, docs/ERRATA.md E7)."""
    if cond not in ("printed", "shifted", "corrected"):
        raise ModelError(f"cond must be printed, shifted or corrected, got {cond!r}")
    return FastPath("theorem_2_1", (cond,))


#: Fast paths of adm-preservation (T x admissible) and order-and-collision (sigma keeps every
#: particle, in order), rings and line windows.
ADM_PRESERVATION = FastPath("adm_preservation")
ORDER_KEPT = FastPath("order_kept")


@dataclass(frozen=True)
class Claim:
    """A statement of the paper (or a user's conjecture) on one concrete instance.

    ``sentence`` is quoted from the paper; ``finite_form`` says how an infinite statement is
    read on finitely many sites; ``holds`` is the predicate, written with the spec only;
    ``symbolic`` names the proofs checks (proofs/checks.py) that decide it; ``batch`` names an
    optional vectorised fast path (``FastPath``), tested against ``holds``.
    """

    id: str
    label: str
    sentence: str
    finite_form: str
    domain: Domain
    holds: Callable[[Instance], bool]
    engines: tuple[str, ...]
    symbolic: tuple[str, ...] = ()
    batch: FastPath | None = None
    #: Whether an instance is a real test of the claim: its hypothesis holds and the
    #: conclusion is not already implied by the way the instance was built (the exhaustive
    #: result reports how many such instances it examined, ``Result.nonvacuous``).  None:
    #: every instance counts (the default of a user's claim, which declares no hypothesis).
    nonvacuous: Callable[[Instance], bool] | None = None
    #: Its sensitivity variant (``Variant``); None for a user's claim.
    variant: Variant | None = None


@dataclass(frozen=True)
class Result:
    """What one engine found for one claim: the verdict, the domain searched (human text),
    how many instances it examined, how long it took, and the (minimal) counterexample."""

    claim: str
    engine: str
    verdict: str
    domain: str
    instances: int
    seconds: float
    counterexample: Instance | None
    #: Exhaustive results (search.sensitivity.annotate): how many of the instances examined
    #: are real tests of the claim (``Claim.nonvacuous``), and what the claim's sensitivity
    #: variant met in the same domain ({"variant", "kind", "text", "verdict",
    #: "counterexample"}; None when the claim has no variant).
    nonvacuous: int | None = None
    sensitivity: dict[str, Any] | None = None
    #: Why neither was computed (``search.sensitivity.ANNOTATE_MAX``); None when they were.
    unannotated: str | None = None
