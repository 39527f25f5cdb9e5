"""The certificate checker (proofs/certificate.py): every committed certificate proves its
claim, the exploration reproduces it byte for byte, and every kind of tampering (one
state, one bound, the claim, the digest, the spelling) is rejected with its reason."""

from __future__ import annotations

import json
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest
from blank_traffic.proofs import automata as au
from blank_traffic.proofs import certificate as cert

from blank_traffic.cli import main

COMMITTED = sorted(au.CERTIFICATES.glob("*.json"))
A1 = au.CERTIFICATES / au.certificate_name("ba-weight:corrected", Fraction(1))


def test_every_grid_acceleration_of_the_manifest_has_a_certificate() -> None:
    names = {p.name for p in COMMITTED}
    for a in ("1", "1/2", "1/3", "1/4", "2/3", "1/5"):
        assert au.certificate_name("ba-weight:corrected", Fraction(a)) in names


@pytest.mark.parametrize("path", COMMITTED, ids=lambda p: p.stem)
def test_a_committed_certificate_proves_its_claim(path: Path) -> None:
    summary = cert.check(path.read_text(encoding="utf-8"))
    assert summary["claim"] == "ba-weight:corrected"
    assert au.certificate_name(summary["claim"], Fraction(summary["a"])) == path.name
    assert summary["states"] > 100 and summary["transitions"] > summary["states"]


@pytest.mark.parametrize("a", ["1", "1/2"])
def test_the_exploration_reproduces_the_committed_certificate(a: str) -> None:
    m = au.lemma_machine(Fraction(a))
    ex = au.explore(m)
    assert ex.violation is None
    text = cert.render(au.certificate_data(m, "ba-weight:corrected", ex))
    path = au.CERTIFICATES / au.certificate_name("ba-weight:corrected", Fraction(a))
    assert text == path.read_text(encoding="utf-8")


def resigned(edit: Callable[[dict[str, Any]], None]) -> str:
    """The a = 1 certificate with ``edit`` applied and its sha256 made to match again, so
    that only the automaton itself can give the tampering away."""
    data = json.loads(A1.read_text(encoding="utf-8"))
    edit(data)
    data["sha256"] = cert.body_digest(data)
    return cert.render(data)


def drop_a_state(d: dict[str, Any]) -> None:
    victim = 0 if d["initial"] != 0 else 1
    del d["states"][victim]
    d["initial"] -= d["initial"] > victim


def tighten(d: dict[str, Any]) -> None:
    d["machine"]["high"] -= 1


def weaken_claim(d: dict[str, Any]) -> None:
    d["machine"]["allowed"] = [-1, 0]


def other_a(d: dict[str, Any]) -> None:
    d["machine"]["a"] = "1/2"


def add_violation(d: dict[str, Any]) -> None:
    d["states"] = sorted([*d["states"], list(cert.VIOLATION)])
    d["initial"] = d["states"].index(list(cert.initial(cert.machine_of(d))))


def move_initial(d: dict[str, Any]) -> None:
    d["initial"] = (d["initial"] + 1) % len(d["states"])


def huge_bound(d: dict[str, Any]) -> None:
    d["machine"]["low"] = 10**5


def fewer_transitions(d: dict[str, Any]) -> None:
    d["transitions"] -= 1


@pytest.mark.parametrize(
    ("edit", "reason"),
    [
        (drop_a_state, "is not among the states"),
        (tighten, "not among the states|violates the claim|transitions are not"),
        (weaken_claim, "does not decide ba-weight:corrected"),
        (other_a, "not among|violates the claim|transitions are not|not sorted"),
        (add_violation, "violates the claim"),
        (move_initial, "initial state is not the one listed"),
        (huge_bound, "a bound outside 0..10\\^4"),
        (fewer_transitions, "transitions are not those recorded"),
    ],
    ids=lambda x: getattr(x, "__name__", ""),
)
def test_a_tampered_certificate_is_rejected(edit: Callable[..., None], reason: str) -> None:
    with pytest.raises(cert.CertificateError, match=reason):
        cert.check(resigned(edit))


def test_one_changed_byte_breaks_the_digest_or_the_spelling() -> None:
    text = A1.read_text(encoding="utf-8")
    at = text.index('"states":[[') + len('"states":[[')
    flipped = text[:at] + ("1" if text[at] != "1" else "2") + text[at + 1 :]
    with pytest.raises(cert.CertificateError, match="sha256 of its body does not match"):
        cert.check(flipped)
    with pytest.raises(cert.CertificateError, match="not a canonical certificate"):
        cert.check(text.replace(",", ", ", 1))
    with pytest.raises(cert.CertificateError, match="malformed"):
        cert.check(text[: len(text) // 2])


def test_the_command_line_accepts_rejects_and_refuses(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["prove", "--check-certificate", str(A1)]) == 0
    assert "proves ba-weight:corrected at a = 1 for every window length" in capsys.readouterr().out
    bad = tmp_path / "bad.json"
    bad.write_text(resigned(drop_a_state), encoding="utf-8")
    assert main(["prove", "--check-certificate", str(bad)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "rejected: a successor" in err[0] and str(bad) in err[0]
    assert main(["prove", "--check-certificate", str(tmp_path / "missing.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot read it" in err[0] and "missing.json" in err[0]
