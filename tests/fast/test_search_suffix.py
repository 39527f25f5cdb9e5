"""Theorem 2.1's exhaustive search by shared suffixes (search/suffix.py, search/suffix_kernels.py)
against the spec and against the fused kernel it replaces:

- per instance: every (window, jam) of every line window of up to 8 sites at a = 1/2 and
  7 at a = 1/3 (the slow tier; 6 and 5 in the fast tier, and a = 1, 2/3), v = 1: the
  walk's life-time, W(BA) and verdict for its prefix x[0, m] equal ``spec.lifetime`` and
  ``spec.lifetime_by_theorem`` on the window, for the printed, shifted and corrected
  readings, and every prefix the walk meets is one;
- per layer: instances, failures and the least failure equal the fused kernel's
  (``search.exhaustive`` with ``SUFFIX`` off), census of every layer, five a, a finer
  grid (q = 4 at a = 1/2) and a > 1;
- the same with the walk's pruning off, with other seed depths, and in pure Python
  (the kernels' ``py_func``);
- deliberately broken variants (a late-arrival test with >=, a leader ready one step
  early, a wrong count or least of the right completions) are caught by these checks.
"""

from __future__ import annotations

import dataclasses
from fractions import Fraction as F
from typing import Any

import pytest
from blank_traffic.search import enumerate as en
from blank_traffic.search import exhaustive as ex
from blank_traffic.search import suffix as sx
from blank_traffic.search import suffix_kernels as sk
from blank_traffic.search.registry import BY_ID

from blank_traffic import spec

CONDS = ("printed", "shifted", "corrected")
CLAIMS = {"printed": "thm-2.1", "shifted": "thm-2.1-shifted-cond", "corrected": "thm-2.1-corrected"}


def grid_of(a: F) -> en.Grid:
    return en.make_grid(a, F(1), a.denominator)


def walk_answers(grid: en.Grid, most: int) -> dict[str, dict[tuple[int, ...], tuple[Any, ...]]]:
    """cond -> prefix entries -> (n, life-time, W(BA), holds), prefixes of 1..most sites."""
    out: dict[str, dict[tuple[int, ...], tuple[Any, ...]]] = {c: {} for c in CONDS}
    for cond in CONDS:
        for length in range(1, most + 1):
            for entries, n, life, weight, ok in sx.prefix_answers(grid, cond, length):
                assert entries not in out[cond], entries  # each prefix met once
                out[cond][entries] = (n, life, weight, ok)
    return out


def window_mismatches(a: F, most: int) -> list[tuple[Any, ...]]:
    """Every instance (window, jam) of line windows of 1..most sites whose answer by the
    walk (for its prefix x[0, m]) differs from the spec's on the window; and the prefixes
    the walk met that are no instance's."""
    grid = grid_of(a)
    answers = walk_answers(grid, most)
    used: set[tuple[int, ...]] = set()
    bad: list[tuple[Any, ...]] = []
    for size in range(1, most + 1):
        lay = en.layer("line", size, grid)
        for rank in range(lay.count):
            entries = en.unrank(lay, rank)
            x = en.as_config(entries, grid.q)
            for n, m in spec.jams(x, "line"):
                life = spec.lifetime(x, n, m, a)
                prefix = entries[: m + 1]
                used.add(prefix)
                for cond in CONDS:
                    weight = spec.lifetime_by_theorem(x, n, m, a, cond)
                    want = (n, life, weight, life is not None and life == weight)
                    got = answers[cond].get(prefix)
                    if got != want:
                        bad.append((cond, spec.render(x, a), (n, m), got, want))
    for cond in CONDS:
        bad += [(cond, "not an instance's prefix", p) for p in set(answers[cond]) - used]
    return bad


@pytest.mark.parametrize(("a", "most"), [(F(1, 2), 6), (F(1, 3), 5), (F(1), 6), (F(2, 3), 5)])
def test_every_instance_is_the_spec(a: F, most: int) -> None:
    assert window_mismatches(a, most) == []


