"""docs/figures/: the pictures of docs/HYSTERESIS.md and the exact data behind each.

``python -m blank_traffic.experiments.figures docs/figures`` (``make figures``) writes
NAME.json (the data, exact) and NAME.png for every entry of ``FIGURES``; the test
``tests/slow/test_experiments_figures.py`` checks that the committed JSON equals what the code
produces now.  All figures are small, so the data takes seconds.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path
from typing import Any

import blank_traffic.spec as spec
from blank_traffic.paper.figures import FIG2, PERIOD6
from blank_traffic.spec.constructions import free

from .common import frac

HALF = Fraction(1, 2)
#: Keys that differ from run to run (where and when it ran), left out of comparisons.
VOLATILE = ("provenance", "rings_per_second")


def introduction() -> dict[str, Any]:
    """Section 1: the ring 01..1. with a = 1/2, v = 1 (period 2 from the 2nd iterate)."""
    states = spec.orbit(spec.parse(PERIOD6[0], HALF), HALF, 1, 8)
    return {"a": "1/2", "v": "1", "rows": [spec.render(s, HALF, " ") for s in states]}


def fig2(reading: str) -> dict[str, Any]:
    """Fig. 2 recomputed from its first row by ``spec.signed_step`` under ``reading``
    (docs/ERRATA.md E1-E3); the run stops when a row is not admissible."""
    particles = spec.parse_signed(FIG2[0], HALF)
    rows = [[[site, frac(x)] for site, x in particles]]
    admissible = True
    for _ in range(6):
        if not spec.signed_admissible(particles):
            admissible = False
            break
        particles = spec.signed_step(particles, HALF, 1, reading)
        rows.append([[site, frac(x)] for site, x in particles])
    if admissible and not spec.signed_admissible(particles):
        admissible = False
    return {
        "a": "1/2",
        "v": "1",
        "reading": reading,
        "first": 0,
        "width": 21,
        "rows": rows,
        "last_admissible": admissible,
    }


def fig4(first_row: str) -> dict[str, Any]:
    """Fig. 4: the line dynamics of a jam until it dissolves, with the jam and its basin
    of attraction (Theorem 2.1, ``spec.basin_by_theorem``) in each row."""
    x = spec.parse(first_row, HALF)
    n, m = spec.jams(x)[-1]
    history = list(spec.jam_history(x, n, m, HALF, 1, 20))
    rows = []
    for t, (state, jam) in enumerate(history):
        k = spec.basin_by_theorem(state, jam[0], jam[1], HALF)
        rows.append(
            {
                "t": t,
                "state": spec.render(state, HALF, " "),
                "jam": list(jam),
                "basin": [k, jam[1]] if k is not None else None,
            }
        )
    end = spec.orbit(x, HALF, 1, len(history), "line")[-1]
    rows.append(
        {"t": len(history), "state": spec.render(end, HALF, " "), "jam": None, "basin": None}
    )
    return {"a": "1/2", "v": "1", "first": first_row, "rows": rows}


def jam_growth() -> dict[str, Any]:
    """End of Section 4: free particles at the even sites (a = 1/2, v = 1), velocity 0 at
    site 0; on a ring of 80 sites the jam grows by one particle per step and loses one per
    two steps, i.e. by 1/2 per step, until it fills the ring's supply."""
    x = free(HALF, 80)
    x = (Fraction(0), *x[1:])
    states = spec.orbit(x, HALF, 1, 40)
    lengths = []
    for s in states:
        found = spec.jams(s, "ring")
        lengths.append(max((b - a + 1 for a, b in found), default=0))
    return {
        "a": "1/2",
        "v": "1",
        "rows": [spec.render(s, HALF, " ") for s in states],
        "longest_jam": lengths,
    }


def fd_small() -> dict[str, Any]:
    from .common import parse_densities
    from .fd import fundamental_diagram_experiment

    return fundamental_diagram_experiment(
        HALF,
        1,
        60,
        parse_densities("0.05:0.95:0.05"),
        ["free", "jammed", "random", "random-velocities", "perturbed"],
        seeds=3,
    )


def loop_small() -> dict[str, Any]:
    from .hysteresis import hysteresis_experiment

    return hysteresis_experiment(HALF, 1, 60, "gentle", [0])


def loop_maximal_small() -> dict[str, Any]:
    from .hysteresis import hysteresis_experiment

    return hysteresis_experiment(HALF, 1, 60, "maximal", [0])


def atlas_small() -> dict[str, Any]:
    from .atlas import atlas_experiment

    return atlas_experiment(HALF, 2, 7)


FIGURES: dict[str, Callable[[], dict[str, Any]]] = {
    "introduction": introduction,
    "fig2-figure": lambda: fig2("figure"),
    "fig2-literal": lambda: fig2("literal"),
    "fig4-left": lambda: fig4("...1..0"),
    "fig4-right": lambda: fig4(".0...00"),
    "jam-growth": jam_growth,
    "fd": fd_small,
    "loop": loop_small,
    "loop-maximal": loop_maximal_small,
    "atlas": atlas_small,
}


