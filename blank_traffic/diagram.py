"""Space-time diagrams in the paper's notation, one state at a time.

Rows as in Fig. 2 (``.`` a hole, a particle by its velocity, ``a`` the acceleration); with
jams in parentheses as in the text of Section 2 (after (e:jam-def2)) and basins of attraction
in square brackets as in Fig. 4.  Every state comes from the spec (or from the engine, which
is tested equal to it); nothing here computes the dynamics, jams or basins itself.

Only the standard library, ``blank_traffic.spec`` and ``blank_traffic.support.rows`` (the
rows' tokens and marks) are imported at module level.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction

from blank_traffic import spec
from blank_traffic.spec import Config, ModelError, Particles
from blank_traffic.spec.model import accelerate_unchecked, check_admissible, shift

# the rows (re-exported: the command line draws with them)
from blank_traffic.support.rows import join, marks, tokens  # noqa: F401

#: From this many sites on, ``states`` steps on the engine when numpy is installed.
ENGINE_FROM = 20_000
#: Rows of a run are collected (to choose one separator and width for all of them) while
#: the diagram has at most this many cells; a longer run prints its rows as they come.
BUFFER_CELLS = 10_000
#: The readings of Theorem 2.1 the footer of --jams shows (docs/ERRATA.md, E7): as
#: printed, and corrected; --basin may draw any of spec.BASIN_CONDITIONS.
CONDITIONS = ("printed", "corrected")
BASIN_CHOICES = tuple(spec.BASIN_CONDITIONS)


def states(
    x: Config,
    a: Fraction,
    v: Fraction,
    steps: int,
    boundary: str,
    engine_from: int = ENGINE_FROM,
) -> Iterator[Config]:
    """x, Tx, ..., T^steps x (e:maps), one at a time: the states of ``spec.orbit`` without
    keeping them.  Large inputs step on the engine (``blank_traffic.impl``, tested equal to
    the spec) when numpy is installed."""
    if len(x) >= engine_from and _has_numpy():
        from blank_traffic import impl

        chain = impl.state(x, a, v, boundary)  # checks (e:adm-pos) with the spec's messages
        yield tuple(x)
        for _ in range(steps):
            yield chain.run(1).to_config()
        return
    state = check_admissible(x, v, boundary)
    yield state
    for _ in range(steps):
        state = accelerate_unchecked(shift(state, boundary), a, v, boundary)
        yield state


def signed_states(
    particles: Particles, a: Fraction, v: Fraction, steps: int, reading: str
) -> Iterator[Particles]:
    """The signed dynamics of Section 1 ((e:dyn-adm1)-(e:adm-cor2), ``spec.signed_step``)
    under ``reading``, one state at a time.  A state the reading leaves inadmissible is
    yielded, and the next step raises ``NotAdmissible`` (docs/ERRATA.md, E3, E4)."""
    state = particles
    if not spec.signed_admissible(state, v):
        spec.signed_step(state, a, v, reading)  # raises NotAdmissible naming the site
    yield state
    for _ in range(steps):
        state = spec.signed_step(state, a, v, reading)
        yield state


def _has_numpy() -> bool:
    try:
        import numpy  # noqa: F401
    except ImportError:
        return False
    return True


# --- jams and basins ----------------------------------------------------------------------


def theorem_applies(a: Fraction, v: Fraction, boundary: str) -> bool:
    """Theorem 2.1's hypotheses v = 1, a <= 1, and Section 2's jams on the line."""
    return v == 1 and a <= 1 and boundary == "line"


def basin(x: Config, n: int, m: int, a: Fraction, cond: str) -> int | None:
    """The first site k of BA(x[n, m]) by Theorem 2.1 under the reading ``cond`` (a name in
    spec.BASIN_CONDITIONS: "printed", None for k = -infinity; "corrected", docs/ERRATA.md
    E7; "shifted").  The one call site of the theorem here."""
    return spec.basin_by_theorem(x, n, m, a, cond)


def basin_weight(x: Config, n: int, m: int, a: Fraction, cond: str) -> int:
    """W(BA(x[n, m])) under ``cond``: the life-time Theorem 2.1 predicts (e:life-time)."""
    return spec.lifetime_by_theorem(x, n, m, a, cond)


@dataclass(frozen=True)
class JamReport:
    """What the footer of ``simulate --jams`` says about one jam J = x[n, m] of a state."""

    n: int
    m: int
    lifetime: int | None  # by the dynamics (e:life-def, read as in docs/ERRATA.md E5)
    basins: dict[str, int | None]  # cond -> k of Theorem 2.1
    weights: dict[str, int]  # cond -> W(x[k, m]) (k = -infinity: the left tail, W(x[0, m]))
    joining: tuple[int, ...]  # initial sites of the particles that ever belong to J(t)

    def as_json(self) -> dict[str, object]:
        return {
            "n": self.n,
            "m": self.m,
            "lifetime": self.lifetime,
            "basin": dict(self.basins),
            "basin_weight": dict(self.weights),
            "joining_sites": list(self.joining),
        }


def jam_reports(x: Config, a: Fraction, v: Fraction, boundary: str) -> list[JamReport]:
    """Every jam of ``x`` with its life-time, its basin by Theorem 2.1 (printed and corrected)
    and the particles that join it.  Life-times and basins are the spec's on the line;
    on a ring, and outside Theorem 2.1's hypotheses, only what is defined is given."""
    reports = []
    for n, m in spec.jams(x, boundary):
        if boundary != "line":
            reports.append(JamReport(n, m, None, {}, {}, ()))
            continue
        life = spec.lifetime(x, n, m, a, v)
        basins: dict[str, int | None] = {}
        weights: dict[str, int] = {}
        joining: tuple[int, ...] = ()
        if theorem_applies(a, v, boundary):
            for cond in CONDITIONS:
                basins[cond] = basin(x, n, m, a, cond)
                weights[cond] = basin_weight(x, n, m, a, cond)
            joining = spec.basin_by_dynamics(x, n, m, a, v)
        reports.append(JamReport(n, m, life, basins, weights, joining))
    return reports