@pytest.mark.slow
@pytest.mark.parametrize(("a", "most"), [(F(1, 2), 8), (F(1, 3), 7)])
def test_every_instance_of_more_sites_is_the_spec(a: F, most: int) -> None:
    """25532 instances at a = 1/2 (27 s here); at a = 1/3 41355 instances of up to 7 sites
    (8 sites, 193335 instances, took 299 s: run once, not in the suite)."""
    assert window_mismatches(a, most) == []


def test_instances_of_a_window_are_prefix_and_completion() -> None:
    """The decomposition the layers rest on: the instances of L sites are the prefixes of
    l sites times the right completions of L - l, and the counts agree with spec.jams."""
    for a in (F(1, 2), F(1, 3), F(1)):
        grid = grid_of(a)
        for size in range(1, 8):
            lay = en.layer("line", size, grid)
            direct = sum(
                len(spec.jams(en.as_config(en.unrank(lay, r), grid.q), "line"))
                for r in range(lay.count)
            )
            split = sum(
                sx.prefixes(grid, ell) * sx.completions(grid, size - ell)
                for ell in range(1, size + 1)
            )
            assert split == direct, (a, size)


def test_least_completion_is_the_least_by_brute_force() -> None:
    """The least right completion (fewest particles, then lexicographic) of every length."""
    import itertools

    for a in (F(1, 2), F(1, 3)):
        grid = grid_of(a)
        symbols = [-1, *range(grid.q + 1)]
        for length in range(1, 6):
            found = []
            for tail in itertools.product(symbols, repeat=length):
                if (tail[0] >= 0 and tail[0] < grid.q) or tail[-1] < 0:
                    continue
                # after a jam's leader (velocity 0): admissible as a whole
                x = en.as_config((0, *tail), grid.q)
                if spec.is_admissible(x, 1, "line"):
                    found.append((sum(e >= 0 for e in tail), tail))
            assert len(found) == sx.completions(grid, length)
            assert min(found)[1] == sx.least_completion(grid, length)


def test_rank_inverts_unrank() -> None:
    for a in (F(1, 2), F(1, 3)):
        grid = grid_of(a)
        for size in range(1, 7):
            lay = en.layer("line", size, grid)
            assert [sx.rank(lay, en.unrank(lay, r)) for r in range(lay.count)] == list(
                range(lay.count)
            )


# --- layers: the suffix path against the fused kernel ------------------------------------------


def layer_tallies(cond: str, grid: en.Grid, most: int, suffix: bool) -> list[Any]:
    """The Tally of every layer 1..most (census: no stop at the first failure)."""
    claim = BY_ID[CLAIMS[cond]]
    state = ex.Progressing()
    out = []
    for size in range(1, most + 1):
        lay = en.layer("line", size, grid)
        if suffix:
            out.append(sx.run_layer(claim, lay, state))
        else:
            out.append(ex.run_layer(claim, lay, True, None, state))
    return out


def layer_mismatches(
    cases: list[tuple[str, en.Grid, int]], monkeypatch: pytest.MonkeyPatch
) -> list[Any]:
    bad = []
    for cond, grid, most in cases:
        monkeypatch.setattr(ex, "SUFFIX", False)
        fused = layer_tallies(cond, grid, most, suffix=False)
        monkeypatch.setattr(ex, "SUFFIX", True)
        walked = layer_tallies(cond, grid, most, suffix=True)
        pairs = enumerate(zip(walked, fused, strict=True))
        bad += [(cond, grid, i + 1, s, f) for i, (s, f) in pairs if s != f]
    return bad


