"""Theorem 2.1 (t:life-time) for every window length on the velocity grid (issue 19,
docs/PROOFS.md): the product automaton of proofs/certificate.py explored completely
(breadth first, so the first violation found is a shortest word), its certificate, and the
checks of proofs/checks.py built on it.

- ``ba-weight:corrected:grid-a=A``: while J lives, W(BA(J(1))) = W(BA(J)) - 1 with the
  corrected basin (docs/ERRATA.md E7, E14), and J(1) is empty only when W(BA(J)) = 1.
  Proved when the explored automaton has no violating state; the certificate lists it.
- ``thm-2.1-corrected:grid-a=A``: tau(J) = W(BA(J)), from the lemma by induction on the
  life-time (docs/PROOFS.md); proved when the lemma's certificate passes the checker.
- ``thm-2.1:grid-a=A``: the printed reading, refuted by the least shortest accepted word of
  its violation automaton, replayed by the spec.  (``lemma_machine(a, "printed")`` is the
  printed lemma's automaton; docs/PROOFS.md gives its least words, it is no prove check.)

Only the standard library and the spec are imported (no z3).
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from blank_traffic.spec import (
    Config,
    jam_history,
    jams,
    lifetime_by_theorem,
    render,
    w,
)

from . import certificate as cert
from .certificate import NONE, OVERFLOW, VIOLATION, Machine, State, Symbol

#: Where ``prove`` writes the certificates (the committed copies live here too).
CERTIFICATES = Path(__file__).resolve().parent / "certificates"
#: The certificates written in this process, by check id (``prove`` reports them).
WRITTEN: dict[str, str] = {}


def lemma_machine(a: Fraction, rule: str = "corrected", **changes: Any) -> Machine:
    """The one-step lemma behind Theorem 2.1: reader 0 BA(J) in x, reader 1 BA(J(1)) in
    T x, both under ``rule``; the claim dW = -1, and W = 1 when J(1) is empty."""
    look = 2 if rule == "corrected" else 3
    w0 = w(0, a)
    base = Machine(
        a, (rule, rule), 1, (-1,), (1,), 6 * w0 + 6, 3 * w0 + 3, 2 * w0 + 2, 3 * w0, look
    )
    return replace(base, **changes)


def theorem_machine(a: Fraction, rule: str = "printed") -> Machine:
    """Theorem 2.1 under ``rule`` against the corrected basin: dW = W(BA_rule) -
    W(BA_corrected) must be 0 (tau = W(BA_corrected) is the proved theorem)."""
    w0 = w(0, a)
    return Machine(a, ("corrected", rule), 0, (0,), (), 6 * w0 + 6, 3 * w0 + 3, 2, 2, 2)


#: Counter bounds that no bounded search reaches: the machine is then exact.
EXACT = 10**8


def exact(m: Machine) -> Machine:
    """The same automaton without abstraction (unbounded counters): for bounded lengths."""
    return replace(m, low=EXACT, high=EXACT, off=cert.INF, dw=cert.INF)


@dataclass(frozen=True)
class Exploration:
    """The reachable states (sorted), the transitions, and a shortest violating word."""

    states: tuple[State, ...]
    transitions: int
    digest: str
    violation: tuple[Symbol, ...] | None
    seconds: float


def explore(m: Machine, max_states: int = 2_000_000) -> Exploration:
    """Breadth-first search of every state reachable from the initial one.  Stops at the
    first state that violates the claim (or may), with the word that reaches it: the
    shortest such word, read right to left."""
    start = time.monotonic()
    init = cert.initial(m)
    parent: dict[State, tuple[State, Symbol] | None] = {init: None}
    queue = deque([init])
    symbols = cert.alphabet(m)
    while queue:
        s = queue.popleft()
        if s in (VIOLATION, OVERFLOW) or cert.finish(m, s):
            return Exploration((), 0, "", word_to(parent, s), time.monotonic() - start)
        for sym in symbols:
            for t in cert.successors(m, s, sym):
                if t not in parent:
                    parent[t] = (s, sym)
                    queue.append(t)
        if len(parent) > max_states:
            raise RuntimeError(f"more than {max_states} states")
    states = tuple(sorted(parent))
    count, digest = cert.edges(m, list(states))
    return Exploration(states, count, digest, None, time.monotonic() - start)


def word_to(parent: dict[State, tuple[State, Symbol] | None], s: State) -> tuple[Symbol, ...]:
    out = []
    link = parent[s]
    while link is not None:
        s, sym = link
        out.append(sym)
        link = parent[s]
    return tuple(reversed(out))


# --- words and the spec ----------------------------------------------------------------------


def instance(m: Machine, word: tuple[Symbol, ...]) -> tuple[Config, int, int]:
    """(x, n, m) of a marked word read right to left: the window, its jam x[n, m]."""
    syms = list(reversed(word))
    config = tuple(cert.value(m, k) for k, _ in syms)
    lead = next(i for i, (_, mk) in enumerate(syms) if mk)
    n = next(n for n, mm in jams(config, "line") if mm == lead)
    return config, n, lead


def marked_word(m: Machine, config: Config, lead: int) -> tuple[Symbol, ...]:
    """The word the automaton reads for the window ``config`` and the jam ending at ``lead``."""
    codes = [-1 if z < 0 else int(z * m.q) for z in config]
    return tuple((codes[i], int(i == lead)) for i in range(len(codes) - 1, -1, -1))


def run(m: Machine, word: tuple[Symbol, ...]) -> set[State]:
    states = {cert.initial(m)}
    for sym in word:
        states = {t for s in states for t in cert.successors(m, s, sym)}
    return states


def accepts(m: Machine, word: tuple[Symbol, ...]) -> bool:
    """The automaton finds (or cannot exclude) a violation on this word."""
    return any(s in (VIOLATION, OVERFLOW) or cert.finish(m, s) for s in run(m, word))


def audit(m: Machine, config: Config, lead: int) -> tuple[bool, int, int]:
    """(J(1) empty, W_0, W_1 - W_0) as the exact automaton computes them at the end."""
    am = replace(exact(m), audit=True)
    (final,) = {t for s in run(am, marked_word(am, config, lead)) for t in cert.flushed(am, s)}
    return final[3] == NONE, final[7], final[6]


def spec_values(m: Machine, config: Config, n: int, lead: int) -> tuple[bool, int, int]:
    """The same three numbers from the spec: W(BA) by spec.lifetime_by_theorem under the
    readings, J(1) from spec.jam_history."""
    a = m.a
    w0 = lifetime_by_theorem(config, n, lead, a, m.rules[0])
    if m.track2 == 0:
        return False, w0, lifetime_by_theorem(config, n, lead, a, m.rules[1]) - w0
    hist = list(jam_history(config, n, lead, a, 1, 1))
    if len(hist) < 2:
        return True, w0, -w0
    x1, (n1, m1) = hist[1]
    return False, w0, lifetime_by_theorem(x1, n1, m1, a, m.rules[1]) - w0


def spec_violates(m: Machine, config: Config, n: int, lead: int) -> bool:
    """The claim of ``m`` fails on this jam, by the spec alone."""
    empty, w0, dw = spec_values(m, config, n, lead)
    return w0 not in m.base if empty else dw not in m.allowed


def windows(m: Machine, sites: int) -> Iterator[tuple[Config, int, int]]:
    """Every admissible window of exactly ``sites`` sites on the grid (first and last site
    particles), with each of its jams: the exhaustive engine's instances."""
    symbols = [-1, *range(m.q + 1)]

    def extend(prefix: list[int]) -> Iterator[list[int]]:
        if len(prefix) == sites:
            if prefix[-1] >= 0:
                yield prefix
            return
        for k in symbols if prefix else symbols[1:]:
            if prefix and prefix[-1] == m.q and k >= 0:
                continue
            yield from extend([*prefix, k])

    for codes in extend([]):
        config = tuple(cert.value(m, k) for k in codes)
        for n, lead in jams(config, "line"):
            yield config, n, lead