def draw(name: str, data: dict[str, Any], path: str) -> None:
    """The picture of figure ``name`` from its data."""
    from blank_traffic.support import plot

    a = Fraction(data["a"]) if "a" in data else None
    if name in ("introduction", "jam-growth"):
        states = [spec.parse(row, HALF) for row in data["rows"]]
        title = {
            "introduction": "Introduction: the ring 01..1., a = 1/2, v = 1",
            "jam-growth": "Section 4: one particle at rest among free ones, a = 1/2 (ring of 80)",
        }[name]
        plot.space_time(states, a, data["v"], path, title=title)
    elif name.startswith("fig2"):
        plot.signed_space_time(data, path)
    elif name.startswith("fig4"):
        plot.basin_figure(data, path)
    elif name == "fd":
        plot.fd_figure(data, path)
    elif name in ("loop", "loop-maximal"):
        plot.loop_figure(data, path)
    elif name == "atlas":
        plot.atlas_figure(data, path)


# --- the headline picture: the maximal loops at L = 1000 (docs/HYSTERESIS.md, section 2) ---

#: (a, L, v values) of the headline picture.
HEADLINE = ("1/2", 1000, (1, 2, 3))


def finite_diagram(a: Fraction, v: int, length: int) -> list[list[str]]:
    """Every (rho, V) of the finite-L fundamental diagram (ring-fd for v = 1, ring-atlas
    for v > 1: conjectures checked on small rings, docs/RING-LAWS.md), as "p/q" pairs."""
    from .laws import atlas_ring, fd_ring

    out: list[list[str]] = []
    for m in range(1, length + 1):
        values = fd_ring(length, m, a) if v == 1 else atlas_ring(length, m, a, v)
        out.extend([frac(Fraction(m, length)), frac(x)] for x in sorted(values))
    return out


def maximal_loops(a: str = HEADLINE[0], length: int = HEADLINE[1]) -> dict[str, Any]:
    """The maximal loop for each v of ``HEADLINE``, compact: per path [M, V] pairs."""
    from blank_traffic.support.output import provenance

    from .hysteresis import loop

    out: list[dict[str, Any]] = []
    for v in HEADLINE[2]:
        lp = loop((a, str(v), length, "maximal", 0))
        out.append(
            {
                "v": str(v),
                "leave_up": lp["leave_up"],
                "return_down": lp["return_down"],
                "up": [[r["particles"], r["V"]] for r in lp["up"]],
                "down": [[r["particles"], r["V"]] for r in lp["down"]],
                "largest_transient": max(r["transient"] for r in lp["up"] + lp["down"]),
            }
        )
    return {"provenance": provenance(), "a": a, "length": length, "loops": out}


def headline_figure(data: dict[str, Any], path: str) -> None:
    """One panel per v: (e:00) in grey (plot.draw_fd), the finite-L diagram's values as
    small grey dots, the maximal loop going up (blue) and coming down (red)."""
    from blank_traffic.support import plot

    plt = plot._pyplot()
    a, length = Fraction(data["a"]), data["length"]
    loops = data["loops"]
    fig, axes = plt.subplots(1, len(loops), figsize=(5.2 * len(loops), 4.4))
    for ax, lp in zip(axes, loops, strict=True):
        v = int(lp["v"])
        plot.draw_fd(ax, a, Fraction(v), labels=ax is axes[0])
        dots = finite_diagram(a, v, length)
        ax.scatter(
            [float(Fraction(r)) for r, _ in dots],
            [float(Fraction(x)) for _, x in dots],
            s=1.5,
            color="0.55",
            zorder=2,
            label="finite-L values (docs/RING-LAWS.md)" if ax is axes[0] else None,
        )
        for key, colour, name in (("up", "tab:blue", "adding"), ("down", "tab:red", "removing")):
            xs = [m / length for m, _ in lp[key]]
            ys = [float(Fraction(x)) for _, x in lp[key]]
            ax.plot(xs, ys, color=colour, lw=1.1, zorder=3, label=name if ax is axes[0] else None)
        ax.set_title(
            f"v = {v}: leaves at {lp['leave_up']}, returns at {lp['return_down']}", fontsize=10
        )
    axes[0].legend(loc="upper right", fontsize=7, framealpha=0.9)
    fig.suptitle(f"The maximal loop, a = {data['a']}, L = {length}", fontsize=11)
    plot._save(fig, path)


def stable(data: dict[str, Any]) -> dict[str, Any]:
    """``data`` without the keys that change from run to run (``VOLATILE``)."""
    return {k: v for k, v in data.items() if k not in VOLATILE}


def main(argv: list[str] | None = None) -> int:
    from blank_traffic.support.output import write_json

    args = sys.argv[1:] if argv is None else argv
    if args[:1] == ["maximal"]:  # the headline picture: docs/hysteresis/maximal-a1_2-L1000
        folder = Path(args[1] if len(args) > 1 else "docs/hysteresis")
        name = f"maximal-a{HEADLINE[0].replace('/', '_')}-L{HEADLINE[1]}"
        data = maximal_loops()
        write_json(folder / f"{name}.json", data)
        headline_figure(data, str(folder / f"{name}.png"))
        print(f"wrote {folder / name}.json and .png")
        return 0
    folder = Path(args[0] if args else "docs/figures")
    folder.mkdir(parents=True, exist_ok=True)
    for name, make in FIGURES.items():
        data = make()
        write_json(folder / f"{name}.json", data)
        draw(name, data, str(folder / f"{name}.png"))
        print(f"wrote {folder / name}.json and .png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
