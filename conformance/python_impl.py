#!/usr/bin/env python3
"""Conformance adapter for this project (docs/CONFORMANCE.md): blank_traffic.impl answers
what the fast engine computes (T, T^k, the distances L(x, i, t), the time-average
velocity on rings); the spec answers the rest (jams, life-times, basins, weights, the
fundamental diagram, the signed rules), which impl does not implement.

    blank-traffic conformance -- python conformance/python_impl.py [--backend numba]
"""

from __future__ import annotations

import argparse
import json
import sys
from fractions import Fraction
from typing import Any

from blank_traffic.reference.codec import (
    decode_config,
    decode_particles,
    encode_config,
    encode_particles,
)

from blank_traffic import impl, spec


def answer(req: dict[str, Any], backend: str) -> Any:
    """The result of one request (raises on bad input; unknown ops raise KeyError)."""
    op = req["op"]
    a, v = Fraction(req["a"]), Fraction(req["v"])
    if op == "fundamental_diagram":
        return sorted(str(z) for z in spec.fundamental_diagram(Fraction(req["rho"]), a, v))
    if op in ("signed_step", "signed_steps"):
        state = decode_particles(req["x"])
        for _ in range(req.get("k", 1)):
            state = spec.signed_step(state, a, v, req["reading"])
        return encode_particles(state)
    x, boundary = decode_config(req["x"]), req["boundary"]
    if op in ("step", "steps"):
        return encode_config(impl.run(x, a, v, req.get("k", 1), boundary, backend=backend))
    if op == "travel":
        chain = impl.state(x, a, v, boundary, backend).run(req["k"])
        return [int(d) for d in chain.travel]
    if op == "time_average_velocity":
        return str(impl.time_average_velocity(x, a, v, backend=backend))
    if op == "jams":
        return [list(j) for j in spec.jams(x, boundary)]
    n, m = req.get("n"), req.get("m")
    if op == "lifetime":
        return spec.lifetime(x, n, m, a, v)
    if op == "basin_by_dynamics":
        return list(spec.basin_by_dynamics(x, n, m, a, v))
    if op == "basin":
        return spec.basin_by_theorem(x, n, m, a, req["cond"])
    if op == "weight":
        return spec.weight(x, n, m, a)
    raise KeyError(op)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--backend",
        default="numpy",
        choices=["auto", "numba", "numpy"],
        help="impl kernels (default numpy: no compile time at start-up)",
    )
    backend = parser.parse_args().backend
    for line in sys.stdin:
        req = json.loads(line)
        try:
            response = {"id": req["id"], "result": answer(req, backend)}
        except KeyError:
            response = {"id": req.get("id"), "unsupported": True}
        except spec.ModelError as err:
            response = {"id": req["id"], "error": str(err)}
        print(json.dumps(response), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