def footer(reports: Sequence[JamReport], a: Fraction, v: Fraction, boundary: str) -> list[str]:
    """The lines printed under a diagram drawn with ``--jams``: the jams of the first row."""
    if not reports:
        return ["no jams at t = 0 (e:jam-def1)-(e:jam-def2)"]
    lines = [f"jams at t = 0 ({len(reports)}), (e:jam-def1)-(e:jam-def2):"]
    for r in reports:
        head = f"  J = x[{r.n}, {r.m}]"
        if boundary != "line":
            lines.append(
                f"{head}  (life-times and basins are defined on the line; --boundary line)"
            )
            continue
        life = "longer than any horizon (v < 1)" if r.lifetime is None else str(r.lifetime)
        lines.append(f"{head}  life-time {life}")
        if not r.basins:
            lines.append("    Theorem 2.1 assumes v = 1 and a <= 1; no basin given")
            continue
        for cond in CONDITIONS:
            k = r.basins[cond]
            segment = "the left tail (k = -infinity)" if k is None else f"x[{k}, {r.m}]"
            mark = "" if r.weights[cond] == r.lifetime else "  != life-time (docs/ERRATA.md E6-E7)"
            lines.append(
                f"    Theorem 2.1 {cond + ':':<10} BA = {segment}, W = {r.weights[cond]}{mark}"
            )
        lines.append(f"    particles that join J(t): initial sites {list(r.joining)}")
    return lines


# --- rows ------------------------------------------------------------------------------------


def parse(text: str, a: Fraction) -> Config:
    """``spec.parse(text, a)``, reading each distinct token once (the spec reads a site by
    its token alone); on any error the spec's own message, which names the site."""
    from blank_traffic.spec.notation import tokens as cells

    values: dict[str, Fraction] = {}
    out = []
    try:
        for cell in cells(text):
            value = values.get(cell)
            if value is None:
                value = values[cell] = spec.parse(cell + " .", a)[0]  # spaced: one token
            out.append(value)
    except ModelError:
        return spec.parse(text, a)
    return tuple(out)


def signed_tokens(particles: Particles, a: Fraction, start: int, stop: int) -> list[str]:
    """Sites start..stop-1 of a signed configuration in the paper's notation (Fig. 2)."""
    if stop <= start:
        return []
    return spec.render_signed(particles, a, start, stop, " ").split(" ")


@dataclass
class Layout:
    """The separator and width shared by the rows of one diagram."""

    compact: bool
    width: int


def layout(rows: Iterable[Sequence[str]]) -> Layout:
    """One separator for the whole diagram: compact when every token is one character."""
    widest, compact = 0, True
    for row in rows:
        widest = max(widest, len(row))
        compact = compact and all(len(t) == 1 for t in row)
    return Layout(compact, widest)
