"""The one plotting module: pictures drawn from the exact results (JSON-ready dicts).

matplotlib is imported inside the functions (Agg backend), so importing this module costs
nothing; without matplotlib every function raises a one-line ModelError naming the extra.
Files are written atomically (``output.atomic_path``); the format follows the suffix
(``.png`` or ``.svg``).  The numbers are exact in the data and floats only on the page.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from blank_traffic.spec import ModelError, gamma1, gamma2, positive, to_fraction
from blank_traffic.spec.jams import w

FORMATS = ("png", "svg")
MARKERS = {
    "free": ("o", "tab:blue"),
    "jammed": ("s", "tab:red"),
    "random": ("x", "tab:green"),
    "random-velocities": ("+", "tab:purple"),
    "perturbed": ("^", "tab:orange"),
}


def _pyplot() -> Any:
    from blank_traffic.support.extras import require

    matplotlib = require("matplotlib", "pictures")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: str) -> None:
    from blank_traffic.support.output import atomic_path

    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        raise ModelError(f"{path}: pictures are .png or .svg files, not {suffix!r}")
    plt = _pyplot()
    try:
        with atomic_path(path) as temp:
            fig.savefig(temp, format=suffix, dpi=150, bbox_inches="tight")
    finally:
        plt.close(fig)


def _f(x: object) -> float:
    return float(Fraction(str(x)))


def draw_fd(ax: Any, a: Fraction, v: Fraction, *, labels: bool = True) -> None:
    """(e:00) as Fig. 3 draws it: the upper branch V = v on [0, gamma_2], the lower
    branch min{v, (1/rho - 1)/w} on [gamma_1, 1], gamma_1 and gamma_2 marked by dotted
    verticals, the coexistence interval shaded."""
    g1, g2, ww = float(gamma1(a, v)), float(gamma2(v)), w(0, a)
    vf = float(v)
    ax.axvspan(g1, g2, color="0.92", zorder=0, label="coexistence" if labels else None)
    ax.plot(
        [0, g2],
        [vf, vf],
        color="0.35",
        lw=3.0,
        alpha=0.6,
        zorder=1,
        label="(e:00) upper branch" if labels else None,
    )
    n = 200
    rhos = [g1 + (1 - g1) * k / n for k in range(n + 1)]
    ax.plot(
        rhos,
        [min(vf, (1 / r - 1) / ww) for r in rhos],
        color="0.35",
        lw=3.0,
        alpha=0.35,
        zorder=1,
        label="(e:00) lower branch" if labels else None,
    )
    for g, name in ((g1, r"$\gamma_1$"), (g2, r"$\gamma_2$")):
        ax.axvline(g, color="0.4", lw=0.8, ls=":", zorder=1)
        ax.annotate(name, (g, 0), xytext=(2, 3), textcoords="offset points", fontsize=9)
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.03 * vf, 1.08 * vf)
    ax.set_xlabel(r"density $\rho$")
    ax.set_ylabel(r"time-average velocity $V$")


def _figure() -> tuple[Any, Any]:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    return fig, ax


def fd_figure(data: dict[str, Any], path: str) -> None:
    """Fig. 3 by experiment: V against rho, one marker per start family, over (e:00)."""
    p = data["parameters"]
    a, v = positive(p["a"], "a"), positive(p["v"], "v")
    fig, ax = _figure()
    draw_fd(ax, a, v)
    families = [f for f in MARKERS if any(pt["family"] == f for pt in data["points"])]
    for family in families:
        pts = [pt for pt in data["points"] if pt["family"] == family]
        marker, colour = MARKERS[family]
        style: dict[str, Any] = (
            {"facecolors": "none", "edgecolors": colour} if marker in "os^" else {"color": colour}
        )
        ax.scatter(
            [_f(pt["density"]) for pt in pts],
            [_f(pt["V"]) for pt in pts],
            marker=marker,
            s=22,
            linewidths=1.0,
            zorder=3,
            label=family,
            **style,
        )
    seeds = f", {p['seeds']} seeds" if any(f.startswith("random") for f in families) else ""
    ax.set_title(f"Fundamental diagram: a = {p['a']}, v = {p['v']}, L = {p['length']}{seeds}")
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    _save(fig, path)


def _arrows(ax: Any, xs: list[float], ys: list[float], colour: str, count: int = 6) -> None:
    n = len(xs)
    if n < 3:
        return
    for k in range(1, count + 1):
        i = min(n - 2, k * n // (count + 1))
        ax.annotate(
            "",
            xy=(xs[i + 1], ys[i + 1]),
            xytext=(xs[i], ys[i]),
            arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 1.2, "mutation_scale": 14},
            zorder=4,
        )


def loop_figure(data: dict[str, Any], path: str) -> None:
    """The hysteresis loop over (e:00): upward path blue, downward path red, arrows."""
    p = data["parameters"]
    a, v = positive(p["a"], "a"), positive(p["v"], "v")
    fig, ax = _figure()
    draw_fd(ax, a, v)
    loops = data["loops"]
    alpha = 1.0 if len(loops) == 1 else max(0.15, 1.5 / len(loops))
    for k, lp in enumerate(loops):
        for key, colour, name in (
            ("up", "tab:blue", "adding (up)"),
            ("down", "tab:red", "removing (down)"),
        ):
            xs = [_f(r["density"]) for r in lp[key]]
            ys = [_f(r["V"]) for r in lp[key]]
            ax.plot(
                xs, ys, color=colour, lw=1.1, alpha=alpha, zorder=2, label=name if k == 0 else None
            )
            if k == 0:
                _arrows(ax, xs, ys, colour)
    title = f"Hysteresis loop: a = {p['a']}, v = {p['v']}, L = {p['length']}, {p['protocol']}"
    if len(loops) > 1:
        title += f" ({len(loops)} seeds)"
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    _save(fig, path)


def random_starts_figure(datasets: Sequence[dict[str, Any]], path: str) -> None:
    """The fraction of random rings ending on the upper branch against rho, with 95%
    Wilson intervals, one series per (family, L); gamma_1 and gamma_2 marked."""
    fig, ax = _figure()
    first = datasets[0]["parameters"]
    a, v = positive(first["a"], "a"), positive(first["v"], "v")
    g1, g2 = float(gamma1(a, v)), float(gamma2(v))
    ax.axvspan(g1, g2, color="0.92", zorder=0)
    for g, name in ((g1, r"$\gamma_1$"), (g2, r"$\gamma_2$")):
        ax.axvline(g, color="0.4", lw=0.8, ls=":")
        ax.annotate(name, (g, 1.0), xytext=(2, -12), textcoords="offset points", fontsize=9)
    for data in datasets:
        length = data["parameters"]["length"]
        for family in ("random", "random-velocities"):
            rows = [r for r in data["random_starts"] if r["family"] == family]
            if not rows:
                continue
            xs = [_f(r["density"]) for r in rows]
            ys = [_f(r["fraction"]) for r in rows]
            lo = [y - float(r["wilson95"][0]) for y, r in zip(ys, rows, strict=True)]
            hi = [float(r["wilson95"][1]) - y for y, r in zip(ys, rows, strict=True)]
            ax.errorbar(
                xs,
                ys,
                yerr=[lo, hi],
                marker="o" if family == "random" else "s",
                ms=3.5,
                lw=1,
                capsize=2,
                label=f"{family}, L = {length}",
            )
    shown = [_f(r["density"]) for data in datasets for r in data["random_starts"]]
    left, right = min([g1, *shown]), max([g2, *shown])
    ax.set_xlim(left - 0.05 * (right - left), right + 0.05 * (right - left))
    ax.set_ylim(-0.03, 1.05)
    ax.set_xlabel(r"density $\rho$")
    ax.set_ylabel("fraction on the upper branch (V = v)")
    seeds = datasets[0]["parameters"]["seeds"]
    ax.set_title(f"Random starts: a = {first['a']}, v = {first['v']}, {seeds} rings per point")
    ax.legend(fontsize=7, loc="center right")
    _save(fig, path)


def atlas_figure(data: dict[str, Any], path: str) -> None:
    """Every (rho, V) of the atlas over (e:00); values (e:00) does not give in red."""
    p = data["parameters"]
    a, v = positive(p["a"], "a"), positive(p["v"], "v")
    fig, ax = _figure()
    draw_fd(ax, a, v)
    on: list[tuple[float, float]] = []
    off: list[tuple[float, float]] = []
    for row in data["densities"]:
        for value in row["V"]:
            (on if value in row["fd"] else off).append((_f(row["density"]), _f(value)))
    if on:
        ax.scatter(*zip(*on, strict=True), s=14, color="tab:blue", zorder=3, label="V on (e:00)")
    if off:
        ax.scatter(
            *zip(*off, strict=True),
            s=18,
            marker="D",
            color="tab:red",
            zorder=3,
            label="V beyond (e:00)",
        )
    ax.set_title(
        f"Atlas of time-average velocities: a = {p['a']}, v = {p['v']}, "
        f"all rings up to {p['max_length']} sites"
    )
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    _save(fig, path)


def _grid_image(
    image: Any, vmin: float, vmax: float, cmap_name: str, title: str, first: int = 0
) -> tuple[Any, Any]:
    """A space-time image (rows = time, downward), masked cells blank, with a colour bar."""
    plt = _pyplot()
    import numpy as np

    steps, width = image.shape
    height = min(9.0, 1.4 + 0.24 * steps)
    fig, ax = plt.subplots(figsize=(min(12.0, 2.0 + 0.26 * width), height))
    cmap = plt.get_cmap(cmap_name).with_extremes(bad="white")
    shown = ax.imshow(
        np.ma.masked_invalid(image),
        cmap=cmap,
        vmin=vmin,
        vmax=vmax,
        aspect="auto",
        interpolation="nearest",
        extent=(first - 0.5, first + width - 0.5, steps - 0.5, -0.5),
    )
    ax.set_xlabel("site i")
    ax.set_ylabel("time t")
    ax.set_title(title, fontsize=10)
    if width <= 90:
        ax.set_xticks(range(first, first + width, max(1, width // 15)))
    ax.set_yticks(range(0, steps, max(1, steps // 12)))
    if width <= 90 and steps <= 90:
        ax.set_xticks([first + x - 0.5 for x in range(width + 1)], minor=True)
        ax.set_yticks([y - 0.5 for y in range(steps + 1)], minor=True)
        ax.grid(which="minor", color="0.85", lw=0.4)
    ax.tick_params(which="minor", length=0)
    bar = fig.colorbar(shown, ax=ax, fraction=0.04, pad=0.02)
    bar.set_label("velocity")
    return fig, ax


def space_time(
    states: Sequence[Sequence[object]],
    a: object,
    v: object,
    path: str,
    *,
    title: str | None = None,
) -> None:
    """The space-time diagram of ``states`` (spec configurations, one per time step) in
    the paper's orientation: time downward, one column per site; particles coloured by
    velocity (colour bar), holes blank."""
    import numpy as np

    vmax = positive(v, "v")
    acc = positive(a, "a")
    if not states:
        raise ModelError("space_time needs at least one state")
    width = max(len(s) for s in states)
    image = np.full((len(states), width), np.nan)
    for t, state in enumerate(states):
        for i, x in enumerate(state):
            value = to_fraction(x, f"site {i}")
            if value >= 0:
                image[t, i] = float(value)
    name = title or f"Space-time diagram: a = {acc}, v = {vmax}"
    fig, _ = _grid_image(image, 0.0, float(vmax), "viridis", name)
    _save(fig, path)


def signed_space_time(data: dict[str, Any], path: str) -> None:
    """Fig. 2 from ``experiments.figures.fig2`` data: signed velocities (diverging
    colours, -v to v), holes blank, the sites first..first+width-1."""
    import numpy as np

    first, width = data["first"], data["width"]
    v = float(Fraction(data["v"]))
    image = np.full((len(data["rows"]), width), np.nan)
    for t, row in enumerate(data["rows"]):
        for site, x in row:
            if first <= site < first + width:
                image[t, site - first] = _f(x)
    note = "" if data["last_admissible"] else "; the last row is not admissible (E4)"
    title = f"Fig. 2, reading '{data['reading']}': a = {data['a']}, v = {data['v']}{note}"
    fig, _ = _grid_image(image, -v, v, "coolwarm", title, first)
    _save(fig, path)


def basin_figure(data: dict[str, Any], path: str) -> None:
    """Fig. 4 from ``experiments.figures.fig4`` data: the line dynamics of a jam, the jam
    outlined in black and its basin of attraction (Theorem 2.1) bracketed in red."""
    import numpy as np
    from matplotlib.patches import Rectangle

    a = Fraction(data["a"])
    rows = [spec_parse(r["state"], a) for r in data["rows"]]
    width = max(len(r) for r in rows)
    lo = min([0, *(r["basin"][0] for r in data["rows"] if r["basin"])])
    image = np.full((len(rows), width - lo), np.nan)
    for t, state in enumerate(rows):
        for i, x in enumerate(state):
            if x >= 0:
                image[t, i - lo] = float(x)
    fig, ax = _grid_image(image, 0.0, float(Fraction(data["v"])), "viridis", "", lo)
    for r in data["rows"]:
        t = r["t"]
        if r["jam"]:
            n, m = r["jam"]
            ax.add_patch(Rectangle((n - 0.5, t - 0.45), m - n + 1, 0.9, fill=False, lw=1.6, ec="k"))
        if r["basin"]:
            k, m = r["basin"]
            ax.annotate("[", (k - 0.5, t), color="tab:red", fontsize=13, ha="center", va="center")
            ax.annotate("]", (m + 0.5, t), color="tab:red", fontsize=13, ha="center", va="center")
    ax.set_title(
        f"Fig. 4: jam (box) and its basin (red brackets, Theorem 2.1), a = {data['a']}, "
        f"start {data['first']}",
        fontsize=10,
    )
    _save(fig, path)


def spec_parse(text: str, a: Fraction) -> Any:
    from blank_traffic.spec import parse

    return parse(text, a)