LAYER_CASES = [
    (cond, grid_of(a), most)
    for cond in CONDS
    for a, most in ((F(1, 2), 10), (F(1, 3), 8), (F(1), 10), (F(2, 3), 8), (F(1, 4), 7))
]
#: a = 1/2 on the finer grid of multiples of 1/4 (q = 4 when v = 1/4 is searched beside
#: v = 1), and a > 1 (outside the registry's claims, inside the fast path's reach).
OTHER_GRIDS = [
    (cond, grid, most)
    for cond in CONDS
    for grid, most in ((en.Grid(2, 4, 4), 7), (en.Grid(3, 2, 2), 9), (en.Grid(2, 1, 1), 10))
]


def test_layers_are_the_fused_kernels(monkeypatch: pytest.MonkeyPatch) -> None:
    """Instances, failures and the least failure (its particles, rank and jam) of every
    layer; the printed and shifted readings fail from 2-4 sites on, so later layers' least
    failures come from shorter prefixes followed by their least completion."""
    assert layer_mismatches(LAYER_CASES, monkeypatch) == []
    failing = layer_tallies("printed", grid_of(F(1, 2)), 10, suffix=True)
    assert all(t.failures > 0 and t.least is not None for t in failing[2:])


def test_other_grids_are_the_fused_kernels(monkeypatch: pytest.MonkeyPatch) -> None:
    assert layer_mismatches(OTHER_GRIDS, monkeypatch) == []


def test_search_is_the_fused_kernels(monkeypatch: pytest.MonkeyPatch) -> None:
    """Whole searches, the first failing layer and census, as ``search`` reports them."""
    for cid in CLAIMS.values():
        for census in (False, True):
            runs = []
            for suffix in (True, False):
                monkeypatch.setattr(ex, "SUFFIX", suffix)
                layers: list[tuple[int, int, int]] = []
                result = ex.search(
                    BY_ID[cid], 9, ["1/2", "1/3", "1"], [1], census=census,
                    on_layer=lambda *row, layers=layers: layers.append(row),
                )  # fmt: skip
                runs.append((result.verdict, result.counterexample, result.instances, layers))
            assert runs[0] == runs[1], cid


def test_pruning_and_seed_depth_change_nothing() -> None:
    for a in (F(1, 2), F(1, 3)):
        grid = grid_of(a)
        for cond in CONDS:
            for length in (1, 2, 5, 9):
                runs = {
                    sx.prefix_stats(grid, cond, length, prune=prune, seed_depth=depth)
                    for prune in (True, False)
                    for depth in (1, 2, 3, 5)
                }
                assert len(runs) == 1, (a, cond, length, runs)
                ((stats, done),) = runs
                assert done and stats[0] == sx.prefixes(grid, length)


def test_budget_stops_between_seeds() -> None:
    grid = grid_of(F(1, 2))
    stats, done = sx.prefix_stats(grid, "corrected", 12, seed_depth=1, out_of_time=lambda: True)
    assert not done and 0 < stats[0] < sx.prefixes(grid, 12)


# --- pure Python, and broken variants caught ---------------------------------------------------


def pure_python(monkeypatch: pytest.MonkeyPatch) -> None:
    """Run the walk's own logic in Python (``py_func``), so a module attribute replaced
    by a test is the one called."""
    for name in ("phase_one", "walk", "push", "visit", "next_child", "set_root", "spell"):
        monkeypatch.setattr(sk, name, getattr(sk, name).py_func)


def test_pure_python_walk_is_the_compiled_one(monkeypatch: pytest.MonkeyPatch) -> None:
    grid = grid_of(F(1, 2))
    compiled = [sx.prefix_answers(grid, cond, 6) for cond in CONDS]
    pure_python(monkeypatch)
    assert [sx.prefix_answers(grid, cond, 6) for cond in CONDS] == compiled
    assert window_mismatches(F(1, 2), 5) == []


