"""The witnesses of docs/ERRATA.md (and the counterexamples of proofs/manifest.json) as
data: each a configuration in the paper's notation, its a, v and boundary, and the erratum
it witnesses, in the comment's prefix (``E7.1: ...``).  The conformance vectors carry every
one of them (reference/vectors.py, tests/slow/test_reference_vectors.py); the worked examples
(``paper.examples``) put the paper's stated value beside the spec's for each erratum, and
tests/fast/test_errata.py replays them."""

from __future__ import annotations

from dataclasses import dataclass

from .figures import FIG2, FIG4_RIGHT, on_the_line


@dataclass(frozen=True)
class Witness:
    """One witness: ``text`` in the paper's notation (spec.parse), or ``site:velocity``
    pairs for the signed dynamics (``boundary`` "signed"); ``comment`` names the erratum."""

    text: str
    a: str
    v: str
    boundary: str  # "ring", "line" or "signed"
    comment: str


WITNESSES: tuple[Witness, ...] = (
    Witness(FIG2[1], "1/2", "1", "signed", "E1: Fig. 2, row 1 (-a at site 5)"),
    Witness(FIG2[0], "1/2", "1", "signed", "E2, E3: Fig. 2, row 0"),
    Witness(
        "0:0 1:-1/2",
        "1/2",
        "1",
        "signed",
        "E4: the literal floor puts two particles on one site",
    ),
    Witness("0:1 2:-1/2", "1/2", "1", "signed", "E4: signed-collision:literal counterexample"),
    Witness("0:0 4:-1", "1/2", "1", "signed", "E4: signed-adm-preservation:literal counterexample"),
    Witness(
        "0:1 6:-1",
        "1/2",
        "1",
        "signed",
        "E4: without the minus sign of (e:adm-cor2), velocity 2 > v",
    ),
    Witness(
        "-1:-1 0:1", "1", "1", "signed", "mass-conservation:signed: the constant 2 is attained"
    ),
    Witness(".1.a", "1/2", "1", "line", "E5: the footnote's .1.a -> ..01"),
    Witness("0.0", "1", "1", "line", "E6: Theorem 2.1 at a = 1"),
    Witness("0 . 0", "1", "1", "line", "E6: thm-2.1 counterexample"),
    Witness("0..0", "1/2", "1", "line", "E7.1: x_0 = 0 = 1 - 2a fails the strict <"),
    Witness("0.0", "1/3", "1", "line", "E7.2: (eq:life-time-h) skips its zero at a jump"),
    Witness(
        on_the_line(FIG4_RIGHT[1]),
        "1/2",
        "1",
        "line",
        "E7.3: Fig. 4, right panel, t = 1, unbracketed",
    ),
    Witness("2/3 . 2/3", "1/3", "1", "line", "E7.4: thm-2.1:a<1/2 counterexample"),
    Witness("a.0", "1/2", "1", "line", "E7.1: with <= in (eq:life-cond) this one fails"),
    Witness("0 . a", "1/2", "1", "line", "E7: thm-2.1:a<1 counterexample"),
    Witness("0 0 2/3", "1/3", "1", "line", "E8: a single-site basin needs k <= n"),
    Witness(". . . . . . . . . 0", "1/2", "1", "ring", "E9: rho = 1/10, FD = {1}, not {0, 1}"),
    Witness("0 . . . . 2", "1", "2", "line", "E10: the gap grows to 8 > 5 + w v after 3 steps"),
    Witness("3/4 2", "1", "2", "line", "E10: vel-lim counterexample"),
    Witness(". 0", "1/2", "1", "line", "E11: the basin has N = 2 sites, M = 1, w M + M = 3"),
    Witness("1", "1/2", "1", "line", "E12: N_p(x[0, 0]) = 1 but W = w(1) = 0"),
    Witness("1", "1", "1", "line", "mass-conservation:sharp: the footnote's constant 1"),
)
