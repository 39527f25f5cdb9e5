"""z3 encodings of sigma, A, T (e:maps) and of the signed rules (e:dyn-adm1)-(e:adm-cor2).

A *window of particles* is a list of (site, velocity) pairs in increasing site order,
sites z3 integers (or ints), velocities z3 reals: the particle representation of a
configuration on the line whose other sites are holes.  Each function mirrors one spec
function line by line; tests/fast/test_proofs_encode.py evaluates every encoding at random
concrete inputs and compares with the spec exactly (Fractions against z3 rationals).

Integer parts are written without ``ToInt``: a velocity known to lie in [-v, v], v a
whole number, has floor(z) = #{j in 1..v : z >= j} - #{j in 0..v-1 : z < -j}.  This keeps
every query in linear real arithmetic; the callers state the bound |z| <= v as a premise.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import z3
from blank_traffic.spec import Rules
from blank_traffic.spec.signed import rules_of

#: Particles in site order: (site, velocity), a z3 integer and a z3 real each.
Window = list[tuple[z3.ArithRef, z3.ArithRef]]


def real(value: int | Fraction | str) -> z3.ArithRef:
    """A z3 real constant equal to the exact rational ``value``."""
    q = Fraction(value)
    return z3.RealVal(f"{q.numerator}/{q.denominator}")


def as_fraction(expr: z3.ExprRef) -> Fraction:
    """A closed z3 arithmetic term (or model value) as an exact Fraction."""
    value = z3.simplify(expr)
    if z3.is_int_value(value):
        return Fraction(value.as_long())
    if z3.is_rational_value(value):
        return Fraction(value.numerator_as_long(), value.denominator_as_long())
    raise ValueError(f"not a closed rational term: {value}")


def zmin(*terms: z3.ArithRef) -> z3.ArithRef:
    """min of the terms, as nested z3 If."""
    out = terms[0]
    for t in terms[1:]:
        out = z3.If(t < out, t, out)
    return out


def zmax(*terms: z3.ArithRef) -> z3.ArithRef:
    """max of the terms, as nested z3 If."""
    out = terms[0]
    for t in terms[1:]:
        out = z3.If(t > out, t, out)
    return out


def count(conditions: Sequence[z3.BoolRef]) -> z3.ArithRef:
    """The number of true conditions, as a z3 integer."""
    return z3.Sum([z3.If(c, 1, 0) for c in conditions]) if conditions else z3.IntVal(0)


def floor_bounded(z: z3.ArithRef, v: int) -> z3.ArithRef:
    """[z] := max{n : n <= z} (Section 1) for -v <= z <= v."""
    up = [z >= j for j in range(1, v + 1)]
    down = [z < -j for j in range(v)]
    return count(up) - count(down)


def trunc_bounded(z: z3.ArithRef, v: int) -> z3.ArithRef:
    """Truncation towards zero for -v <= z <= v (the "figure" reading of [z])."""
    up = [z >= j for j in range(1, v + 1)]
    down = [z <= -j for j in range(1, v + 1)]
    return count(up) - count(down)


def ceil_weight(z: z3.ArithRef, a: z3.ArithRef, w_max: int) -> z3.ArithRef:
    """(e:weight) w(z) = ceil((1 - z)/a) for 0 <= z <= 1 when ceil(1/a) <= w_max: the least
    j in 0..w_max with 1 - z <= j a (linear in z and a for each fixed j)."""
    out: z3.ArithRef = z3.IntVal(w_max)
    for j in range(w_max - 1, -1, -1):
        out = z3.If(1 - z <= j * a, j, out)
    return out


# --- Section 1, nonnegative velocities: (e:adm-pos) and T = A o sigma (e:maps) -----------


def adm_pos(window: Window, v: z3.ArithRef | int) -> z3.BoolRef:
    """(e:adm-pos) for a window of particles on the line: sites increase, 0 <= x_i <= v,
    and i_- + x_{i_-} < i_+ for every pair of neighbours."""
    facts: list[z3.BoolRef] = [z3.And(0 <= x, x <= v) for _, x in window]
    for (i, x), (j, _) in zip(window, window[1:], strict=False):
        facts += [i < j, i + x < j]
    return z3.And(facts)


def sigma_sites(window: Window, v: int) -> list[z3.ArithRef]:
    """(e:maps) sigma: each particle moves from i to i + [x_i] and keeps its velocity."""
    return [i + floor_bounded(x, v) for i, x in window]


def accelerate_window(window: Window, a: z3.ArithRef, v: z3.ArithRef | int) -> Window:
    """(e:maps) A: x_i -> min{x_i + a, i_+ - i - 1, v}; the last particle on the line has no
    i_+ (spec: the room is v)."""
    top = real(v) if isinstance(v, int) else v
    out: Window = []
    for k, (i, x) in enumerate(window):
        if k + 1 < len(window):
            out.append((i, zmin(x + a, z3.ToReal(window[k + 1][0] - i - 1), top)))
        else:
            out.append((i, zmin(x + a, top)))
    return out


def step_window(window: Window, a: z3.ArithRef, v: int) -> Window:
    """(e:maps) T = A o sigma on the line (spec.step with boundary "line")."""
    moved = list(zip(sigma_sites(window, v), [x for _, x in window], strict=True))
    return accelerate_window(moved, a, v)


# --- Section 1, signed velocities: (e:adm), (e:dyn-adm1)-(e:adm-cor2) ---------------------


def pair_admissible(
    left: tuple[z3.ArithRef, z3.ArithRef], right: tuple[z3.ArithRef, z3.ArithRef]
) -> z3.BoolRef:
    """(e:adm) for neighbours i_- < i_+: i_+ - i_- > max{0, x_-, -x_+, x_- - x_+}."""
    (i, xl), (j, xr) = left, right
    return z3.And(j - i > 0, j - i > xl, j - i > -xr, j - i > xl - xr)


def signed_adm(window: Window, v: int) -> z3.BoolRef:
    """(e:adm) on a window of signed particles, with |x_i| <= v (spec.signed_admissible)."""
    facts: list[z3.BoolRef] = [z3.And(-v <= x, x <= v) for _, x in window]
    facts += [pair_admissible(p, q) for p, q in zip(window, window[1:], strict=False)]
    return z3.And(facts)


def signed_step_window(window: Window, a: z3.ArithRef, v: int, reading: str | Rules) -> Window:
    """(e:dyn-adm1)-(e:adm-cor2) under ``reading`` (spec.signed_step), simultaneously."""
    rules = rules_of(reading)
    part = trunc_bounded if rules.truncate else floor_bounded
    sites = [i + part(x, v) for i, x in window]  # (e:dyn-adm1)
    vel = [zmin(x + a, real(v)) for _, x in window]  # (e:dyn-adm2)
    vel = correct_forward(sites, vel, rules)  # (e:adm-cor1)
    vel = correct_backward(sites, vel, rules)  # (e:adm-cor2)
    return list(zip(sites, vel, strict=True))


def correct_forward(
    sites: list[z3.ArithRef], vel: list[z3.ArithRef], rules: Rules
) -> list[z3.ArithRef]:
    """(e:adm-cor1) x_i -> min{x_i, i_+ - i_- - 1}, where (e:adm) fails or everywhere."""
    out = list(vel)
    for k in range(len(sites) - 1):
        fixed = zmin(vel[k], z3.ToReal(sites[k + 1] - sites[k] - 1))
        if rules.correct_always:
            out[k] = fixed
        else:
            ok = pair_admissible((sites[k], vel[k]), (sites[k + 1], vel[k + 1]))
            out[k] = z3.If(ok, vel[k], fixed)
    return out


def correct_backward(
    sites: list[z3.ArithRef], vel: list[z3.ArithRef], rules: Rules
) -> list[z3.ArithRef]:
    """(e:adm-cor2) for negative x_i: max{x_i, +-(i - (i-1)_- - 1 - max{0, x_{(i-1)_-}})}."""
    out = list(vel)
    for k in range(1, len(sites)):
        room = z3.ToReal(sites[k] - sites[k - 1] - 1) - zmax(real(0), vel[k - 1])
        bound = -room if rules.negate_cor2 else room
        out[k] = z3.If(vel[k] < 0, zmax(vel[k], bound), vel[k])
    return out


# --- symbolic windows and models -----------------------------------------------------------


def fresh_window(size: int, prefix: str = "p") -> Window:
    """``size`` particles with symbolic integer sites and real velocities."""
    return [(z3.Int(f"{prefix}{k}_site"), z3.Real(f"{prefix}{k}_vel")) for k in range(size)]


def concrete_window(particles: Sequence[tuple[int, Fraction]]) -> Window:
    """Concrete (site, velocity) pairs as a window of z3 constants."""
    return [(z3.IntVal(i), real(x)) for i, x in particles]


def evaluate(window: Window, model: z3.ModelRef | None = None) -> list[tuple[int, Fraction]]:
    """The window as exact (site, velocity) pairs, in a model or as closed terms."""
    out = []
    for i, x in window:
        si = model.eval(i, model_completion=True) if model is not None else i
        xi = model.eval(x, model_completion=True) if model is not None else x
        out.append((int(as_fraction(si)), as_fraction(xi)))
    return out
