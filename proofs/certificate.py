"""Every-length proofs of Theorem 2.1 (t:life-time) on the velocity grid: the product
automaton of T (e:maps) with two basin readers, and the checker of its certificates.
Imports only the standard library and the spec; docs/PROOFS.md explains it all.

A word is a line window over {hole, 0, 1/q, ..., 1} (a = p/q, v = 1) with the last site m
of one jam J marked, read right to left.  Reader 0 computes BA(J) in x, reader 1 BA(J) in
x (track 0) or BA(J(1)) in T x (track 1), under readings of spec.BASIN_CONDITIONS.  The
claim: W_1 - W_0 in ``allowed``; when J(1) is empty, W_0 in ``base``.  Whatever the
abstraction cannot decide is OVERFLOW: no VIOLATION or OVERFLOW reachable is a proof.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from fractions import Fraction
from functools import cache

from blank_traffic.spec import BASIN_CONDITIONS, HOLE, step, w

FORMAT = "blank-traffic-certificate/1"
SAFE, VIOLATION, OVERFLOW = (1,), (2,), (3,)
WAIT, WAIT1, JAM, SCAN, DONE, NONE = range(6)
INF = 10**9
#: The claims a certificate may prove: (rules, track of reader 1, allowed dW, allowed W_0).
CLAIMS = {"ba-weight:corrected": (("corrected", "corrected"), 1, (-1,), (1,))}

State = tuple[int, ...]
Symbol = tuple[int, int]


class CertificateError(Exception):
    """A certificate that does not prove what it says."""


@dataclass(frozen=True)
class Machine:
    """The automaton's parameters: counters exact in -low..high; ``audit`` keeps running to
    the end (no early decisions) so that the final W can be read off."""

    a: Fraction
    rules: tuple[str, str]
    track2: int
    allowed: tuple[int, ...]
    base: tuple[int, ...]
    low: int
    high: int
    off: int
    dw: int
    look: int
    audit: bool = False

    @property
    def q(self) -> int:
        return self.a.denominator


def value(m: Machine, k: int) -> Fraction:
    return HOLE if k < 0 else Fraction(k, m.q)


def slow(m: Machine, k: int) -> bool:
    """(e:jam-def1): a particle with 0 <= x < 1."""
    return 0 <= k < m.q


@cache
def wof(m: Machine, k: int) -> int:
    """(e:weight) w(x) of a particle, by spec.w."""
    return w(value(m, k), m.a)


@cache
def tstep(a: Fraction, q: int, left: int, mid: int, right: int) -> int:
    """(T x)_j from x_{j-1}, x_j, x_{j+1}: spec.step on these three sites (v = 1)."""
    vals = tuple(HOLE if k < 0 else Fraction(k, q) for k in (left, mid, right))
    out = step(vals, a, 1, "line")[1]
    return -1 if out < 0 else int(out * q)


def alphabet(m: Machine) -> list[Symbol]:
    """(k, marked): k = -1 a hole, else velocity k/q; only a slow particle can be marked."""
    return [(k, 0) for k in range(-1, m.q + 1)] + [(k, 1) for k in range(m.q)]


def initial(m: Machine) -> State:
    return (0, -1, WAIT, WAIT, 0, 0, 0, 0) + (-1,) * (m.look + 1)


def interval(m: Machine, b: int) -> tuple[int, int]:
    """The concrete values of the abstract value b: LOW = -low - 1, HIGH = high + 1."""
    return (-INF, b) if b < -m.low else ((b, INF) if b > m.high else (b, b))


def abstract(m: Machine, lo: int, hi: int) -> list[int]:
    """The abstract values of the concrete values lo..hi."""
    out = list(range(max(lo, -m.low), min(hi, m.high) + 1))
    return out + [-m.low - 1] * (lo <= -m.low - 1) + [m.high + 1] * (hi >= m.high + 1)


def late(iv: tuple[int, int], wq: int) -> bool | None:  # the corrected test R + w(x_q) > 0
    return True if iv[0] + wq > 0 else (False if iv[1] + wq <= 0 else None)


def hits(iv: tuple[int, int]) -> bool | None:
    """(eq:life-time-h) N_h + 1 = W, i.e. R = -1, None if undecided."""
    return True if iv == (-1, -1) else (False if iv[1] < -1 or iv[0] > -1 else None)


def successors(m: Machine, state: State, sym: Symbol) -> set[State]:
    """The states after reading ``sym`` (the next site to the left); empty: no such word."""
    if state[0] != 0:
        return {state}
    k, marked = sym
    mark, ph1, ph2, base, off, dw, w1 = state[1:8]
    ctx = state[8:]
    if k == m.q and ctx[0] >= 0:
        return set()  # (e:adm-pos) with v = 1: a particle of velocity 1 needs a hole ahead
    if marked and (mark != -1 or not slow(m, k) or slow(m, ctx[0])):
        return set()  # one mark, at the last site of a jam (e:jam-def2)
    pos = 0 if marked else (mark + 1 if mark >= 0 else mark)
    window = (k, *ctx)

    def y(track: int, d: int) -> int:  # the symbol at site j - d of x (0) or T x (1)
        i = m.look - d
        return window[i] if track == 0 else tstep(m.a, m.q, *window[i - 1 : i + 2])

    ph = [ph1, ph2]
    both = ph1 in (JAM, SCAN) and ph2 in (JAM, SCAN)
    rs = [("b", 0), ("b", off if both else 0)]
    iv0 = interval(m, base)
    gain = [0, 0]
    for r in (0, 1):
        track, look_back = (0 if r == 0 else m.track2), BASIN_CONDITIONS[m.rules[r]].look_back
        y0, start = y(track, 0), ph[r] == WAIT1
        if ph[r] == WAIT and pos == m.look:
            if track == 0 or slow(m, y0):
                start = True
            else:
                ph[r] = WAIT1 if slow(m, y(track, 1)) else NONE
        rv = rs[r]
        ivr = (iv0[0] + rv[1], iv0[1] + rv[1])
        if start:
            gain[r] = wof(m, y0)
            rs[r], ph[r] = ("x", -gain[r]), JAM
        elif ph[r] == JAM or (ph[r] == SCAN and y0 >= 0 and look_back is not None):
            gain[r] = wof(m, 0)
        elif ph[r] == SCAN and y0 < 0:
            rs[r] = (rv[0], rv[1] + 1)
        elif ph[r] == SCAN:
            t = late(ivr, wof(m, y0))
            if t is None:
                return {OVERFLOW}
            if t:
                ph[r] = DONE
            else:
                gain[r] = wof(m, 0)
        if gain[r] and not start:
            rs[r] = (rv[0], rv[1] - gain[r])
        if ph[r] == JAM and not slow(m, y(track, 1)):
            ph[r] = SCAN  # j = n, the jam's first site
        if look_back is not None and ph[r] == SCAN:
            t = hits(exact_iv(rs[r], iv0))
            if t is None:
                return {OVERFLOW}
            back = zip((1, 2), look_back, strict=True)
            if t and all(value(m, y(track, i)) < 1 - c * m.a for i, c in back):
                ph[r] = DONE  # (eq:life-cond), or its shifted reading
    return settle(m, (window, pos, ph, rs, iv0), dw + gain[1] - gain[0], w1 + gain[0])


def exact_iv(rv: tuple[str, int], iv0: tuple[int, int]) -> tuple[int, int]:
    """The concrete values of a counter: exact ("x", v), or the old base plus a shift."""
    return (rv[1], rv[1]) if rv[0] == "x" else (iv0[0] + rv[1], iv0[1] + rv[1])


def settle(m: Machine, site: tuple, dw: int, w1: int) -> set[State]:
    """Early decisions, then the new base and offset; ``site`` = (window, mark, phases,
    counters, interval of the old base)."""
    window, pos, ph, rs, iv0 = site
    run = [p in (JAM, SCAN) for p in ph]
    w1 = min(w1, INF if m.audit else max(m.base, default=0) + 1)
    if not m.audit:
        if ph[0] == DONE and ph[1] in (DONE, NONE):
            return {VIOLATION if final_bad(m, ph[1], w1, dw) else SAFE}
        if (ph[0] == DONE and run[1] and dw > max(m.allowed)) or (
            ph[1] == DONE and run[0] and dw < min(m.allowed)
        ):
            return {VIOLATION}
        if ph[1] == NONE and w1 > max(m.base, default=-1):
            return {VIOLATION}
    mark = -2 if pos == m.look else pos

    off, lead = 0, next((rs[r] for r in (0, 1) if run[r]), None)
    if run[0] and run[1]:
        r0, r1 = rs[0], rs[1]
        if r0[0] == r1[0] == "b":
            off = r1[1] - r0[1]
        else:
            (lo0, hi0), (lo1, hi1) = exact_iv(r0, iv0), exact_iv(r1, iv0)
            if lo0 != hi0 or lo1 != hi1:
                return {OVERFLOW}
            off = lo1 - lo0
        if not m.audit and (abs(off) > m.off or abs(dw) > m.dw):
            return {OVERFLOW}
    bases = [0] if lead is None else abstract(m, *(exact_iv(lead, iv0)))
    ctx = window[: m.look + 1]
    return {(0, mark, ph[0], ph[1], b, off, dw, w1, *ctx) for b in bases}


def final_bad(m: Machine, ph2: int, w1: int, dw: int) -> bool:
    """The claim fails with these final values (J(1) empty: W_0 must be in ``base``)."""
    return w1 not in m.base if ph2 == NONE else dw not in m.allowed


def flushed(m: Machine, state: State) -> set[State]:
    """The states after the holes left of the window have been read (every site >= 0
    processed); left of them only holes follow, which change no basin weight."""
    states = {state}
    for _ in range(m.look):
        states = {t for s in states for t in successors(m, s, (-1, 0))}
    return states


def finish(m: Machine, state: State) -> bool:
    """Some word leading to ``state`` and ending there violates the claim (or may)."""
    for s in flushed(m, state):
        if s in (VIOLATION, OVERFLOW):
            return True
        if s != SAFE and s[1] == -2 and final_bad(m, s[3] if s[3] == NONE else DONE, s[7], s[6]):
            return True
    return False


# --- the certificate -----------------------------------------------------------------------


def machine_of(data: dict) -> Machine:
    p = data["machine"]
    t, lo, hi, off, dw, look = (int(p[k]) for k in ("track2", "low", "high", "off", "dw", "look"))
    allowed, base = (tuple(int(d) for d in p[k]) for k in ("allowed", "base"))
    rules = (p["rules"][0], p["rules"][1])
    return Machine(Fraction(p["a"]), rules, t, allowed, base, lo, hi, off, dw, look)


def edges(m: Machine, states: list[State]) -> tuple[int, str]:
    """(transitions, sha256 of lines "i c j", c an index in alphabet(m)); KeyError: unlisted."""
    index = {s: i for i, s in enumerate(states)}
    digest, count = hashlib.sha256(), 0
    for i, s in enumerate(states):
        for c, sym in enumerate(alphabet(m)):
            for t in sorted(successors(m, s, sym)):
                digest.update(f"{i} {c} {index[t]}\n".encode())
                count += 1
    return count, digest.hexdigest()


def body_digest(data: dict) -> str:
    body = {k: v for k, v in data.items() if k != "sha256"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def render(data: dict) -> str:
    """The one canonical text of a certificate (what is written and what is accepted)."""
    return json.dumps(data, sort_keys=True, separators=(",", ":")) + "\n"


def check(text: str) -> dict:
    """Re-verify a certificate; its summary, or CertificateError naming what is wrong."""
    try:
        data = json.loads(text)
        if render(data) != text or data.get("format") != FORMAT:
            raise CertificateError("not a canonical certificate of format " + FORMAT)
        if data["sha256"] != body_digest(data):
            raise CertificateError("the sha256 of its body does not match")
        m = machine_of(data)
        expected = CLAIMS[data["claim"]]
    except (ValueError, KeyError, TypeError, IndexError) as err:
        raise CertificateError(f"malformed: {type(err).__name__} {err}") from None
    if (m.rules, m.track2, m.allowed, m.base) != expected or m.look < 2:
        raise CertificateError(f"its automaton does not decide {data['claim']}")
    if not 0 < m.a <= 1 or not all(0 <= n <= 10**4 for n in (m.low, m.high, m.off, m.dw)):
        raise CertificateError(f"a = {m.a} is outside (0, 1] or a bound outside 0..10^4")
    states = [tuple(s) for s in data["states"]]
    if len(set(states)) != len(states) or states != sorted(states) or initial(m) not in states:
        raise CertificateError("the states are not sorted and distinct with the initial one")
    if data["initial"] != states.index(initial(m)):
        raise CertificateError("the initial state is not the one listed")
    for s in states:
        if s in (VIOLATION, OVERFLOW) or finish(m, s):
            raise CertificateError(f"state {list(s)} violates the claim or may")
    try:
        count, digest = edges(m, states)
    except KeyError as err:
        raise CertificateError(f"a successor {err} is not among the states") from None
    if (count, digest) != (data["transitions"], data["transitions_sha256"]):
        raise CertificateError("the transitions are not those recorded")
    return {"claim": data["claim"], "a": str(m.a), "states": len(states), "transitions": count}
