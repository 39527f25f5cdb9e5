"""The finite-ring laws of docs/RING-LAWS.md as formulas: which values of V a ring of L
sites with m particles can reach (Law 1 for v = 1, Law 3 for v = 2, 3) and where every
downward path returns (Law 2).  The registry's ring-level claims (``search.ring_laws``)
check them against every ring of a size; ``experiments.figures`` draws them."""

from __future__ import annotations

from fractions import Fraction

from blank_traffic.spec import w as spec_w

F = Fraction


def whole_w(a: Fraction) -> int:
    """w = ceil(1/a) (Fig. 1), the spec's w(0) (e:weight)."""
    return spec_w(0, a)


def has_lower(length: int, m: int, a: Fraction, slack: int = 0) -> bool:
    """A ring of ``length`` sites with m particles has a state with V < 1 (v = 1):
    N <= w (m - 1), N = length - m (``slack`` > 0 is a sensitivity variant)."""
    return length - m <= whole_w(a) * (m - 1) + slack


def has_upper(length: int, m: int, v: int = 1, slack: int = 0) -> bool:
    """A ring of ``length`` sites with m particles has a state with V = v: (v + 1) m <= L."""
    return (v + 1) * m <= length + slack


def fd_ring(length: int, m: int, a: Fraction, variant: str = "") -> set[Fraction]:
    """The finite-L fundamental diagram at m particles, v = 1 (``ring-fd``).  ``variant``:
    "lower+1" (the lower-branch bound one hole looser) or "upper+1" (2m <= L + 1), the
    sensitivity variants the search must refute."""
    n = length - m
    out = set()
    if has_lower(length, m, a, 1 if variant == "lower+1" else 0):
        out.add(F(n, whole_w(a) * m))
    if has_upper(length, m, 1, 1 if variant == "upper+1" else 0):
        out.add(F(1))
    return out


def return_count(length: int, a: Fraction) -> int:
    """The particle count at which every downward path returns to V = 1 (v = 1): the
    largest m with no lower-branch state, floor((L + w - 1)/(w + 1))."""
    w = whole_w(a)
    return (length + w - 1) // (w + 1)


def ramp(m: int, a: Fraction, v: int, k: int) -> int:
    """D_k(m) = sum_{s=1}^{wm-1} [min{s a, v - k}]: the sites a particle leaving a jam at
    rest gains over speed k while the m particles of the jam leave, one per w steps."""
    return sum(int(min(s * a, F(v - k))) for s in range(1, whole_w(a) * m))


def atlas_ring(length: int, m: int, a: Fraction, v: int, slack: int = 0) -> set[Fraction]:
    """The ``ring-atlas`` set of V at m particles (``slack`` > 0: each D_k one looser, the
    sensitivity variant)."""
    n, w = length - m, whole_w(a)
    out = {
        k + F(n - k * m, w * m) for k in range(v) if k * m <= n <= k * m + ramp(m, a, v, k) + slack
    }
    if n >= v * m:
        out.add(F(v))
    return out