def order_key(config: Config, n: int) -> tuple[Any, ...]:
    """The exhaustive engine's order: sites, particles, the configuration, the jam."""
    return (len(config), sum(1 for z in config if z >= 0), config, n)


def minimal_violation(m: Machine, shortest: int) -> dict[str, Any] | None:
    """The least counterexample (engine order) among the words of the first length >=
    ``shortest`` that the exact automaton accepts, each confirmed by the spec."""
    em = exact(m)
    for sites in range(max(shortest, 1), shortest + 4):
        found = [
            (config, n, lead)
            for config, n, lead in windows(m, sites)
            if accepts(em, marked_word(em, config, lead)) and spec_violates(m, config, n, lead)
        ]
        if found:
            config, n, lead = min(found, key=lambda f: order_key(f[0], f[1]))
            text = render(config, m.a, " ")
            return {"config": text, "a": str(m.a), "v": "1", "boundary": "line", "jam": [n, lead]}
    return None


# --- certificates ----------------------------------------------------------------------------


def certificate_data(m: Machine, claim: str, ex: Exploration) -> dict[str, Any]:
    states = [list(s) for s in ex.states]
    data: dict[str, Any] = {
        "format": cert.FORMAT,
        "claim": claim,
        "machine": {
            "a": str(m.a),
            "rules": list(m.rules),
            "track2": m.track2,
            "allowed": list(m.allowed),
            "base": list(m.base),
            "low": m.low,
            "high": m.high,
            "off": m.off,
            "dw": m.dw,
            "look": m.look,
        },
        "initial": list(ex.states).index(cert.initial(m)),
        "states": states,
        "transitions": ex.transitions,
        "transitions_sha256": ex.digest,
    }
    data["sha256"] = cert.body_digest(data)
    return data


