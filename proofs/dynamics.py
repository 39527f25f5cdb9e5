"""z3 checks of Section 1 and Lemmas 2.1-2.2: admissibility (e:adm-pos), (e:adm) under T and
the signed rules, order and collisions, (eq:mass-cons), and the bound of Lemma 2.2.

Locality.  A configuration on Z may be infinite, but every statement here is about one
particle or one pair of neighbours, and the result of one step there depends on a
bounded number of consecutive particles (each docstring says which).  Every such window
of particles, with its neighbours absent or present, is itself a finite configuration on
the line with the same result at the pair in question; so checking all finite windows of
that many particles, with symbolic integer sites and symbolic real velocities, decides the
statement on all of Z.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import product

import z3

from . import encode as enc
from .verdicts import BOUNDED, PROVED, Budget, Outcome, search
from .witness import line_config, line_example, signed_example

VS = (1, 2, 3)


def nonneg_witness(win: enc.Window, model: z3.ModelRef, a: z3.ArithRef, v: int, **extra):
    """The window of a model as a line configuration from site 0 (T commutes with shifts)."""
    parts = enc.evaluate(win, model)
    first = parts[0][0]
    acc = enc.as_fraction(model.eval(a, model_completion=True))
    return line_example(line_config([(i - first, x) for i, x in parts]), acc, v, **extra)


def window_witness(case: tuple[int, int], model: z3.ModelRef):
    v, size = case
    return nonneg_witness(enc.fresh_window(size), model, z3.Real("a"), v)


def adm_preservation(budget: Budget) -> Outcome:
    """(e:adm-pos) is preserved by T = A o sigma (e:maps), for all real a > 0.

    Window: at a pair of neighbours i < i_+ of x, the images j = i + [x_i] < j_+ are
    neighbours of Tx (order-and-collision), and (Tx)_j = min{x_i + a, j_+ - j - 1, v}
    depends on i, x_i, i_+, x_{i_+} alone: two particles decide (e:adm-pos) between j and
    j_+ and 0 <= (Tx)_j <= v; one decides it for a last particle on the line.  Windows of
    1-3 particles are checked, all sites and gaps symbolic."""

    def query(case: tuple[int, int]) -> list[z3.BoolRef]:
        v, size = case
        win, a = enc.fresh_window(size), z3.Real("a")
        return [a > 0, enc.adm_pos(win, v), z3.Not(enc.adm_pos(enc.step_window(win, a, v), v))]

    cases = list(product(VS, (1, 2, 3)))
    return search(budget, cases, query, window_witness, PROVED)


def order_and_collision(budget: Budget) -> Outcome:
    """sigma (e:maps) keeps the order of neighbours strictly, so it never puts two particles
    on one site: i + x_i < i_+ and x_{i_+} >= 0 give i + [x_i] < i_+ + [x_{i_+}].
    Window: the two neighbours; strict monotonicity on every pair of neighbours is
    injectivity and order on all of Z."""

    def query(case: tuple[int, int]) -> list[z3.BoolRef]:
        v, size = case
        win, a = enc.fresh_window(size), z3.Real("a")
        new = enc.sigma_sites(win, v)
        return [a > 0, enc.adm_pos(win, v), z3.Not(new[0] < new[1])]

    return search(budget, [(v, 2) for v in VS], query, window_witness, PROVED)


def signed_cases(max_size: int) -> list[tuple[int, int, bool]]:
    """(v, window size, nice): small witnesses first; a "nice" query asks for sites from 0,
    velocities in halves and a in {1/2, 1} before the general one."""
    return [
        (v, size, nice) for v in VS for size in range(1, max_size + 1) for nice in (True, False)
    ]


def nice_facts(win: enc.Window, a: z3.ArithRef) -> list[z3.BoolRef]:
    facts: list[z3.BoolRef] = [win[0][0] == 0, z3.Or(a == enc.real(Fraction(1, 2)), a == 1)]
    for k, (_, x) in enumerate(win):
        half = z3.Int(f"half{k}")
        facts.append(x == z3.ToReal(half) / 2)
    return facts


def signed_query(reading: str | enc.Rules, claim: str):
    def query(case: tuple[int, int, bool]) -> list[z3.BoolRef]:
        v, size, nice = case
        win, a = enc.fresh_window(size), z3.Real("a")
        out = enc.signed_step_window(win, a, v, reading)
        if claim == "adm":
            broken = z3.Not(enc.signed_adm(out, v))
        else:
            broken = z3.Or([p >= q for (p, _), (q, _) in zip(out, out[1:], strict=False)])
        facts = [a > 0, enc.signed_adm(win, v), broken]
        return facts + (nice_facts(win, a) if nice else [])

    return query


def signed_witness(case: tuple[int, int, bool], model: z3.ModelRef):
    v, size, _ = case
    win, a = enc.fresh_window(size), z3.Real("a")
    parts = enc.evaluate(win, model)
    return signed_example(parts, enc.as_fraction(model.eval(a, model_completion=True)), v)


def signed_adm_preservation(reading: str | enc.Rules):
    def run(budget: Budget) -> Outcome:
        """(e:adm) and |x_i| <= v after one step of (e:dyn-adm1)-(e:adm-cor2).

        Window: a particle's final velocity depends on its predecessor (e:adm-cor2, through
        the predecessor's velocity after (e:adm-cor1)) and its successor (e:adm-cor1); so
        (e:adm) at neighbours k, k+1 depends on particles k-1 .. k+2: windows of 1-4."""
        return search(budget, signed_cases(4), signed_query(reading, "adm"), signed_witness, PROVED)

    return run


def signed_collision(reading: str):
    def run(budget: Budget) -> Outcome:
        """(e:dyn-adm1) keeps neighbours in strict order.  Window: the two neighbours."""
        return search(
            budget, signed_cases(2), signed_query(reading, "collision"), signed_witness, PROVED
        )

    return run


def interval_count(sites: list[z3.ArithRef], lo: z3.ArithRef, hi: z3.ArithRef) -> z3.ArithRef:
    return enc.count([z3.And(lo <= s, s <= hi) for s in sites])


def mass_conservation(constant: int, max_size: int = 4):
    def run(budget: Budget) -> Outcome:
        """(eq:mass-cons) |N_p(x[-n, m]) - N_p((Tx)[-n, m])| <= constant, nonnegative velocities.

        Local argument.  sigma is injective and order preserving and A keeps the sites, so
        N_p((Tx)[lo, hi]) = #{particles i : lo <= i + [x_i] <= hi}.  The difference is
        (entering) - (leaving).  Pair lemmas, z3, for neighbours i < i_+: [x_i] >= 0;
        i < lo <= i + [x_i] implies i_+ >= lo (so only the last particle left of lo can
        enter); i <= hi < i + [x_i] implies i_+ > hi (only the last particle of the segment
        can leave).  Hence the difference lies in {-1, 0, 1}.  As a cross-check that does not
        rest on the argument, windows of up to ``max_size`` particles with a symbolic segment
        [lo, hi] are checked with the full encoding of T."""

        def query(case: tuple[str, int, int]) -> list[z3.BoolRef]:
            kind, v, size = case
            win, a = enc.fresh_window(size), z3.Real("a")
            lo, hi = z3.Int("lo"), z3.Int("hi")
            facts = [a > 0, enc.adm_pos(win, v), lo <= hi]
            if kind == "pair":
                (i, _), (j, _) = win
                d = enc.sigma_sites(win, v)[0]
                return facts + [
                    z3.Or(d < i, z3.And(i < lo, lo <= d, j < lo), z3.And(i <= hi, hi < d, j <= hi))
                ]
            new = [s for s, _ in enc.step_window(win, a, v)]
            diff = interval_count(new, lo, hi) - interval_count([s for s, _ in win], lo, hi)
            return facts + [z3.Or(diff > constant, diff < -constant)]

        cases = [("pair", v, 2) for v in VS]
        cases += [("window", v, size) for v in VS for size in range(1, max_size + 1)]
        return search(budget, cases, query, lambda c, m: {}, PROVED)

    return run


def a_range_for(a: z3.ArithRef, scale: int, w: int) -> z3.BoolRef:
    """ceil(scale/a) = w: scale/w <= a < scale/(w - 1) (any a >= scale for w = 1)."""
    low = a >= enc.real(Fraction(scale, w))
    return low if w == 1 else z3.And(low, a < enc.real(Fraction(scale, w - 1)))


def vel_lim(vs: tuple[int, ...], corrected: bool, sizes: int, steps: int, w_max: int):
    def run(budget: Budget) -> Outcome:
        """Lemma 2.2 (l:vel-lim): for neighbours i_- < i_+ and t >= 1,
        0 <= (i_+ + L(x, i_+, t)) - (i_- + L(x, i_-, t)) <= i_+ - i_- + w v,
        w = ceil(1/a) as printed; ``corrected`` puts ceil(v/a) in place of w.  Bounded:
        windows of 2..``sizes`` particles on the line, t <= ``steps``, and the a-ranges
        with ceil(1/a) (resp. ceil(v/a)) <= ``w_max``, each v in ``vs``."""

        def query(case: tuple[int, int, int]) -> list[z3.BoolRef]:
            v, w, size = case
            win, a = enc.fresh_window(size), z3.Real("a")
            growth = w * v
            facts = [win[0][0] == 0, a_range_for(a, v if corrected else 1, w), enc.adm_pos(win, v)]
            state, broken = win, []
            for _ in range(steps):
                state = enc.step_window(state, a, v)
                for r in range(size - 1):
                    gap0 = win[r + 1][0] - win[r][0]
                    gap = state[r + 1][0] - state[r][0]
                    broken += [gap < 0, gap > gap0 + growth]
            return facts + [z3.Or(broken)]

        def witness(case: tuple[int, int, int], model: z3.ModelRef):
            v, w, size = case
            return nonneg_witness(enc.fresh_window(size), model, z3.Real("a"), v, steps=steps)

        cases = [
            (v, w, size) for v in vs for w in range(1, w_max + 1) for size in range(2, sizes + 1)
        ]
        return search(budget, cases, query, witness, BOUNDED)

    return run


def signed_mass_conservation(reading: str, constant: int, max_size: int):
    def run(budget: Budget) -> Outcome:
        """(eq:mass-cons) in the setting of its footnote, velocities of both signs: one step
        of the signed rules under ``reading`` changes N_p of a segment [lo, hi] by at most
        ``constant``.  Bounded: windows of 1..``max_size`` particles, sites and the segment
        symbolic, real a > 0, v in {1, 2, 3}."""

        def query(case: tuple[int, int]) -> list[z3.BoolRef]:
            v, size = case
            win, a = enc.fresh_window(size), z3.Real("a")
            lo, hi = z3.Int("lo"), z3.Int("hi")
            new = [s for s, _ in enc.signed_step_window(win, a, v, reading)]
            diff = interval_count(new, lo, hi) - interval_count([s for s, _ in win], lo, hi)
            facts = [a > 0, enc.signed_adm(win, v), lo <= hi]
            return facts + [z3.Or(diff > constant, diff < -constant)]

        def witness(case: tuple[int, int], model: z3.ModelRef):
            v, size = case
            example = signed_witness((v, size, False), model)
            bounds = (model.eval(z3.Int(name), model_completion=True) for name in ("lo", "hi"))
            example["segment"] = [int(str(bound)) for bound in bounds]
            return example

        cases = [(v, size) for v in VS for size in range(1, max_size + 1)]
        return search(budget, cases, query, witness, BOUNDED)

    return run
