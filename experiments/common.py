"""What the experiments share: densities, ring sizes, exact JSON, the branches of (e:00)."""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from fractions import Fraction
from math import floor
from pathlib import Path
from typing import Any

from blank_traffic.spec import ModelError, fundamental_diagram, gamma1, gamma2, positive
from blank_traffic.spec.jams import w
from blank_traffic.spec.params import to_fraction

#: The JSON ``kind`` of each command's output (``--from`` accepts only these).
KINDS = {
    "fd": "blank-traffic fd",
    "hysteresis": "blank-traffic hysteresis",
    "atlas": "blank-traffic atlas",
}


def frac(x: Fraction | int) -> str:
    """A Fraction as the JSON string "p/q" (or "p")."""
    return str(Fraction(x))


def unfrac(text: object, what: str) -> Fraction:
    """The Fraction of a "p/q" string read back from JSON."""
    if not isinstance(text, str):
        raise ModelError(f"{what}: expected a 'p/q' string, got {text!r}")
    return to_fraction(text, what)


def parse_densities(text: str) -> list[Fraction]:
    """``start:stop:step`` (stop included when the grid reaches it) or a comma list, each
    exact ("0.02", "1/3"), each strictly between 0 and 1."""
    if not isinstance(text, str):
        raise ModelError(f"--densities: expected text such as 0.02:0.98:0.02, got {text!r:.40}")
    text = text.strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ModelError(f"--densities: {text!r} is not start:stop:step, e.g. 0.02:0.98:0.02")
        start, stop, step = (to_fraction(p, "--densities") for p in parts)
        if step <= 0 or stop < start:
            raise ModelError(f"--densities: {text!r} needs step > 0 and start <= stop")
        count = floor((stop - start) / step) + 1
        if count > 100_000:
            raise ModelError(f"--densities: {text!r} has {count} densities; use a larger step")
        values = [start + k * step for k in range(count)]
    else:
        values = [to_fraction(p, "--densities") for p in text.split(",") if p.strip()]
    if not values:
        raise ModelError("--densities: no density given; e.g. --densities 0.02:0.98:0.02")
    for rho in values:
        if not 0 < rho < 1:
            raise ModelError(f"--densities: {rho} is outside (0, 1); give densities 0 < rho < 1")
    return values


def ring_count(rho: object, length: object) -> int:
    """N = round(rho L), halves up: the particles of the ring that stands for rho; refused
    when rho is not a density in (0, 1) or L not a whole number >= 1, and when L is too
    small to hold the density with 1 <= N <= L - 1."""
    density, size = to_fraction(rho, "rho"), check_length(length, 1)
    if not 0 < density < 1:
        raise ModelError(f"rho must be a density in (0, 1), got {density}; e.g. rho = 1/3")
    return _rounded(density, size)


def _rounded(rho: Fraction, length: int) -> int:
    count = floor(rho * length + Fraction(1, 2))
    if not 1 <= count <= length - 1:
        need = max(
            floor(1 / (2 * rho)) + 1 if rho < Fraction(1, 2) else 2,
            floor(1 / (2 * (1 - rho))) + 1 if rho > Fraction(1, 2) else 2,
        )
        raise ModelError(
            f"--length {length} is too small for the density {rho} (it rounds to {count} "
            f"particles of {length} sites); use --length {need} or more"
        )
    return count


def check_length(length: object, least: int = 2, name: str = "--length") -> int:
    """A whole number of sites >= ``least`` (an int or a NumPy integer, not a bool)."""
    from blank_traffic.spec.params import whole

    return whole(length, name, least)


def check_seeds(seeds: object) -> list[int]:
    """A nonempty list of seeds, each a whole number >= 0."""
    from blank_traffic.spec.params import whole

    if isinstance(seeds, (str, bytes)) or not isinstance(seeds, (list, tuple)) or not seeds:
        raise ModelError(f"seeds must be a nonempty list of whole numbers >= 0, got {seeds!r:.40}")
    return [whole(s, "a seed", 0) for s in seeds]


def lower_branch(rho: Fraction, a: Fraction, v: Fraction) -> Fraction:
    """The lower branch of (e:00): min{v, (1/rho - 1)/w}."""
    return min(v, (1 / rho - 1) / w(0, a))


def branch(speed: Fraction, rho: Fraction, a: Fraction, v: Fraction) -> str:
    """ "upper" when V = v (every particle free), "lower" when V is the lower branch of
    (e:00) and below v, "other" for a value (e:00) does not give (v > 1, Section 1)."""
    if speed == v:
        return "upper"
    if speed == lower_branch(rho, a, v):
        return "lower"
    return "other"


def fd_values(rho: Fraction, a: Fraction, v: Fraction) -> list[str]:
    """The value(s) of (e:00) at rho, sorted, as "p/q" strings."""
    return [frac(x) for x in sorted(fundamental_diagram(rho, a, v))]


def critical(a: Fraction, v: Fraction) -> dict[str, str]:
    return {"gamma1": frac(gamma1(a, v)), "gamma2": frac(gamma2(v))}


def parameters(a: object, v: object) -> tuple[Fraction, Fraction]:
    return positive(a, "--a"), positive(v, "--v")


#: Largest file --from reads (bytes): far beyond any output, short of a memory problem.
MAX_SOURCE = 2**30


def _no_constant(name: str) -> None:
    raise ValueError(f"{name} is not a JSON number")


def load(path: str, kind: str, option: str = "--from") -> dict[str, Any]:
    """A JSON file written by the command ``kind``, checked against its schema
    (``experiments/schema.py``) before any of it is used (--from); a bad file is one line
    naming the first bad field."""
    from .schema import SCHEMAS, first_error

    try:
        size = os.path.getsize(path)
        if size > MAX_SOURCE:
            raise ModelError(
                f"{option} {path}: {size} bytes, more than any output of blank-traffic "
                f"{kind} --json ({MAX_SOURCE} bytes at most)"
            )
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ModelError(f"{option} {path}: no such file") from None
    except IsADirectoryError:
        raise ModelError(f"{option} {path}: is a folder; give the JSON file") from None
    except (OSError, UnicodeDecodeError) as err:
        reason = err.strerror if isinstance(err, OSError) else "not UTF-8 text"
        raise ModelError(f"{option} {path}: cannot read it ({reason or err})") from None
    try:
        data = json.loads(text, parse_constant=_no_constant)
    except RecursionError:
        raise ModelError(f"{option} {path}: nested too deeply to be a blank-traffic file") from None
    except ValueError as err:  # JSONDecodeError, NaN, an integer of over 4300 digits
        reason = " ".join(str(err).split())[:120]
        raise ModelError(f"{option} {path}: not a JSON file of blank-traffic ({reason})") from None
    if not isinstance(data, dict) or data.get("kind") != KINDS[kind]:
        raise ModelError(
            f"{option} {path}: not the output of 'blank-traffic {kind} --json' "
            f"(its kind is {repr(data.get('kind') if isinstance(data, dict) else None)[:40]})"
        )
    error = first_error(data, SCHEMAS[kind])
    if error is not None:
        raise ModelError(f"{option} {path}: {error} (not as 'blank-traffic {kind} --json' writes)")
    return data


def wilson(k: int, n: int) -> tuple[float, float]:
    """The 95% Wilson score interval for k successes in n trials (z = 1.959964)."""
    if n == 0:
        return 0.0, 1.0
    z = 1.959963984540054
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * ((p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def unique(items: Iterable[str]) -> list[str]:
    out: list[str] = []
    for item in items:
        if item not in out:
            out.append(item)
    return out