def certificate_name(claim: str, a: Fraction) -> str:
    return f"{claim.replace(':', '-')}-a{str(a).replace('/', '_')}.json"


def write_certificate(path: Path, text: str) -> None:
    """Write ``text`` unless the file already holds it (a committed certificate stays
    untouched when the proof reproduces it)."""
    if path.exists() and path.read_text(encoding="utf-8") == text:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)


# --- the checks ------------------------------------------------------------------------------

Outcome = Any  # proofs.verdicts.Outcome, imported late (verdicts imports z3)


def lemma_check(check_id: str, a: str) -> Callable[[Any], Outcome]:
    """ba-weight:corrected at ``a``: explore, write the certificate, report its path."""

    def run_check(budget: Any) -> Outcome:
        from .verdicts import PROVED, UNKNOWN, Outcome

        acc = Fraction(a)
        m = lemma_machine(acc)
        ex = explore(m)
        if ex.violation is not None:
            return Outcome(UNKNOWN)  # a proof fails: the corrected lemma has no witness
        path = CERTIFICATES / certificate_name("ba-weight:corrected", acc)
        write_certificate(path, cert.render(certificate_data(m, "ba-weight:corrected", ex)))
        WRITTEN[check_id] = str(path)
        return Outcome(PROVED)

    return run_check


def theorem_check(check_id: str, a: str) -> Callable[[Any], Outcome]:
    """thm-2.1-corrected at ``a``: the lemma's certificate (built when missing) accepted
    by the checker; then tau(J) = W(BA(J)) by induction on the life-time (docs/PROOFS.md)."""

    def run_check(budget: Any) -> Outcome:
        from .verdicts import PROVED, UNKNOWN, Outcome

        acc = Fraction(a)
        path = CERTIFICATES / certificate_name("ba-weight:corrected", acc)
        if not path.exists() and lemma_check(check_id, a)(budget).verdict != PROVED:
            return Outcome(UNKNOWN)
        try:
            summary = cert.check(path.read_text(encoding="utf-8"))
        except cert.CertificateError:
            return Outcome(UNKNOWN)
        WRITTEN[check_id] = str(path)
        return Outcome(PROVED if summary["a"] == str(acc) else UNKNOWN)

    return run_check


def refutation_check(machine: Callable[[Fraction], Machine]) -> Callable[[str], Any]:
    """A reading refuted by its violation automaton: the shortest accepted word found
    breadth first, then the least accepted word of that length, confirmed by the spec."""

    def for_a(a: str) -> Callable[[Any], Outcome]:
        def run_check(budget: Any) -> Outcome:
            from .verdicts import REFUTED, UNKNOWN, Outcome

            m = machine(Fraction(a))
            ex = explore(m)
            if ex.violation is None:
                return Outcome(UNKNOWN)
            cx = minimal_violation(m, len(ex.violation))
            return Outcome(REFUTED, cx) if cx is not None else Outcome(UNKNOWN)

        return run_check

    return for_a


printed_theorem_check = refutation_check(theorem_machine)