def late_arrival_ge(real: Any) -> Any:
    """push with the corrected basin's late-arrival test N_h + w(x_q) >= W (not >)."""

    def push(node: Any, traj: Any, wt: Any, d: int, g: int, e: int, p: int, q: int) -> int:
        steps = real(node, traj, wt, d, g, e, p, q)
        k = d + 1
        if node[d, sk.BF] == 0 and node[k, sk.JAM] == 0:
            weight = wt[0] * d + wt[node[0, sk.E]]
            if (node[k, sk.U] + 1) - (d + 2) + wt[e] >= weight:
                node[k, sk.BF], node[k, sk.BW] = 1, weight
        return int(steps)

    return push


def ready_early(real: Any) -> Any:
    """push with a joining particle ready one step early (it leads w - 1 steps)."""

    def push(node: Any, traj: Any, wt: Any, d: int, g: int, e: int, p: int, q: int) -> int:
        steps = real(node, traj, wt, d, g, e, p, q)
        if node[d + 1, sk.OPEN] == 1 and node[d, sk.OPEN] == 1:
            node[d + 1, sk.RDY] -= 1
        return int(steps)

    return push


@pytest.mark.parametrize("mutant", [late_arrival_ge, ready_early])
def test_a_broken_walk_is_caught(monkeypatch: pytest.MonkeyPatch, mutant: Any) -> None:
    real = sk.push.py_func
    pure_python(monkeypatch)
    monkeypatch.setattr(sk, "push", mutant(real))
    bad = window_mismatches(F(1, 2), 5)
    assert bad, mutant.__name__


def composed_least(grid: en.Grid, sites: int, failing: dict[int, tuple[Any, ...]]) -> Any:
    """By brute force: the least (particles, window, n) over the windows of ``sites``
    sites made of each failing prefix (entries, n) followed by any right completion."""
    import itertools

    symbols = [-1, *range(grid.q + 1)]
    keys = []
    for length, (entries, n) in failing.items():
        for tail in itertools.product(symbols, repeat=sites - length):
            window = entries + tail
            x = en.as_config(window, grid.q)
            if window[-1] < 0 or not spec.is_admissible(x, 1, "line"):
                continue
            if (n, length - 1) in spec.jams(x, "line"):
                keys.append((sum(e >= 0 for e in window), window, n))
    return min(keys)


def least_of_layer(grid: en.Grid, sites: int, failing: dict[int, tuple[Any, ...]]) -> Any:
    """suffix.run_layer's least failure when the prefixes ``failing`` (one per length
    below ``sites``) are the only failing ones: (particles, window, n)."""
    claim = BY_ID["thm-2.1-corrected"]  # no prefix of ``sites`` sites fails
    state = ex.Progressing()
    memo: dict[int, sx.Stats] = {}
    for length in range(1, sites):
        count, _, _ = sx.prefix_stats(grid, "corrected", length)[0]
        if length in failing:
            entries, n = failing[length]
            memo[length] = (count, 1, (sum(e >= 0 for e in entries), entries, n))
        else:
            memo[length] = (count, 0, None)
    state.memo[("theorem_2_1", "corrected", grid)] = memo
    lay = en.layer("line", sites, grid)
    found = sx.run_layer(claim, lay, state).least
    assert found is not None
    inst = ex.instance_of(claim, lay, found)
    return found.particles, tuple(en.unrank(lay, found.rank)), inst.jam[0] if inst.jam else None


#: Failing prefixes (entries, n) of 3 and 6 sites at a = 1/2 for a layer of 7: the least
#: window is the 3-site one followed by three holes and a particle at rest.
FAILING = {3: ((0, -1, 1), 2), 6: ((0, 0, -1, 0, -1, 0), 5)}


def test_the_least_of_a_layer_is_composed_as_brute_force_finds_it() -> None:
    grid = grid_of(F(1, 2))
    assert least_of_layer(grid, 7, FAILING) == composed_least(grid, 7, FAILING)
    assert least_of_layer(grid, 7, FAILING)[1] == (0, -1, 1, -1, -1, -1, 0)


