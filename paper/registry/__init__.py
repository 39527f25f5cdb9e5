"""Every claim of the paper that has a finite form, as data (issue 8, section 1).

Finite forms (docs/CLAIMS.md repeats them per claim):

- ``ring``: the configuration is one period of a space-periodic configuration of Z (the
  paper's numerics, footnote on space periodic configurations); densities are exact and the
  orbit is eventually periodic, so limits in time are read on the eventual cycle.
- ``line``: the configuration is the window of Z from site 0, every other site a hole; a
  jam's life-time and basin are then finite and computed by the spec.
- "ultimately jammed" on a ring (Section 3), the paper's definition: some jam of x itself
  (t = 0, spec.jams on the ring) has an infinite life-time, J(t) tracked on the ring as
  spec.jam_history tracks it on the line (docs/ERRATA.md E5); its copies in every period of
  space are then jams with infinite BA arbitrarily far to the right.  It is decided from the
  jams' life-times (``ring_lifetime``: the pair (phase of the eventual cycle, leading site)
  repeats within t0 + P L steps), never from V(x), so Theorem 3.1 (b) is not "V = 1 implies
  V = 1" (issue 18).  (On every v = 1 ring searched it agrees with "some state of the
  eventual cycle has a jam" and with V(x) < 1: tests/slow/test_search_sensitivity.py.)  A
  space-periodic ultimately jammed configuration is regular (the footnote after
  (e:def-reg-holes)), so Reg(x) = 0 in every ring finite form.
- The full ring (rho = 1, no hole) has no jam at all (e:jam-def2) and V = 0: Section 3-4 ring
  claims include it (it refutes Theorem 3.1 (b) as printed, docs/ERRATA.md E16) or say in
  their domain (``Domain.excluded``) that they leave it out and why.

Predicates are written with the spec only.  Theorem 2.1's three readings (printed, shifted
condition, corrected) come from ``common.basin``.

One module per section of the paper (``section1`` ... ``section4``), each with its claims
and their sensitivity variants; ``common`` holds what they share.  ``CLAIMS`` lists them in
``ORDER``, the order of docs/CLAIMS.md and the manifests.  (Our own ring laws are claims of
the engines, not of the paper: search/registry.py adds them, search/ring_laws.py.)
"""

from __future__ import annotations

from collections.abc import Callable

from blank_traffic.paper.claims import Claim, Instance, Variant

from . import section1, section2, section3, section4

#: The claims' order (docs/CLAIMS.md, the manifests); every claim of every section, once.
ORDER: tuple[str, ...] = (
    "adm-preservation",
    "order-and-collision",
    "mass-conservation",
    "mass-conservation:sharp",
    "vel-lim",
    "vel-lim-corrected",
    "num-part",
    "thm-2.1",
    "thm-2.1-shifted-cond",
    "thm-2.1-corrected",
    "jam-one-change",
    "jam-one-change:strict",
    "ba-first-hole",
    "ba-shift:printed",
    "ba-weight:printed",
    "ba-weight:corrected",
    "life-cond-automatic",
    "leader-once-per-w",
    "hole-per",
    "a>=v:no-growth",
    "a>=v:only-free",
    "fd",
    "ub-free",
    "vel-jammed",
    "nec-in-many-jams",
    "thm-3.1a",
    "thm-3.1b",
    "thm-3.1c",
    "thm-3.1d",
    "thm-3.1b:holes",
    "lemma-3.8",
    "thm-4.1-count",
    "thm-4.1",
    "thm-4.2",
    "jam-growth",
    "signed-nonnegative:figure",
    "signed-nonnegative:literal",
    "signed-adm-preservation:figure",
    "signed-adm-preservation:literal",
    "mass-conservation:signed",
)
_SECTIONS = (section1, section2, section3, section4)
_ALL: dict[str, Claim] = {c.id: c for s in _SECTIONS for c in s.CLAIMS}
if sorted(_ALL) != sorted(ORDER) or len(_ALL) != sum(len(s.CLAIMS) for s in _SECTIONS):
    # a claim added to a section and not to ORDER, or one id twice
    raise AssertionError(f"ORDER and the sections' claims differ: {set(_ALL) ^ set(ORDER)}")

CLAIMS: tuple[Claim, ...] = tuple(_ALL[i] for i in ORDER)
BY_ID: dict[str, Claim] = {c.id: c for c in CLAIMS}

#: claim id -> (nonvacuous, variant), every section's.
SENSITIVITY: dict[str, tuple[Callable[[Instance], bool], Variant]] = {
    k: v for s in _SECTIONS for k, v in s.SENSITIVITY.items()
}

#: Statements with no finite form, and why (docs/CLAIMS.md lists them).
NO_FINITE_FORM: tuple[tuple[str, str], ...] = (
    (
        "Lemma 3.4 (l:reg-necessity) and Corollary 3.5",
        "they need Reg(x) > 0, i.e. defects growing linearly along infinitely many holes; every "
        "space-periodic configuration is regular and a finite window has no infinite life-time "
        "jam, so no finite configuration satisfies the hypothesis",
    ),
    (
        "Lemma 3.7 (l:reg-prop) (a)-(c)",
        "Reg-bar(x) = limsup |G_k|/m_k over infinitely many gaps between infinite life-time jams; "
        "on a ring |G_k| is bounded while m_k grows, so Reg-bar = Reg = 0 and (a)-(c) hold "
        "trivially; a finite window has no infinite life-time jam",
    ),
    (
        "Lemma 4.1 (l:reg-density)",
        "a limit along the blocks of an infinite configuration with a density; on a ring block "
        "lengths are bounded (the limit is 0 trivially) and no finite window can contradict a "
        "limit",
    ),
    (
        "Lemma 3.6 (l:nec-in-many-jams), first part ('is a necessary one')",
        "a statement about which hypotheses a proof needs, not about configurations",
    ),
    (
        "Lemma 3.8 (l:01--10), its conclusion rho_- = 0, rho_+ = 1, V_- = 0, V_+ = 1",
        "lower and upper limits along blocks of lengths w^(n_k), the fourth block already has "
        "w^(1 + w + w^(1+w)) sites; the construction's jam claim is checked (lemma-3.8)",
    ),
    (
        "Appendix (a), (b) on the segments I_i(t)",
        "the segments lie between jams with infinite life-times; on the line every jam dissolves "
        "and the spec tracks jams J(t) on the line only (spec.jam_history), so there is no jam "
        "J_i(t) on a ring to follow",
    ),
    (
        "Lemma 2.1 (l:inv-den), rho_pm(T x) = rho_pm(x)",
        "a limit of densities of x[1, n]; its finite content is (eq:mass-cons), checked as "
        "mass-conservation",
    ),
)
