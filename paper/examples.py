"""The paper's worked examples, by name: each with the paper's label, its own text quoted,
the input, and what the paper reads off it; ``compute`` puts the spec's answer beside it
and names the erratum (docs/ERRATA.md) where the two differ.

``blank-traffic examples`` lists them; ``blank-traffic examples NAME`` shows one
(``blank_traffic.examples``, the face).  The rows as printed come from ``paper.figures``.
Every number on the spec's side comes from ``blank_traffic.spec`` (Theorem 2.1's basins
through ``paper.registry.common.basin``); the witnesses found by the search (E13-E17) and the
experiments (E30-E31) are also decided by the claims of ``paper.registry`` and, where the
minimal counterexample takes well under a second to find, by the exhaustive engine, which
the caller gives as ``search`` (the paper imports no engine).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from math import ceil

from blank_traffic.paper.claims import Instance
from blank_traffic.paper.figures import (
    FIG2,
    FIG4_LEFT,
    FIG4_RIGHT,
    FIG4_RIGHT_FASTER,
    JAM_EXAMPLE,
    JAM_EXAMPLE_MARKED,
    LINEAR_GROWTH,
    PERIOD6,
    cells,
    on_the_line,
)
from blank_traffic.paper.registry import BY_ID, common, section4
from blank_traffic.spec import HOLE, Config, ModelError
from blank_traffic.spec.jams import basin_by_equation
from blank_traffic.support.rows import join, marks, tokens

from blank_traffic import spec

HALF = "1/2"

#: How ``compute`` finds a claim's minimal counterexample: (claim id, at most this many
#: sites, a or None for the claim's own values) -> the engine's answer as text.
Search = Callable[[str, int, "str | None"], str]


@dataclass(frozen=True)
class Example:
    """One worked example of the paper (or one witness of docs/ERRATA.md)."""

    name: str  # the name on the command line, e.g. "fig4-right"
    label: str  # the paper's label (or the erratum's id)
    title: str
    quote: str  # the paper's own text, as printed (LaTeX marks dropped)
    text: str  # the input in the paper's notation
    a: str
    kind: str  # what is computed: see COMPUTE
    v: str = "1"
    steps: int = 0
    boundary: str = "line"
    jam: tuple[int, int] | None = None
    paper_rows: tuple[str, ...] = ()  # rows as the paper prints them
    offsets: tuple[int, ...] = ()  # Fig. 4: the first site each printed row shows
    erratum: str = ""  # the erratum where the paper's reading and the spec differ
    note: str = ""


@dataclass
class Result:
    """The paper's reading beside the spec's: rows and named quantities."""

    paper_rows: tuple[str, ...] = ()
    spec_rows: tuple[str, ...] = ()
    facts: list[tuple[str, str, str]] = field(default_factory=list)  # (what, paper, spec)
    spec_heading: str = "the spec"

    @property
    def agrees(self) -> bool:
        return self.paper_rows == self.spec_rows and all(p == s for _, p, s in self.facts if p)


EXAMPLES: tuple[Example, ...] = (
    Example(
        "intro-period6",
        "s:intro",
        "the Introduction's period-6 example: V^space fluctuates",
        "choose a space periodic configuration with the spatial period of length 6 consisting "
        "of the periodically repeating pattern [01..1.]. Considering the dynamics with a=1/2, "
        "v=1 of only the main period of the configuration we get: 01..1. -> a.1..0 -> 1..1.0 "
        "-> .1..0a -> ...",
        PERIOD6[0],
        HALF,
        "orbit",
        steps=3,
        boundary="ring",
        paper_rows=PERIOD6,
    ),
    Example(
        "fig2",
        "ex:model-dyn",
        "Fig. 2: the dynamics with velocities of both signs, a = 1/2, v = 1",
        "An example of the dynamics with a=1/2, v=1. The positions of particles are marked by "
        "their velocities and the positions of holes by dots.",
        FIG2[0],
        HALF,
        "signed",
        steps=6,
        paper_rows=FIG2,
        erratum="E1-E3",
        note="the spec's reading 'figure'; the rules as printed ('literal') do not give the "
        "figure (docs/ERRATA.md E1-E3)",
    ),
    Example(
        "jam-example",
        "e:jam-def2",
        "the jams of a configuration, marked by parentheses (Section 2)",
        "For example, in the configuration ...(a)...(0)...1...(00)1...(000a).1... the jams "
        "are marked by parentheses.",
        JAM_EXAMPLE,
        HALF,
        "jams",
        paper_rows=(JAM_EXAMPLE_MARKED,),
        note="the paper's dots '...' read as three holes, the first one as one",
    ),
    Example(
        "fig4-left",
        "ex:BA-dyn",
        "Fig. 4 (left): a basin in brackets, moving right as the jam goes",
        "Dynamics of basins of attraction whose boundaries are marked by square brackets. "
        "(a = 1/2, v = 1)",
        cells(FIG4_LEFT[0][1]),
        HALF,
        "fig4",
        steps=4,
        jam=(6, 6),
        paper_rows=tuple(row for _, row in FIG4_LEFT),
        offsets=tuple(first for first, _ in FIG4_LEFT),
    ),
    Example(
        "fig4-right",
        "ex:BA-dyn",
        "Fig. 4 (right): (eq:life-cond) excludes a particle too slow to join",
        "the right panel demonstrates the reason of the inequalities (eq:life-cond), which "
        "exclude too slow particles that cannot join the jam.",
        cells(FIG4_RIGHT[0][1]),
        HALF,
        "fig4",
        steps=4,
        jam=(5, 6),
        paper_rows=tuple(row for _, row in FIG4_RIGHT),
        offsets=tuple(first for first, _ in FIG4_RIGHT),
        erratum="E7",
        note="at t = 1 the algorithm of Theorem 2.1 as printed rejects the figure's bracket "
        "by (eq:life-cond) (E7.3); the bracket is right: its weight is the remaining life-time",
    ),
    Example(
        "fig4-right-faster",
        "ex:BA-dyn",
        "after Fig. 4: the right panel's first particle with velocity a",
        "Observe that if one changes the velocity of the first particle in the right panel "
        "from 0 to, say a, then the left boundary of the BA goes to the left since the "
        "particle immediately preceding the left bracket will be stopped by the last particle "
        "in the former jam at the moment of time when it gets velocity 1.",
        FIG4_RIGHT_FASTER,
        HALF,
        "theorem",
        jam=(5, 6),
    ),
    Example(
        "linear-growth",
        "t:stability",
        "end of Section 4: one perturbed site, a jam growing linearly",
        "For v=1, a=1/2 consider a configuration x having free particles (with velocity 1) at "
        "all even sites and holes at all others. We perturb this configuration only at the "
        "origin setting the velocity at site 0 to zero ... According to Theorem 2.1 the BA of "
        "this jam is infinite. On the other hand, after each iteration a new particle joins "
        "this jam from the left while only once per two iterations the leading particle "
        "leaves the jam, which proves its linear growth.",
        LINEAR_GROWTH,
        HALF,
        "growth",
        steps=12,
        jam=(24, 24),
        note="on the line window: 12 free particles behind the origin (site 24)",
    ),
    Example(
        "e4-collision",
        "E4",
        "E4: the rules as printed let an admissible pair collide",
        "It is straightforward to check that after these corrections the configuration of "
        "particles becomes admissible.",
        "0 -a",
        HALF,
        "collision",
        erratum="E4",
    ),
    Example(
        "e5-footnote",
        "E5",
        "E5: the footnote's example .1.a -> ..01 and the life-time",
        "Consider an example: .1.a -> ..01. Here a particle preceding the jam J containing the "
        "only particle with velocity a is stopped at the next moment of time (and creates a "
        "new jam) when the jam J already ceased to exist.",
        ".1.a",
        HALF,
        "theorem",
        jam=(3, 3),
        erratum="E5",
        note="(e:life-def) as printed gives one less than the count of steps until J(t) is "
        "empty; the footnote's words give 1; Theorem 2.1 gives 3, as the spec (E5)",
    ),
    Example(
        "e6-a1",
        "E6",
        "E6: Theorem 2.1 at a = 1: (eq:life-cond) asks x_{k-2} < -1",
        "Theorem 2.1. Let v=1, a<=1 and let J(0):=x[n,m] with n<=m be a jam. ... tau(J) = W(BA(J))",
        "0.0",
        "1",
        "theorem",
        jam=(2, 2),
        erratum="E6",
    ),
    Example(
        "e7-strict",
        "E7",
        "E7.1: the strict (eq:life-cond) rejects a particle that never joins",
        "(eq:life-cond) x_{k-i} < 1 - ia, i = 1, 2",
        "0..0",
        HALF,
        "theorem",
        jam=(3, 3),
        erratum="E7",
    ),
    Example(
        "e7-jump",
        "E7",
        "E7.2: (eq:life-time-h) misses the basin once w >= 3",
        "(eq:life-time-h) N_h(x[k,m]) + 1 = W(x[k,m])",
        "0.0",
        "1/3",
        "theorem",
        jam=(2, 2),
        erratum="E7",
    ),
    Example(
        "e7-fig4",
        "E7",
        "E7.3: Fig. 4 (right), the row t = 1, against the algorithm",
        "under the dynamics the BA of a jam is transformed to the BA of the remaining part of "
        "this jam.",
        on_the_line(FIG4_RIGHT[1]),
        HALF,
        "theorem",
        jam=(5, 6),
        erratum="E7",
    ),
    Example(
        "e7-fast",
        "E7",
        "E7.4: a < 1/2, a fast particle rejected",
        "tau(J) = W(BA(J))",
        "2/3 . 2/3",
        "1/3",
        "theorem",
        jam=(2, 2),
        erratum="E7",
    ),
    Example(
        "e8-single-site",
        "E8",
        "E8: 'the BA consisting of a single site' against k <= n",
        "x_m in [1-a, 1). Then ... the smallest nonnegative solution to the equation "
        "(eq:weight-jump) occurs at the origin. This case corresponds to the BA consisting of "
        "a single site.",
        "0 0 2/3",
        "1/3",
        "single-site",
        jam=(0, 2),
        erratum="E8",
    ),
    Example(
        "e9-fd",
        "E9",
        "E9: the indicator term of (e:00) outside [gamma_1, gamma_2]",
        "FD(rho) = min{v, (1/rho - 1)/w} U 1_[gamma_1, gamma_2](rho) v",
        "1/10",
        HALF,
        "fd",
        erratum="E9",
        note="the input is the density rho; the text means the upper branch only on "
        "[gamma_1, gamma_2]",
    ),
    Example(
        "e10-gap",
        "E10",
        "E10: the bound w v of Lemma 2.2 fails for v >= 2",
        "the distance between the particles can be enlarged at most by w v ... "
        "0 <= (i_+ + L(x,i_+,t)) - (i_- + L(x,i_-,t)) <= i_+ - i_- + w v",
        "0 . . . . 2",
        "1",
        "gap",
        v="2",
        steps=3,
        boundary="line",
        erratum="E10",
    ),
    Example(
        "e11-count",
        "E11",
        "E11: the count N = w M + M in the proof of Theorem 4.1",
        "by Theorem 2.1 we have N = W(y[n_i - N + 1, n_i]) + [W(...)/w] = w M + M.",
        ". 0",
        HALF,
        "count",
        jam=(1, 1),
        erratum="E11",
    ),
    Example(
        "e12-num-part",
        "E12",
        "E12: (eq:num-part) 'for k <= m' needs a jam's leader at m",
        "From the definition of the weight function it follows that for k <= m we have "
        "N_p(x[k,m]) = ceil(W(x[k,m])/w).",
        "1",
        HALF,
        "num-part",
        erratum="E12",
    ),
    Example(
        "e13-life-cond",
        "E13",
        "E13: (eq:life-cond) is not 'satisfied automatically' after one step",
        "once we have found the solution to the system (eq:life-time-h), (eq:life-cond) then for "
        "all subsequent time steps the inequalities (eq:life-cond) will be satisfied "
        "automatically, since the particles immediately preceding the BA cannot outstrip the "
        "left boundary of the BA which is moving with the velocity 1.",
        "0 . 0",
        HALF,
        "life-cond",
        jam=(2, 2),
        erratum="E13",
        note="the particle at site 0 does not outstrip the boundary, but it accelerates: "
        "(eq:life-cond) bounds velocities, not positions",
    ),
    Example(
        "e14-ba-shift",
        "E14",
        "E14: the printed BA: not 'shifted by 1', W not 'decreases by 1'",
        "the left boundary of the BA is shifted by 1 position to the right, and the resulting "
        "segment x[k', m'] is again the BA of the remaining part ... since after each iteration "
        "of the map T the weight of the BA decreases by 1",
        "0 . 0",
        HALF,
        "ba-moves",
        jam=(2, 2),
        erratum="E14",
        note="rows from site -1, brackets around BA(J(t)) by Theorem 2.1 as printed; the "
        "paper's row t = 1 is its boundary moved one site right (E7.3, Fig. 4, at its smallest)",
    ),
    Example(
        "e15-one-change",
        "E15",
        "E15: 'only one such change at a time', read strictly, fails",
        "leading particles are becoming free and some new particles are joining the jam coming "
        "from behind. However, only one such change at a time might happen, and, in particular, "
        "a jam cannot split into several new jams.",
        "a . 0",
        "1/3",
        "one-change",
        jam=(2, 2),
        erratum="E15",
        note="read as 'at most the leader leaves and at most one particle joins per step' the "
        "sentence holds here; read strictly, 'never both in one step', it fails",
    ),
    Example(
        "e16-full-ring",
        "E16",
        "E16: Lemma 3.6 at density 1: the full ring has no jam",
        "The assumption in Lemma 3.3 that the configuration x is ultimately jammed ... is always "
        "satisfied if (ineq:vel-low) rho_-(x) > gamma_2 := (1 + v)^{-1}.",
        "0",
        HALF,
        "full-ring",
        boundary="ring",
        erratum="E16",
        note="a jam needs a hole at n - 1 (e:jam-def2); the velocity is still the lower "
        "branch's 0, so Theorem 3.1 (d) holds there",
    ),
    Example(
        "e17-constants",
        "E17",
        "E17: Theorem 4.2's A, B: a ring within A sites of x flows freely",
        "Choose positive integers N, M large enough such that gamma_1 < M/(N+M) < gamma_2 and "
        "consider a spatially periodic configuration x whose main period x[1, N+M] consists of "
        "N consecutive holes and M consecutive particles having zero velocities ... A := "
        "[((w+1) rho - 1)/(w - 1) B] and choosing B := 2k(N+M) ... if a configuration y "
        "differs from x at most at A sites in any segment of length B then y is also regular",
        ". . . 0 0 . . . 0 0",
        "1/3",
        "constants",
        boundary="ring",
        erratum="E17",
        note="the input is the block configuration x (k = 1, B = 10 sites); the exhaustive "
        "search for the minimal counterexample, blank-traffic search thm-4.2 --max-sites 10 "
        "--a 1/3, takes about 2 s, so it is not run here: its answer is replayed by the spec",
    ),
    Example(
        "e30-free-density",
        "E30",
        "E30: the free ring of Theorem 3.1's proof has density ~ gamma/2",
        "a space periodic configuration x with the space period of length 2l in which only even "
        "sites 0, 2, ..., [2 l gamma] are occupied by particles with velocity 1 ... the density "
        "of this configuration rho(x) = [2 l gamma]/(2 l) -> gamma",
        "l = 4, gamma = 3/8",
        HALF,
        "free-density",
        boundary="ring",
        erratum="E30",
        note="the input is the recipe's l and gamma; the fix, spec.constructions.free, places "
        "[2 l gamma] particles on the even sites 0, 2, ..., 2([2 l gamma] - 1)",
    ),
    Example(
        "e31-block",
        "E31",
        "E31: Theorem 4.2's block just above gamma_1 ends free, not jammed",
        "Choose positive integers N, M large enough such that gamma_1 < M/(N + M) < gamma_2 and "
        "consider a spatially periodic configuration x whose main period x[1, N + M] consists "
        "of N consecutive holes and M consecutive particles having zero velocities. ... this "
        "configuration evidently satisfies the conditions of Lemma 3.3",
        "00...",
        HALF,
        "block",
        boundary="ring",
        erratum="E31",
        note="the block ends on the lower branch exactly when N <= w (M - 1); N = w M - 1 is a "
        "witness for every M, so 'large enough' does not help",
    ),
)

BY_NAME = {example.name: example for example in EXAMPLES}


def by_name(name: str) -> Example:
    """The example called ``name``; a ModelError listing the names otherwise."""
    if name not in BY_NAME:
        raise ModelError(f"no example named {name!r}; the examples are: {', '.join(BY_NAME)}")
    return BY_NAME[name]


# --- the spec's side -------------------------------------------------------------------------


def config(example: Example) -> Config:
    return spec.parse(example.text, example.a)


def k_text(k: int | None, m: int) -> str:
    return "the left tail (k = -infinity)" if k is None else f"x[{k}, {m}]"


def theorem_weight(x: Config, n: int, m: int, a: str, cond: str) -> tuple[int | None, int]:
    """Theorem 2.1 (printed or corrected): k and tau = W(BA); the left tail weighs W(x[0, m])
    on the line (the footnote, docs/ERRATA.md E6)."""
    acc = Fraction(a)
    return common.basin(x, n, m, acc, cond), common.basin_weight(x, n, m, acc, cond)


def compute_orbit(e: Example, search: Search) -> Result:
    rows = tuple(spec.render(s, e.a) for s in spec.orbit(config(e), e.a, e.v, e.steps, e.boundary))
    return Result(e.paper_rows, rows)


def signed_rows(e: Example, reading: str) -> tuple[str, ...]:
    width = len(e.text.split())
    state = spec.parse_signed(e.text, e.a)
    rows = [spec.render_signed(state, e.a, 0, width, " ")]
    for _ in range(e.steps):
        if not spec.signed_admissible(state, e.v):
            break
        state = spec.signed_step(state, e.a, e.v, reading)
        rows.append(spec.render_signed(state, e.a, 0, width, " "))
    return tuple(rows)


def compute_signed(e: Example, search: Search) -> Result:
    literal = signed_rows(e, "literal")
    result = Result(e.paper_rows, signed_rows(e, "figure"))
    result.facts.append(
        (
            "t = 1 under the rules as printed ('literal', E1-E3)",
            e.paper_rows[1],
            literal[1] + ("  (inadmissible: no further step)" if len(literal) == 2 else ""),
        )
    )
    return result


def marked_row(x: Config, a: str, boundary: str) -> str:
    found = [{"n": n, "m": m} for n, m in spec.jams(x, boundary)]
    opening, closing = marks(x, found, None)
    return join(tokens(x, Fraction(a), len(x)), True, opening, closing)


def compute_jams(e: Example, search: Search) -> Result:
    x = config(e)
    result = Result(e.paper_rows, (marked_row(x, e.a, e.boundary),))
    return result


def fig4_cells(state: Config, first: int, size: int, a: str, k: int | None, m: int) -> str:
    """A row of Fig. 4: sites first..first+size-1 without blanks, the basin bracketed; the
    row starts earlier when the bracket does (k = -infinity: at site 0)."""
    k = 0 if k is None else k
    if k < first:
        size += first - max(0, k)
        first = max(0, k)
    cells = tokens(tuple(state[first : first + size]), Fraction(a), size)
    opening = {k - first: "["}
    closing = {m - first: "]"}
    return join(cells, True, opening, closing)


def compute_fig4(e: Example, search: Search) -> Result:
    assert e.jam is not None
    x = config(e)
    n, m = e.jam
    history = list(spec.jam_history(x, n, m, e.a, e.v, e.steps + 1))
    spec_rows, corrected = [], []
    for t, (first, printed) in enumerate(zip(e.offsets, e.paper_rows, strict=True)):
        size = len(printed.replace("[", "").replace("]", ""))
        state = spec.orbit(x, e.a, e.v, t, "line")[-1]
        state = state + (HOLE,) * max(0, first + size - len(state))
        if t < len(history):
            jn, jm = history[t][1]
            k, _ = theorem_weight(state, jn, jm, e.a, "printed")
            kc, wc = theorem_weight(state, jn, jm, e.a, "corrected")
            spec_rows.append(fig4_cells(state, first, size, e.a, k, jm))
            corrected.append(f"t = {t}: BA = x[{kc}, {jm}], W = {wc}")
        else:
            spec_rows.append(
                join(tokens(state[first : first + size], Fraction(e.a), size), True, {}, {})
            )
    life = spec.lifetime(x, n, m, e.a, e.v)
    result = Result(
        e.paper_rows, tuple(spec_rows), spec_heading="the spec (Theorem 2.1 as printed)"
    )
    result.facts.append(("life-time (rows with the jam)", str(len(e.paper_rows) - 1), str(life)))
    result.facts.append(
        (
            "W of the bracket at t = 0",
            str(spec.weight(x, e.offsets[0] + e.paper_rows[0].index("["), m, e.a)),
            str(life),
        )
    )
    result.facts.append(("corrected Theorem 2.1 (E7)", "", "; ".join(corrected)))
    return result


def compute_theorem(e: Example, search: Search) -> Result:
    """Theorem 2.1 as printed (the paper's reading) beside the life-time by the dynamics."""
    assert e.jam is not None
    x = config(e)
    n, m = e.jam
    k, w_printed = theorem_weight(x, n, m, e.a, "printed")
    kc, w_corrected = theorem_weight(x, n, m, e.a, "corrected")
    life = spec.lifetime(x, n, m, e.a, e.v)
    result = Result()
    result.facts += [
        ("jams (e:jam-def1)-(e:jam-def2)", "", str(list(spec.jams(x)))),
        ("BA(J) by the algorithm of Theorem 2.1 as printed", "", k_text(k, m)),
        (
            "life-time tau(J): the paper W(BA(J)), the spec by the dynamics",
            str(w_printed),
            str(life),
        ),
        ("BA(J) by the corrected theorem (E7)", "", f"{k_text(kc, m)}, W = {w_corrected}"),
        (
            "particles that ever join J(t)",
            "",
            f"initial sites {list(spec.basin_by_dynamics(x, n, m, e.a, e.v))}",
        ),
    ]
    result.facts += EXTRA_FACTS.get(e.name, lambda e, x: [])(e, x)
    return result


def footnote_facts(e: Example, x: Config) -> list[tuple[str, str, str]]:
    """E5: (e:life-def) as printed and the footnote's words, beside the spec's life-time."""
    assert e.jam is not None
    history = list(spec.jam_history(x, *e.jam, e.a, e.v, 10))
    life = str(spec.lifetime(x, *e.jam, e.a, e.v))
    return [
        ("(e:life-def) as printed, sup{t > 0 : |J(t)| > 0}", str(len(history) - 1), life),
        (
            "the footnote: J has ceased to exist at t = 1",
            "yes",
            "yes" if len(history) <= 1 else f"no: J(1) = x{list(history[1][1])}",
        ),
    ]


def faster_facts(e: Example, x: Config) -> list[tuple[str, str, str]]:
    """After Fig. 4: the left boundary of the BA moves left of the right panel's k = 2."""
    assert e.jam is not None
    k, _ = theorem_weight(x, *e.jam, e.a, "printed")
    return [
        (
            "the BA's left boundary is left of the right panel's (site 2)",
            "yes",
            "yes" if k is None or k < 2 else "no",
        )
    ]


EXTRA_FACTS: dict[str, Callable[[Example, Config], list[tuple[str, str, str]]]] = {
    "e5-footnote": footnote_facts,
    "fig4-right-faster": faster_facts,
}


def compute_growth(e: Example, search: Search) -> Result:
    assert e.jam is not None
    x = config(e)
    n, m = e.jam
    k, _ = theorem_weight(x, n, m, e.a, "printed")
    sizes = [jm - jn + 1 for _, (jn, jm) in spec.jam_history(x, n, m, e.a, e.v, e.steps)]
    joined = spec.basin_by_dynamics(x, n, m, e.a, e.v)
    result = Result()
    result.facts += [
        (
            "BA(J) by Theorem 2.1 holds every particle of the window behind the origin "
            "(so on Z it is infinite)",
            "yes",
            "yes" if k is None or k <= 0 else "no",
        ),
        ("BA(J) by Theorem 2.1 on the window", "", k_text(k, m)),
        (
            f"|J(t)|, t = 0..{e.steps}",
            str([1 + (t + 1) // 2 for t in range(e.steps + 1)]),
            str(sizes[: e.steps + 1]),
        ),
        (
            "particles behind the origin that join",
            "all",
            "all" if joined == tuple(range(0, m + 1, 2)) else str(list(joined)),
        ),
    ]
    return result


def pairs(particles: spec.Particles) -> str:
    """Signed particles as (site, velocity) pairs, velocities exact."""
    return ", ".join(f"({site}, {velocity})" for site, velocity in particles)


def compute_collision(e: Example, search: Search) -> Result:
    state = spec.parse_signed(e.text, e.a)
    literal = spec.signed_step(state, e.a, e.v, "literal")
    figure = spec.signed_step(state, e.a, e.v, "figure")
    result = Result()
    result.facts += [
        (
            "admissible at t = 0 (e:adm)",
            "yes",
            "yes" if spec.signed_admissible(state, e.v) else "no",
        ),
        (
            "admissible after one step as printed",
            "yes",
            "yes" if spec.signed_admissible(literal, e.v) else f"no: {pairs(literal)}",
        ),
        ("one step under the reading 'figure'", "", pairs(figure)),
    ]
    return result


def compute_single_site(e: Example, search: Search) -> Result:
    assert e.jam is not None
    x = config(e)
    n, m = e.jam
    printed = spec.BASIN_CONDITIONS["printed"].look_back
    assert printed is not None
    # the algorithm of Theorem 2.1 started at n = m: does k = m satisfy both relations?
    holds = basin_by_equation(x, m, m, Fraction(e.a), printed) == m
    k, w_printed = theorem_weight(x, n, m, e.a, "printed")
    result = Result()
    result.facts += [
        ("k = m solves (eq:life-time-h), (eq:life-cond)", "yes", "yes" if holds else "no"),
        (
            "life-time with BA = x[m, m]",
            str(spec.weight(x, m, m, e.a)),
            str(spec.lifetime(x, n, m, e.a, e.v)),
        ),
        ("BA with k <= n (as implemented)", "", f"{k_text(k, m)}, W = {w_printed}"),
    ]
    return result


def compute_fd(e: Example, search: Search) -> Result:
    rho = Fraction(e.text)
    values = sorted(spec.fundamental_diagram(rho, e.a, e.v))
    literal = sorted({*values, Fraction(0)})  # the indicator's value 0 * v outside the branch
    result = Result()
    result.facts.append(
        (
            f"FD(rho = {rho}), a = {e.a}",
            str([str(q) for q in literal]),
            str([str(q) for q in values]),
        )
    )
    return result


def compute_gap(e: Example, search: Search) -> Result:
    x = config(e)
    a, v = Fraction(e.a), Fraction(e.v)
    travel = spec.travel(x, a, v, e.steps, e.boundary)
    sites = [i for i, xi in enumerate(x) if xi >= 0]
    gap = sites[1] + travel[1] - sites[0] - travel[0]
    bound = sites[1] - sites[0] + spec.w(0, a) * v
    result = Result()
    result.facts.append(
        (f"gap after {e.steps} steps, at most i_+ - i_- + w v", f"<= {bound}", str(gap))
    )
    return result


def compute_count(e: Example, search: Search) -> Result:
    assert e.jam is not None
    x = config(e)
    n, m = e.jam
    k, w_ba = theorem_weight(x, n, m, e.a, "printed")
    assert k is not None
    big_m = spec.n_particles(x, k, m)
    w = spec.w(0, e.a)
    result = Result()
    result.facts += [
        ("N = m - k + 1, the sites of the basin", str(w * big_m + big_m), str(m - k + 1)),
        ("tau(J) = W(BA) (Theorem 2.1 holds here)", str(w_ba), str(spec.lifetime(x, n, m, e.a))),
    ]
    return result


def compute_num_part(e: Example, search: Search) -> Result:
    x = config(e)
    w = spec.w(0, e.a)
    result = Result()
    result.facts.append(
        (
            "N_p(x[0, 0]) = ceil(W/w)",
            str(ceil(Fraction(spec.weight(x, 0, 0, e.a), w))),
            str(spec.n_particles(x, 0, 0)),
        )
    )
    return result


# --- the errata found by the search and the experiments (E13-E17, E30-E31) ----------------


def instance(e: Example, text: str | None = None, a: str | None = None) -> Instance:
    """The example (or ``text`` at ``a``) as an instance of the registry's claims."""
    acc = Fraction(e.a if a is None else a)
    x = spec.parse(e.text if text is None else text, acc)
    return Instance(x, acc, Fraction(e.v), e.boundary, e.jam)


def yes_no(holds: bool) -> str:
    return "yes" if holds else "no"


def unsearched(claim: str, max_sites: int, a: str | None = None) -> str:
    """The ``search`` of ``compute`` when no engine is given: the command that finds it."""
    at = "" if a is None else f" --a {a}"
    return f"not searched here: blank-traffic search {claim} --max-sites {max_sites}{at}"


def life_cond_values(x: Config, k: int, acc: Fraction, t: int) -> tuple[str, str, str]:
    """The two sides of (eq:life-cond) x_{k-i} < 1 - i a, i = 1, 2, at the boundary k of
    x(t): the values only; the printed algorithm (spec) and the claim decide."""
    sides = "; ".join(
        f"x_{k - i} = {common.at(x, k - i)}, 1 - {i if i > 1 else ''}a = {1 - i * acc}"
        for i in (1, 2)
    )
    what = f"(eq:life-cond) at t = {t}, k{' + 1' if t else ''} = {k}: x_{k - 1} < 1 - a, "
    return (what + f"x_{k - 2} < 1 - 2a", "", sides)


def compute_life_cond(e: Example, search: Search) -> Result:
    """E13: the printed basin of J(0), then (eq:life-cond) at its boundary moved by t = 1."""
    assert e.jam is not None
    x, acc = config(e), Fraction(e.a)
    n, m = e.jam
    k, w_ba = theorem_weight(x, n, m, e.a, "printed")
    assert k is not None
    look_back = spec.BASIN_CONDITIONS["printed"].look_back
    assert look_back is not None
    (x1, (n1, m1)) = list(spec.jam_history(x, n, m, e.a, e.v, 2))[1]
    moved = k + 1  # "moving with the velocity 1"
    k1 = basin_by_equation(x1, n1, m1, acc, look_back)
    result = Result()
    result.facts += [
        ("BA(J) by Theorem 2.1 as printed", "", k_text(k, m)),
        (
            f"(eq:life-time-h) at k = {k}: N_h(x[{k}, {m}]) + 1 = W(x[{k}, {m}])",
            "",
            f"{spec.n_holes(x, k, m)} + 1 = {spec.weight(x, k, m, e.a)}",
        ),
        (
            "tau(J) = W(BA(J)) (Theorem 2.1 holds for J)",
            str(w_ba),
            str(spec.lifetime(x, n, m, e.a, e.v)),
        ),
        life_cond_values(x, k, acc, 0),
        ("x(1) = T x, J(1)", "", f"{spec.render(x1, e.a)}, x[{n1}, {m1}]"),
        life_cond_values(x1, moved, acc, 1),
        (
            f"the printed algorithm at t = 1 accepts k + 1 = {moved}",
            "yes",
            yes_no(k1 == moved) + ("" if k1 == moved else f": it returns {k_text(k1, m1)}"),
        ),
        (
            "(eq:life-cond) holds at every t of the jam's life (claim life-cond-automatic)",
            "yes",
            yes_no(BY_ID["life-cond-automatic"].holds(instance(e))),
        ),
        (
            "the exhaustive engine's minimal counterexample (at most 3 sites)",
            "",
            search("life-cond-automatic", 3, None),
        ),
    ]
    return result


def bracketed(state: Config, a: str, k: int | None, m: int, lead: int) -> str:
    """A row from site -lead with BA = x[k, m] in brackets (the left tail: from site -lead)."""
    shifted = (HOLE,) * lead + tuple(state)
    first = 0 if k is None else max(0, k + lead)
    cells = tokens(shifted, Fraction(a), len(shifted))
    return join(cells, True, {first: "["}, {m + lead: "]"})


def compute_ba_moves(e: Example, search: Search) -> Result:
    """E14: BA(J(0)), BA(J(1)) by the printed theorem against "shifted by 1" and "decreases
    by 1"; the corrected basin's weight; the engine's minimal witness at a = 1/3."""
    assert e.jam is not None
    lead = 1  # the printed basin of J(1) starts left of the window
    x = config(e)
    (x0, (n0, m0)), (x1, (n1, m1)) = list(spec.jam_history(x, *e.jam, e.a, e.v, 2))[:2]
    k0, w0 = theorem_weight(x0, n0, m0, e.a, "printed")
    k1, w1 = theorem_weight(x1, n1, m1, e.a, "printed")
    assert k0 is not None
    kc0, c0 = theorem_weight(x0, n0, m0, e.a, "corrected")
    kc1, c1 = theorem_weight(x1, n1, m1, e.a, "corrected")
    paper = (bracketed(x0, e.a, k0, m0, lead), bracketed(x1, e.a, k0 + 1, m1, lead))
    rows = (bracketed(x0, e.a, k0, m0, lead), bracketed(x1, e.a, k1, m1, lead))
    result = Result(paper, rows, spec_heading="the spec (Theorem 2.1 as printed)")
    inst = instance(e)
    third = instance(e, a="1/3")
    (y0, j0), (y1, j1) = common.history(third, 1)[:2]
    t0 = common.basin_weight(y0, *j0, third.a, "printed")
    t1 = common.basin_weight(y1, *j1, third.a, "printed")
    result.facts += [
        ("BA(J(0)) by Theorem 2.1 as printed, W", "", f"{k_text(k0, m0)}, W = {w0}"),
        ("tau(J) = W(BA(J))", str(w0), str(spec.lifetime(x, *e.jam, e.a, e.v))),
        (f"BA(J(1)) (J(1) = x[{n1}, {m1}])", k_text(k0 + 1, m1), k_text(k1, m1)),
        ("W(BA(J(1))) = W(BA(J(0))) - 1", str(w0 - 1), str(w1)),
        (
            "claims ba-shift:printed, ba-weight:printed hold",
            "yes, yes",
            f"{yes_no(BY_ID['ba-shift:printed'].holds(inst))}, "
            f"{yes_no(BY_ID['ba-weight:printed'].holds(inst))}",
        ),
        (
            "the corrected basin (E7): W at t = 0, 1 (decreases by 1)",
            f"{c0}, {c0 - 1}",
            f"{c0}, {c1}",
        ),
        (
            "the corrected BA(J(0)), BA(J(1)): left ends are particles, not shifted by 1",
            "",
            f"{k_text(kc0, m0)}, {k_text(kc1, m1)}",
        ),
        (
            "at a = 1/3, the engine's minimal witness: W(BA) at t = 0, 1 as printed",
            f"{t0}, {t0 - 1}",
            f"{t0}, {t1}",
        ),
        (
            "the exhaustive engine's minimal counterexample to ba-shift:printed",
            "",
            search("ba-shift:printed", 3, None),
        ),
        (
            "the exhaustive engine's minimal counterexample to ba-weight:printed",
            "",
            search("ba-weight:printed", 3, None),
        ),
    ]
    return result


def compute_one_change(e: Example, search: Search) -> Result:
    """E15: J(t) step by step; the steps where the leader leaves and a particle joins."""
    assert e.jam is not None
    inst = instance(e)
    hist = common.history(inst)
    sites = [i for i, xi in enumerate(inst.config) if xi >= 0]  # rank -> initial site
    rows = []
    for state, (n, m) in hist:
        opening, closing = marks(state, [{"n": n, "m": m}], None)
        rows.append(join(tokens(state, inst.a, len(state)), True, opening, closing))
    both = []
    for t, ((s0, j0), (s1, j1)) in enumerate(zip(hist, hist[1:], strict=False)):
        before, after = common.members(s0, j0), common.members(s1, j1)
        left, joined = before - after, after - before
        if left and joined:
            both.append(
                f"t = {t} -> {t + 1}: the particle from site {sites[max(left)]} leaves, the "
                f"one from site {sites[min(joined)]} joins (J({t + 1}) = x[{j1[0]}, {j1[1]}])"
            )
    result = Result()
    result.facts += [
        ("x(t) with J(t) in parentheses, while J lives", "", ", ".join(rows)),
        ("steps in which the leader leaves and a particle joins", "none", "; ".join(both)),
        (
            "claim jam-one-change:strict (never both in one step) holds",
            "yes",
            yes_no(BY_ID["jam-one-change:strict"].holds(inst)),
        ),
        (
            "claim jam-one-change (at most the leader leaves, at most one joins) holds",
            "yes",
            yes_no(BY_ID["jam-one-change"].holds(inst)),
        ),
        (
            "the exhaustive engine's minimal counterexample to the strict reading",
            "",
            search("jam-one-change:strict", 3, None),
        ),
    ]
    return result


def compute_full_ring(e: Example, search: Search) -> Result:
    """E16: rho = 1 > gamma_2, yet no jam; the lemma on rings with a hole."""
    inst = instance(e)
    x = inst.config
    rho, g2 = spec.density(x), spec.gamma2(e.v)
    result = Result()
    result.facts += [
        ("rho(x) > gamma_2 (ineq:vel-low)", "", f"{rho} > {g2}: {yes_no(rho > g2)}"),
        ("jams (e:jam-def1)-(e:jam-def2) on the ring", "", str(list(spec.jams(x, "ring")))),
        ("ultimately jammed (Lemma 3.6)", "yes", yes_no(common.ultimately_jammed(inst))),
        (
            "V(x) on the lower branch (1/rho - 1)/w (Theorem 3.1 (d))",
            str(common.lower_branch(inst)),
            str(spec.time_average_velocity(x, e.a, e.v)),
        ),
        (
            "claim nec-in-many-jams, on rings with at least one hole",
            "",
            search("nec-in-many-jams", 5, e.a),
        ),
    ]
    return result


#: E17: the entry's smallest case (two sites of the block changed) and the engine's minimal
#: counterexample (three), both on the ring of B = 10 sites at a = 1/3.
E17_PERTURBED = ". . . 0 0 . . . . ."
E17_ENGINE = ". . . . . . . . . 0"
E17_EVIDENTLY = (". . . 0 0", HALF)  # finding 1: N = 3, M = 2 at a = 1/2


def compute_constants(e: Example, search: Search) -> Result:
    """E17: the block x, its constants A, B (k = 1), and rings y within A sites of x."""
    inst = instance(e)
    x, acc = inst.config, inst.a
    rho = spec.density(x)
    holes, particles, big_a = section4.stability_centres(acc, inst.v, len(x))[0]
    assert section4.block(holes, particles, 2) == x, "the input is the block of the proof"
    result = Result()
    result.facts += [
        (
            "N, M, rho, gamma_1 < rho < gamma_2",
            "",
            f"N = {holes}, M = {particles}, rho = {rho}, "
            f"{spec.gamma1(acc, inst.v)} < {rho} < {spec.gamma2(inst.v)}",
        ),
        (
            "B = 2k(N + M) (k = 1), A = [((w+1) rho - 1)/(w - 1) B]",
            "",
            f"B = {len(x)}, A = {section4.stability_constants(rho, acc, len(x))} "
            f"(w = {spec.w(0, acc)})",
        ),
        (
            "x ultimately jammed, V(x)",
            f"yes, {common.lower_branch(inst)}",
            f"{yes_no(common.ultimately_jammed(inst))}, "
            f"{spec.time_average_velocity(x, acc, inst.v)}",
        ),
    ]
    for name, text in (("the entry's y", E17_PERTURBED), ("the engine's minimal y", E17_ENGINE)):
        y = instance(e, text)
        changed = sum(p != q for p, q in zip(x, y.config, strict=True))
        result.facts += [
            (
                f"{name} = {text}: sites changed (<= A), rho(y) against gamma_1",
                "",
                f"{changed} <= {big_a}: {yes_no(changed <= big_a)}; "
                f"rho(y) = {spec.density(y.config)}, gamma_1 = {spec.gamma1(acc, inst.v)}",
            ),
            (
                f"{name} ultimately jammed (claim thm-4.2), V(y)",
                "yes",
                f"{yes_no(BY_ID['thm-4.2'].holds(y))}, "
                f"V = {spec.time_average_velocity(y.config, acc, inst.v)}",
            ),
        ]
    text, a = E17_EVIDENTLY
    small = instance(e, text, a)
    result.facts.append(
        (
            f"finding 1: the block {text} at a = {a} (N = 3, M = 2) 'evidently' ultimately "
            "jammed, V",
            f"yes, {common.lower_branch(small)}",
            f"{yes_no(common.ultimately_jammed(small))}, "
            f"{spec.time_average_velocity(small.config, small.a, small.v)}",
        )
    )
    return result


#: E30: the entry's witness (l, gamma) and its second instance.
E30_CASES = ((4, Fraction(3, 8)), (100, Fraction(2, 5)))


def printed_free(ell: int, gamma: Fraction) -> Config:
    """The proof of Theorem 3.1's recipe as printed: velocity 1 at the even sites
    0, 2, ..., [2 l gamma] of the period 2 l, holes elsewhere (the paper's reading)."""
    top = int(2 * ell * gamma)
    return tuple(Fraction(1) if i % 2 == 0 and i <= top else HOLE for i in range(2 * ell))


def compute_free_density(e: Example, search: Search) -> Result:
    """E30: the density the proof states, [2 l gamma]/(2 l), against the recipe's own."""
    from blank_traffic.spec.constructions import free

    result = Result()
    for ell, gamma in E30_CASES:
        x = printed_free(ell, gamma)
        top = int(2 * ell * gamma)
        sites = [i for i, xi in enumerate(x) if xi >= 0]
        listed = ", ".join(map(str, sites)) if len(sites) <= 3 else f"0, 2, ..., {sites[-1]}"
        shown = spec.render(x, e.a) if len(x) <= 16 else f"a ring of {len(x)} sites"
        result.facts += [
            (
                f"l = {ell}, gamma = {gamma}: [2 l gamma], the occupied even sites",
                "",
                f"{top}; {len(sites)} sites {listed} ({shown})",
            ),
            (
                f"l = {ell}, gamma = {gamma}: rho(x) = [2 l gamma]/(2 l)",
                str(Fraction(top, 2 * ell)),
                str(spec.density(x)),
            ),
        ]
    ell, gamma = E30_CASES[0]
    fixed = free(Fraction(int(2 * ell * gamma), 2 * ell), 2 * ell)
    result.facts.append(
        (
            f"the fix (spec.constructions.free) at l = {ell}: x, rho, V",
            "",
            f"{spec.render(fixed, e.a)}, {spec.density(fixed)}, "
            f"{spec.time_average_velocity(fixed, e.a, e.v)}",
        )
    )
    return result


#: E31: N = w M - 1 for these M (the witness for every M), and the band of N for M = 3.
E31_MS = (2, 3, 4, 5, 6)
E31_BAND_M = 4


def compute_block(e: Example, search: Search) -> Result:
    """E31: the block x of M particles at rest and N holes with gamma_1 < rho < gamma_2:
    ultimately jammed (the paper) or free; N = w M - 1 for several M."""
    from blank_traffic.spec.constructions import jammed

    inst = instance(e)
    x, acc = inst.config, inst.a
    rho, ww = spec.density(x), spec.w(0, acc)
    assert jammed(rho, len(x)) == x, "the input is the block of the proof"
    g1, g2 = spec.gamma1(acc, inst.v), spec.gamma2(inst.v)
    result = Result()
    result.facts += [
        (
            "rho = M/(N + M) in (gamma_1, gamma_2)",
            "",
            f"{rho} in ({g1}, {g2}): {yes_no(g1 < rho < g2)}",
        ),
        (
            "ultimately jammed (Lemma 3.3's condition)",
            "yes",
            yes_no(common.ultimately_jammed(inst)),
        ),
        (
            "V(x): the lower branch (1/rho - 1)/w (Lemma 3.3)",
            str(common.lower_branch(inst)),
            str(spec.time_average_velocity(x, acc, inst.v)),
        ),
    ]
    paper, computed = [], []
    for m_ in E31_MS:
        size = ww * m_ - 1 + m_
        block = Instance(jammed(Fraction(m_, size), size), acc, inst.v, "ring")
        paper.append(f"M = {m_}: {common.lower_branch(block)}")
        computed.append(f"M = {m_}: {spec.time_average_velocity(block.config, acc, inst.v)}")
    result.facts.append(("V of the block with N = w M - 1", ", ".join(paper), ", ".join(computed)))
    paper, computed = [], []
    for holes in range(1, ww * E31_BAND_M + 1):
        size = holes + E31_BAND_M
        rho_n = Fraction(E31_BAND_M, size)
        if not g1 < rho_n < g2:
            continue
        block = Instance(jammed(rho_n, size), acc, inst.v, "ring")
        paper.append(f"N = {holes}: {common.lower_branch(block)}")
        computed.append(f"N = {holes}: {spec.time_average_velocity(block.config, acc, inst.v)}")
    result.facts.append(
        (
            f"V of the block with M = {E31_BAND_M}, every N with gamma_1 < rho < gamma_2 "
            f"(w (M - 1) = {ww * (E31_BAND_M - 1)})",
            ", ".join(paper),
            ", ".join(computed),
        )
    )
    return result


COMPUTE: dict[str, Callable[[Example, Search], Result]] = {
    "orbit": compute_orbit,
    "signed": compute_signed,
    "jams": compute_jams,
    "fig4": compute_fig4,
    "theorem": compute_theorem,
    "growth": compute_growth,
    "collision": compute_collision,
    "single-site": compute_single_site,
    "fd": compute_fd,
    "gap": compute_gap,
    "count": compute_count,
    "num-part": compute_num_part,
    "life-cond": compute_life_cond,
    "ba-moves": compute_ba_moves,
    "one-change": compute_one_change,
    "full-ring": compute_full_ring,
    "constants": compute_constants,
    "free-density": compute_free_density,
    "block": compute_block,
}


def compute(example: Example, search: Search = unsearched) -> Result:
    """The paper's reading of ``example`` beside what the spec computes; ``search`` finds a
    claim's minimal counterexample (the exhaustive engine's, given by the face:
    ``blank_traffic.examples``; the paper runs no engine)."""
    return COMPUTE[example.kind](example, search)


# --- text ------------------------------------------------------------------------------------


def listing() -> list[str]:
    """One line per example: name, label, title."""
    width = max(len(e.name) for e in EXAMPLES)
    lines = [f"{e.name.ljust(width)}  {e.label:<13} {e.title}" for e in EXAMPLES]
    return [*lines, "", "show one: blank-traffic examples NAME"]


def wrap(text: str, indent: str, width: int = 96) -> list[str]:
    lines, line = [], indent
    for word in text.split():
        if len(line) + len(word) + 1 > width and line.strip():
            lines.append(line.rstrip())
            line = indent
        line += word + " "
    return [*lines, line.rstrip()] if line.strip() else lines


def show(example: Example, search: Search = unsearched) -> list[str]:
    """The example: quote, input, the paper's rows and the spec's side by side, the
    quantities, and the erratum where they differ (``search`` as in ``compute``)."""
    e, result = example, compute(example, search)
    lines = [f"{e.name}  ({e.label})  {e.title}", "", "the paper:"]
    lines += wrap(f'"{e.quote}"', "  ")
    setting = f"a = {e.a}, v = {e.v}, boundary {e.boundary}"
    lines += ["", f"input: {e.text}    ({setting}{', steps ' + str(e.steps) if e.steps else ''})"]
    if result.paper_rows or result.spec_rows:
        width = max([len("the paper"), *(len(r) for r in result.paper_rows)])
        lines += ["", f"  {'the paper'.ljust(width)}   {result.spec_heading}"]
        for t in range(max(len(result.paper_rows), len(result.spec_rows))):
            p = result.paper_rows[t] if t < len(result.paper_rows) else ""
            s = result.spec_rows[t] if t < len(result.spec_rows) else ""
            lines.append(f"  {p.ljust(width)}   {s}{'' if p == s else '   <- differs'}")
    if result.facts:
        lines.append("")
        for what, paper, computed in result.facts:
            lines += wrap(f"{what}:", "  ")
            if paper:
                lines.append(f"    paper: {paper}")
            differs = "" if not paper or paper == computed else "   <- differs"
            body = wrap(computed, " " * 11, 96 - len(differs))
            lines += [f"    spec:  {body[0].strip()}", *body[1:]]
            lines[-1] += differs
    if e.note:
        lines += [""] + wrap(f"note: {e.note}", "")
    if result.agrees:
        lines += ["", "the paper and the spec agree."]
    else:
        ref = f"docs/ERRATA.md {e.erratum}" if e.erratum else "docs/ERRATA.md"
        lines += ["", f"the paper and the spec differ: see {ref}."]
    return lines
