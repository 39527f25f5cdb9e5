"""The rows of the paper's figures and worked examples, as printed, typed once: the examples
(``paper.examples``), the conformance vectors (reference/vectors.py) and the tests read them
from here.  Notation of ``spec.notation``: a hole is ``.``, a velocity a multiple of a is
written ``a``, ``-a``, ``0``, ``1``, ...; Fig. 2 has one space-separated cell per site."""

from __future__ import annotations

#: Section 1 (s:intro): the period-6 example, its main period on a ring, a = 1/2, v = 1,
#: t = 0..3: "01..1. -> a.1..0 -> 1..1.0 -> .1..0a -> ...".
PERIOD6: tuple[str, ...] = ("01..1.", "a.1..0", "1..1.0", ".1..0a")

#: Fig. 2 (ex:model-dyn): the dynamics with velocities of both signs, a = 1/2, v = 1, rows
#: t = 0..6 as printed (sites 0..20).
FIG2: tuple[str, ...] = (
    "1 . . . . . -1 . 1 . 0 0 0 . 0 0 . . . . .",
    ". 1 . . . -a . . . 0 0 0 a . 0 a . . . . .",
    ". . 1 . . 0 . . . 0 0 0 1 . 0 1 . . . . .",
    ". . . 1 . a . . . 0 0 a . 0 a . 1 . . . .",
    ". . . . 0 1 . . . 0 0 1 . 0 1 . . 1 . . .",
    ". . . . a . 1 . . 0 a . 0 a . 1 . . 1 . .",
    ". . . . 1 . . 1 . 0 1 . 0 1 . . 1 . . 1 .",
)

#: Section 2, after (e:jam-def2): "in the configuration ...(a)...(0)...1...(00)1...(000a).1...
#: the jams are marked by parentheses" (the dots "..." read as three holes, the first as one).
JAM_EXAMPLE = ".a...0...1...001...000a.1"
JAM_EXAMPLE_MARKED = ".(a)...(0)...1...(00)1...(000a).1"

#: Fig. 4 (ex:BA-dyn), a = 1/2, v = 1: each panel's rows t = 0..4 as (the first site the row
#: shows, its cells), the basin of attraction in square brackets; blank cells are not shown.
FIG4_LEFT: tuple[tuple[int, str], ...] = (
    (0, "..[.1..0]"),
    (1, "..[.1.a]"),
    (2, "..[.0]"),
    (3, "..[a]"),
    (4, ".1"),
)
FIG4_RIGHT: tuple[tuple[int, str], ...] = (
    (0, ".0[...00]"),
    (1, "a.[..0a]"),
    (1, "1..[.0]"),
    (2, "1..[a]"),
    (3, "1.1"),
)

#: After Fig. 4: the right panel with velocity a (instead of 0) at its first particle.
FIG4_RIGHT_FASTER = ".a...00"

#: End of Section 4 (after Theorem 4.2), on the line window: free particles (velocity 1) on
#: the even sites, the one at the origin (site 24 of the window) set to velocity 0.
LINEAR_GROWTH = "1." * 12 + "0." + "1." * 4


def cells(row: str) -> str:
    """A Fig. 4 row without its brackets."""
    return row.replace("[", "").replace("]", "")


def on_the_line(row: tuple[int, str]) -> str:
    """A Fig. 4 row as a configuration from site 0: its first site's holes, then its cells
    without brackets (``FIG4_RIGHT[1]`` is ``.a...0a``)."""
    first, shown = row
    return "." * first + cells(shown)
