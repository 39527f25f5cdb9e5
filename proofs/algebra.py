"""sympy checks: (eq:num-part), the branches of the fundamental diagram (e:00), and the
count in the proof of Theorem 4.1 (t:instability) set against (eq:life-time)."""

from __future__ import annotations

from fractions import Fraction

import sympy as sp
import z3
from blank_traffic.spec import parse

from .verdicts import PROVED, REFUTED, UNKNOWN, Budget, Outcome, solve
from .witness import line_example


def num_part(budget: Budget) -> Outcome:
    """(eq:num-part) N_p(x[k, m]) = ceil(W(x[k, m])/w) for k <= m, m the leader of a jam.

    With N = N_p(x[k, m-1]) and c = w(x_m), W = w N + c (eq:weight-seg) and
    N_p(x[k, m]) = N + 1.  sympy reduces ceil((w N + c)/w) to N + ceil(c/w); what is left,
    ceil(c/w) = 1, holds for 0 < c/w <= 1, i.e. 1 <= c <= w, which z3 proves from
    0 <= x_m < 1 and ceil(1/a) = w: 0 < (1 - x_m)/a <= 1/a (z3, with the quotients as
    real unknowns) and ceil is monotone.  (For a particle with x_m = 1, c = 0 and the
    identity fails; the proof of Theorem 2.1 applies it to a jam's leader only.)"""
    n, c, w = sp.symbols("N c w", integer=True, positive=True)
    reduced = sp.simplify(sp.ceiling((w * n + c) / w) - (n + 1))
    if sp.simplify(reduced - (sp.ceiling(c / w) - 1)) != 0:
        return Outcome(UNKNOWN)
    u, z, x, a = z3.Reals("u z x a")
    premises = [a > 0, 0 <= x, x < 1, u * a == 1 - x, z * a == 1]
    facts = premises + [z3.Not(z3.And(u > 0, u <= z))]
    result, _ = solve(budget, facts)
    if result != z3.unsat:
        return Outcome(UNKNOWN)
    y = z3.Real("y")
    ceil_y = -z3.ToInt(-y)
    result, _ = solve(budget, [y > 0, y <= 1, ceil_y != 1])
    return Outcome(PROVED if result == z3.unsat else UNKNOWN)


def fd_expressions() -> tuple[sp.Symbol, sp.Symbol, sp.Symbol, sp.Expr, sp.Expr, sp.Expr]:
    """(rho, v, s, lower branch, gamma_1, gamma_2) of (e:00) with w = 1 + s, s >= 0; the
    tests evaluate them against spec.fundamental_diagram, spec.gamma1 and spec.gamma2."""
    rho, v = sp.symbols("rho v", positive=True)
    s = sp.Symbol("s", nonnegative=True)
    w = 1 + s
    return rho, v, s, (1 / rho - 1) / w, 1 / (1 + w * v), 1 / (1 + v)


def fd_branches(budget: Budget) -> Outcome:
    """(e:00) and Lemma 3.1: the lower branch min{v, (1/rho - 1)/w} leaves the value v exactly
    at gamma_1 = 1/(1 + w v) (the unique root of (1/rho - 1)/w = v, the branch decreasing),
    where it meets the upper branch v, and the upper branch spans [gamma_1, gamma_2],
    gamma_2 = 1/(1 + v), a non-empty interval since w >= 1; for all real v > 0, w >= 1."""
    rho, v, s, lower, gamma1, gamma2 = fd_expressions()
    roots = sp.solve(sp.Eq(lower, v), rho)
    facts = [
        len(roots) == 1 and sp.simplify(roots[0] - gamma1) == 0,
        bool(sp.diff(lower, rho).is_negative),
        sp.simplify(lower.subs(rho, gamma1) - v) == 0,
        bool(sp.factor(sp.simplify(gamma2 - gamma1)).is_nonnegative),
    ]
    return Outcome(PROVED if all(facts) else UNKNOWN)


#: A jam led by a particle of velocity 0 whose basin by Theorem 2.1 is x[0, 1].
THM_4_1_WITNESS = (". 0", Fraction(1, 2), (1, 1))


def theorem_4_1_count(budget: Budget) -> Outcome:
    """The proof of Theorem 4.1 (t:instability): for the basin y[n - N + 1, n] of a jam
    whose leader has velocity 0, with M particles, N = W + [W/w] = w M + M.  Against
    (eq:life-time), m - k + 2 = W + ceil(W/w) with N = m - k + 1: W = w (M - 1) + w(0) = w M,
    so (eq:life-time) gives N = w M + M - 1.  sympy computes the difference of the two
    counts; the witness is a concrete basin found by spec.basin_by_theorem."""
    w, m_count = sp.symbols("w M", integer=True, positive=True)
    weight_ = w * m_count
    proof_count = weight_ + sp.floor(weight_ / w)
    life_time_count = weight_ + sp.ceiling(weight_ / w) - 1
    difference = sp.simplify(proof_count - life_time_count)
    if difference == 0:
        return Outcome(PROVED)
    config, a, jam = THM_4_1_WITNESS
    return Outcome(REFUTED, line_example(parse(config, a), a, 1, jam=jam))