def test_broken_completions_are_caught(monkeypatch: pytest.MonkeyPatch) -> None:
    cases = [("printed", grid_of(F(1, 2)), 6), ("corrected", grid_of(F(1, 2)), 6)]
    real_count, real_least = sx.completions, sx.least_completion
    monkeypatch.setattr(sx, "completions", lambda g, d: real_count(g, d) + (d == 3))
    assert layer_mismatches(cases, monkeypatch)
    monkeypatch.setattr(sx, "completions", real_count)
    # the greatest one-particle completion instead of the least
    monkeypatch.setattr(
        sx,
        "least_completion",
        lambda g, d: real_least(g, d)[:-1] + (g.q,) if d > 1 else real_least(g, d),
    )
    grid = grid_of(F(1, 2))
    assert least_of_layer(grid, 7, FAILING) != composed_least(grid, 7, FAILING)


def test_the_engine_uses_the_suffix_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """search() on a Theorem 2.1 claim goes through suffix.run_layer (and not with SUFFIX
    off, nor for v = 2 where the grid's velocity 1 no longer forces exactly one hole)."""
    calls: list[int] = []
    real = sx.run_layer

    def spy(claim: Any, lay: Any, state: Any) -> Any:
        calls.append(lay.sites)
        return real(claim, lay, state)

    monkeypatch.setattr(sx, "run_layer", spy)
    ex.search(BY_ID["thm-2.1-corrected"], 4, ["1/2"], [1])
    assert calls == [1, 2, 3, 4]
    monkeypatch.setattr(ex, "SUFFIX", False)
    ex.search(BY_ID["thm-2.1-corrected"], 4, ["1/2"], [1])
    assert calls == [1, 2, 3, 4]
    monkeypatch.setattr(ex, "SUFFIX", True)
    wide = dataclasses.replace(
        BY_ID["thm-2.1-corrected"],
        domain=dataclasses.replace(BY_ID["thm-2.1-corrected"].domain, v_ok=lambda v: True),
    )
    lay = en.layer("line", 3, en.make_grid(F(1, 2), F(2), 2))
    assert not sx.applies(wide, lay)


def test_the_work_estimate_counts_the_walk_on_the_suffix_path() -> None:
    """--max-work estimates a suffix layer by the prefixes it walks (L + ceil(v/a) each) and
    any other layer by its instances (L (L + ceil(v/a)) each); on a cluster the fused kernel
    runs, so the larger estimate holds there."""
    from blank_traffic.search import engines
    from blank_traffic.spec.limits import COMMAND_MAX_SITE_STEPS

    claim = BY_ID["thm-2.1-corrected"]
    grid = grid_of(F(1, 2))
    half, one = (F(1, 2),), (F(1),)
    walk = sum(sx.prefixes(grid, size) * (size + 2) for size in range(1, 11))
    listed = sum(en.layer("line", s, grid).count * s * (s + 2) for s in range(1, 11))
    assert engines.search_work(claim, "exhaustive", 10, half, one, 1, 10**30) == walk
    fused = engines.search_work(claim, "exhaustive", 10, half, one, 1, 10**30, "tcp://h:1")
    assert fused == listed > 10 * walk
    # thm-2.1-corrected at 16 sites, a = 1/2 runs under the default; 18 sites needs more
    work = [engines.search_work(claim, "exhaustive", n, half, one, 1, 10**30) for n in (16, 18)]
    assert work[0] < COMMAND_MAX_SITE_STEPS < work[1]


def test_the_unpruned_walk_pushes_every_prefix_once() -> None:
    """bench's node count (suffix.walk_work): every prefix of 2..L sites is pushed once (the
    roots, of 1 site, are set up), and at least one particle step is simulated per open
    parent; a walk that skipped or repeated a subtree would count otherwise."""
    for a, most in ((F(1, 2), 7), (F(1, 3), 6), (F(1), 8)):
        grid = grid_of(a)
        nodes, steps = sx.walk_work(grid, most)
        assert nodes == sum(sx.prefixes(grid, ell) for ell in range(2, most + 1))
        assert steps > 0
