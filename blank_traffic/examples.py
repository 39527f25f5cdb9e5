"""The paper's worked examples, by name: each with the paper's label, its own text quoted,
the input, and what the paper reads off it; ``compute`` puts the spec's answer beside it
and names the erratum (docs/ERRATA.md) where the two differ.

``blank-traffic examples`` lists them; ``blank-traffic examples NAME`` shows one.  Every
number on the spec's side comes from ``blank_traffic.spec`` (Theorem 2.1's basins through
``blank_traffic.diagram.basin``, the one call site of the theorem).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from math import ceil

from blank_traffic import diagram, spec
from blank_traffic.spec import HOLE, Config, ModelError
from blank_traffic.spec.jams import basin_by_equation

HALF = "1/2"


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


FIG2 = (
    "1 . . . . . -1 . 1 . 0 0 0 . 0 0 . . . . .",
    ". 1 . . . -a . . . 0 0 0 a . 0 a . . . . .",
    ". . 1 . . 0 . . . 0 0 0 1 . 0 1 . . . . .",
    ". . . 1 . a . . . 0 0 a . 0 a . 1 . . . .",
    ". . . . 0 1 . . . 0 0 1 . 0 1 . . 1 . . .",
    ". . . . a . 1 . . 0 a . 0 a . 1 . . 1 . .",
    ". . . . 1 . . 1 . 0 1 . 0 1 . . 1 . . 1 .",
)

EXAMPLES: tuple[Example, ...] = (
    Example(
        "intro-period6",
        "s:intro",
        "the Introduction's period-6 example: V^space fluctuates",
        "choose a space periodic configuration with the spatial period of length 6 consisting "
        "of the periodically repeating pattern [01..1.]. Considering the dynamics with a=1/2, "
        "v=1 of only the main period of the configuration we get: 01..1. -> a.1..0 -> 1..1.0 "
        "-> .1..0a -> ...",
        "01..1.",
        HALF,
        "orbit",
        steps=3,
        boundary="ring",
        paper_rows=("01..1.", "a.1..0", "1..1.0", ".1..0a"),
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
        ".a...0...1...001...000a.1",
        HALF,
        "jams",
        paper_rows=(".(a)...(0)...1...(00)1...(000a).1",),
        note="the paper's dots '...' read as three holes, the first one as one",
    ),
    Example(
        "fig4-left",
        "ex:BA-dyn",
        "Fig. 4 (left): a basin in brackets, moving right as the jam goes",
        "Dynamics of basins of attraction whose boundaries are marked by square brackets. "
        "(a = 1/2, v = 1)",
        "...1..0",
        HALF,
        "fig4",
        steps=4,
        jam=(6, 6),
        paper_rows=("..[.1..0]", "..[.1.a]", "..[.0]", "..[a]", ".1"),
        offsets=(0, 1, 2, 3, 4),
    ),
    Example(
        "fig4-right",
        "ex:BA-dyn",
        "Fig. 4 (right): (eq:life-cond) excludes a particle too slow to join",
        "the right panel demonstrates the reason of the inequalities (eq:life-cond), which "
        "exclude too slow particles that cannot join the jam.",
        ".0...00",
        HALF,
        "fig4",
        steps=4,
        jam=(5, 6),
        paper_rows=(".0[...00]", "a.[..0a]", "1..[.0]", "1..[a]", "1.1"),
        offsets=(0, 1, 1, 2, 3),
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
        ".a...00",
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
        "1." * 12 + "0." + "1." * 4,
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
        ".a...0a",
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
    return diagram.basin(x, n, m, acc, cond), diagram.basin_weight(x, n, m, acc, cond)


def compute_orbit(e: Example) -> Result:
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


def compute_signed(e: Example) -> Result:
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
    opening, closing = diagram.marks(x, found, None)
    return diagram.join(diagram.tokens(x, Fraction(a), len(x)), True, opening, closing)


def compute_jams(e: Example) -> Result:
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
    cells = diagram.tokens(tuple(state[first : first + size]), Fraction(a), size)
    opening = {k - first: "["}
    closing = {m - first: "]"}
    return diagram.join(cells, True, opening, closing)


def compute_fig4(e: Example) -> Result:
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
                diagram.join(
                    diagram.tokens(state[first : first + size], Fraction(e.a), size), True, {}, {}
                )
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


def compute_theorem(e: Example) -> Result:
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


def compute_growth(e: Example) -> Result:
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


def compute_collision(e: Example) -> Result:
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


def compute_single_site(e: Example) -> Result:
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


def compute_fd(e: Example) -> Result:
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


def compute_gap(e: Example) -> Result:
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


def compute_count(e: Example) -> Result:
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


def compute_num_part(e: Example) -> Result:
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


COMPUTE: dict[str, Callable[[Example], Result]] = {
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
}


def compute(example: Example) -> Result:
    """The paper's reading of ``example`` beside what the spec computes."""
    return COMPUTE[example.kind](example)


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


def show(example: Example) -> list[str]:
    """The example: quote, input, the paper's rows and the spec's side by side, the
    quantities, and the erratum where they differ."""
    e, result = example, compute(example)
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
