"""A search instance in words: the paper's notation, a one-line description, the command
that replays it, its JSON.  Library code (engines, manifest, docs, sensitivity) and the
command line share these; only the standard library and the spec are imported."""

from __future__ import annotations

import math
import shlex
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from blank_traffic.paper.claims import Claim, Instance


def replay_steps(inst: Instance) -> int:
    """Enough steps to see the claim fail: a jam's whole life, a ring's way into its cycle."""
    from blank_traffic.spec import lifetime, step

    if inst.jam is not None:
        return (lifetime(inst.config, inst.jam[0], inst.jam[1], inst.a, inst.v) or 0) + 1
    if inst.particles is not None:
        return math.ceil(inst.v / inst.a) + 1
    if inst.boundary == "ring":
        seen, x = set(), inst.config
        while x not in seen:
            seen.add(x)
            x = step(x, inst.a, inst.v, "ring")
        return len(seen)
    return 2 * len(inst.config) + 2


def notation(inst: Instance) -> str:
    """The instance in the paper's notation."""
    from blank_traffic.spec import render, render_signed

    if inst.particles is not None:
        sites = [i for i, _ in inst.particles] or [0]
        return render_signed(inst.particles, inst.a, min(sites), max(sites) + 1, sep=" ")
    return render(inst.config, inst.a, sep=" ")


def describe_instance(inst: Instance) -> str:
    parts = [f"a = {inst.a}", f"v = {inst.v}", inst.boundary]
    if inst.jam is not None:
        parts.append(f"jam x[{inst.jam[0]}, {inst.jam[1]}]")
    return f"{notation(inst)}   ({', '.join(parts)})"


def replay_command(inst: Instance, reading: str | None = None) -> str:
    """The one command that shows the counterexample's orbit."""
    words = ["blank-traffic", "simulate", notation(inst), "--a", str(inst.a), "--v", str(inst.v)]
    if inst.particles is not None:
        words += ["--signed", "--reading", reading or "figure"]
    else:
        words += ["--boundary", inst.boundary]
    words += ["--steps", str(replay_steps(inst))]
    if inst.jam is not None:
        words.append("--jams")
    return shlex.join(words)


def reading_of(claim: Claim) -> str | None:
    return claim.id.rsplit(":", 1)[-1] if claim.domain.signed and ":" in claim.id else None


def instance_json(inst: Instance | None, claim: Claim) -> dict[str, Any] | None:
    """A counterexample as JSON: the paper's notation, exact parameters as "p/q" strings."""
    if inst is None:
        return None
    out: dict[str, Any] = {
        "config": notation(inst),
        "a": str(inst.a),
        "v": str(inst.v),
        "boundary": inst.boundary,
    }
    if inst.jam is not None:
        out["jam"] = [inst.jam[0], inst.jam[1]]
    if inst.particles is not None:
        out["particles"] = [[i, str(z)] for i, z in inst.particles]
    out["replay"] = replay_command(inst, reading_of(claim))
    return out
