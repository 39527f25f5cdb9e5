"""The batch step: T = A o sigma (e:maps) at once on B rings of one length L.

A batch is a (B, L) integer array in the site representation of Section 1: entry
``X[b, i]`` is the velocity at site i of ring b times q, or -1 for a hole.  With
a = p/q and v = vq/q, ``batch_step(X, p, q, vq)`` returns the (B, L) array of T applied
to every row.  ``to_batch`` and ``from_batch`` convert spec configurations.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import numpy as np
from blank_traffic.spec import HOLE, Config, ModelError, NotAdmissible, positive
from blank_traffic.spec.limits import check_memory
from blank_traffic.spec.model import (
    ENTRY_BYTES,
    check_admissible,
    check_steps,
    entries,
    gap_error,
    velocity_error,
)
from blank_traffic.spec.params import RationalLike

from .backend import kernels
from .state import CHUNK_STEPS, CHUNK_WORK, STEP_COST, check_run_work, check_whole
from .units import INT64_MAX, Units, check_gaps, denominator_lcm, make_units


def batch_units(p: int, q: int, vq: int) -> Units:
    """Units for a = p/q, v = vq/q given as whole numbers >= 1, refusing overflow."""
    for value, name in ((p, "p"), (q, "q"), (vq, "vq")):
        check_whole(value, name, least=1)
    return make_units(Fraction(int(p), int(q)), Fraction(int(vq), int(q)), int(q))


def batch_array(x: object) -> np.ndarray:
    """``x`` as a C-contiguous (B, L) int64 array, or a ModelError."""
    try:
        array = np.asarray(x)
    except (OverflowError, ValueError, TypeError) as err:  # ragged rows, huge ints
        first = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise ModelError(
            f"X must be a (B, L) integer array with rows of one length L >= 1 ({first})"
        ) from None
    if array.ndim != 2 or array.shape[1] == 0 or (array.size and array.dtype.kind not in "iu"):
        raise ModelError(
            f"X must be a (B, L) integer array with L >= 1, got shape "
            f"{array.shape} of {array.dtype}"
        )
    if array.dtype.kind == "u" and array.size and int(array.max()) > INT64_MAX:
        raise ModelError("X: an entry exceeds the int64 limit 2^63 - 1")
    return np.ascontiguousarray(array, dtype=np.int64)


def check_batch(x: np.ndarray, units: Units, backend: str) -> None:
    """(e:adm-pos) for every row: entries -1 or in [0, vq], and i + x_i < i_+ on the ring.
    The first failing row gets the spec's error for its first violation
    (``spec.model.velocity_error``, ``gap_error``), with the row named."""
    r, s, code = (int(c) for c in kernels(backend).batch_violation(x, units.q, units.vq))
    if code == 0:
        return
    entry = int(x[r, s])
    if code == 1 and entry < 0:  # no velocity at all: the batch's own encoding of a hole
        raise NotAdmissible(s, f"entry {entry} in row {r} is neither -1 (a hole) nor >= 0")
    if code == 1:
        err = velocity_error(s, Fraction(entry, units.q), units.v)
    else:
        row = x[r]
        nxt = next((j for j in range(s + 1, len(row)) if row[j] >= 0), None)
        if nxt is None:
            nxt = next(j for j in range(len(row)) if row[j] >= 0) + len(row)
        err = gap_error(s, Fraction(entry, units.q), nxt, len(row))
    raise NotAdmissible(s, f"{err.reason} (row {r} of the batch)")


def batch_run(
    x: object,
    p: int,
    q: int,
    vq: int,
    steps: int = 1,
    *,
    check: bool = True,
    backend: str = "auto",
    max_work: int | None = None,
) -> np.ndarray:
    """T^steps applied to every row of the (B, L) batch ``x`` (a ring of L sites each),
    as a new (B, L) int64 array; a = p/q, v = vq/q, velocities in units of 1/q.

    ``check=False`` skips the admissibility check (e:adm-pos) of the input, for searches
    that only feed rows T produced; an inadmissible row then gives no defined result.
    A run of more than ``max_work`` updates, steps x (B L + STEP_COST) (default
    ``spec.limits.ENGINE_MAX_WORK``, about a minute compiled), is refused before the first step.
    """
    units = batch_units(p, q, vq)
    count = check_steps(steps)
    array = batch_array(x)
    check_run_work(count, array.size + STEP_COST, "batch_run", max_work)
    check_gaps(array.shape[1], units, "L")
    if check:
        check_batch(array, units, backend)
    out = array.copy()
    if count and array.size:
        m, k = units.magic()
        run = kernels(backend).batch_run
        chunk = max(1, min(CHUNK_STEPS, CHUNK_WORK // array.size))
        done = 0
        while done < count:  # in chunks, so that Ctrl-C is seen between them
            now = min(chunk, count - done)
            run(out if done else array, units.p, units.q, units.vq, m, k, now, out)
            done += now
    return out


def batch_step(
    x: object, p: int, q: int, vq: int, *, check: bool = True, backend: str = "auto"
) -> np.ndarray:
    """(e:maps) One application of T to every row of the (B, L) batch ``x``; a = p/q,
    v = vq/q, entries velocities times q or -1 for a hole.  See ``batch_run``."""
    return batch_run(x, p, q, vq, 1, check=check, backend=backend)


def to_batch(
    configs: Sequence[Sequence[object]], a: RationalLike, v: RationalLike = 1
) -> tuple[np.ndarray, Units]:
    """Spec ring configurations of one length as a batch and its units (q = lcm of the
    denominators of a, v and every velocity), each checked admissible by the spec."""
    acc, vmax = positive(a, "a"), positive(v, "v")
    rows = [check_admissible(x, vmax, "ring") for x in entries(configs, "configs")]
    if not rows or len({len(row) for row in rows}) != 1 or not len(rows[0]):
        raise ModelError("configs must be one or more rings of one length L >= 1")
    units = make_units(acc, vmax, denominator_lcm([acc, vmax, *(x for r in rows for x in r)]))
    array = np.array(
        [[-1 if x == HOLE else int(x * units.q) for x in row] for row in rows], np.int64
    )
    return array, units


def from_batch(x: np.ndarray, q: int) -> list[Config]:
    """The rows of a batch as spec configurations (velocity entry / q, hole -1)."""
    scale = check_whole(q, "q", least=1)
    array = batch_array(x)
    check_memory(array.size * ENTRY_BYTES, f"from_batch: {array.size} entries")
    return [tuple(HOLE if e < 0 else Fraction(e, scale) for e in row) for row in array.tolist()]
