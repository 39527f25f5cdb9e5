"""Run mutmut on spec/, impl/, proofs/encode.py and proofs/lifetimes.py (``make mutation``).

mutmut 3 names a mutant after its file's path (``spec/model.py`` -> ``spec.model``) and
records which tests reach a function by the function's runtime module
(``blank_traffic.spec.model``).  The repository maps ``spec/`` to ``blank_traffic.spec``
(pyproject package-dir), so the two names differ and every mutant would be "no tests".
This script therefore stages the package in its installed shape,

    build/mutation/blank_traffic/{*.py, spec/, support/, paper/, impl/, proofs/}, tests/,
    pyproject.toml

and runs mutmut there: mutmut copies that tree to build/mutation/mutants/ and puts it first
on sys.path, ahead of the editable install's finder, so the tests import the mutated copy.
The mutmut settings are [tool.mutmut] in pyproject.toml (paths relative to the staged
tree); ``TARGET`` narrows ``only_mutate`` to one part.

    python tools/mutation.py spec|impl|proofs|all [--max-children N] [--mutants NAME ...]
                             [--stage DIR] [--tests FILE ...]

Writes results-TARGET.txt in the stage directory (build/mutation unless --stage: one
directory per concurrent run) with every mutant and its status, and prints the counts,
the score and the wall time.  Killed means a test failed, timed out, or the
mutant crashed the test process; the score is killed / (all - skipped), so a mutant that
no selected test reaches counts as a survivor.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STAGE = ROOT / "build" / "mutation"

TARGETS = {
    "spec": ["blank_traffic/spec/*"],
    "impl": ["blank_traffic/impl/*"],
    "proofs": ["blank_traffic/proofs/encode.py", "blank_traffic/proofs/lifetimes.py"],
}
TARGETS["all"] = [p for name in ("spec", "impl", "proofs") for p in TARGETS[name]]

#: The tests each part's mutants are run against: the fast ones that reach it (a mutant
#: reruns every selected test that reaches its function; the engine tests take a minute).
TESTS = {
    "spec": [
        "tests/fast/test_spec_properties.py",
        "tests/fast/test_paper_examples.py",
        "tests/fast/test_bad_input.py",
        "tests/fast/test_impl_errors.py",
        "tests/fast/test_mutants_spec.py",
        # the tests that reach spec/constructions.py (the start families), the corrected
        # Theorem 2.1 (basin_corrected) and the limits' messages: without them 537 mutants
        # were "no tests" at b09077e; with them the run at 48557b1 reached every mutant
        "tests/fast/test_experiments_constructions.py",
        "tests/fast/test_errata.py",
        "tests/fast/test_limits.py",
    ],
    # test_impl.py's Hypothesis properties take about 4 s a mutant (1856 mutants: two hours
    # on one core); test_mutants_impl.py holds impl against the spec on a fixed table of
    # inputs (both backends, rings, lines, batches, cycles) in about 5 s for all mutants.
    "impl": ["tests/fast/test_impl_errors.py", "tests/fast/test_mutants_impl.py"],
    "proofs": ["tests/fast/test_proofs_encode.py", "tests/fast/test_mutants_proofs.py"],
}
TESTS["all"] = sorted({t for name in ("spec", "impl", "proofs") for t in TESTS[name]})
MAX_EXAMPLES = 25

KILLED = {"killed", "timeout", "segfault", "caught by type check"}


def toml_list(values: list[str]) -> str:
    return "[" + ", ".join(f'"{v}"' for v in values) + "]"


def stage(target: str, where: Path, tests: list[str]) -> None:
    """Copy the package into ``where`` in its installed layout (keeps mutants/ if the
    sources are unchanged, so an interrupted run resumes)."""
    where.mkdir(parents=True, exist_ok=True)
    pkg = where / "blank_traffic"
    if pkg.exists():
        shutil.rmtree(pkg)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ROOT / "blank_traffic", pkg, ignore=ignore)
    for part in ("spec", "support", "paper", "impl", "proofs"):
        shutil.copytree(ROOT / part, pkg / part, ignore=ignore)
    if (where / "tests").exists():
        shutil.rmtree(where / "tests")
    shutil.copytree(ROOT / "tests", where / "tests", ignore=ignore)
    # Fewer Hypothesis examples per property (still derandomized): each mutant reruns the
    # tests that reach it, so the default 100 examples would make a run take hours.
    with open(where / "tests" / "conftest.py", "a", encoding="utf-8") as conftest:
        conftest.write(
            '\nsettings.register_profile("mutation", parent=settings.get_profile("blank-traffic"),'
            f" max_examples={MAX_EXAMPLES})\n"
            'settings.load_profile("mutation")\n'
        )
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    only = f"only_mutate = {toml_list(TARGETS[target])}"
    text, n = re.subn(r"^only_mutate = \[.*?\]$", only, text, flags=re.M | re.S)
    if n != 1:
        sys.exit("pyproject.toml: [tool.mutmut] needs one only_mutate = [...] line")
    selection = toml_list(tests)
    text, n = re.subn(
        r"^pytest_add_cli_args_test_selection = \[.*?\]$",
        f"pytest_add_cli_args_test_selection = {selection}",
        text,
        flags=re.M | re.S,
    )
    if n != 1:
        sys.exit("pyproject.toml: [tool.mutmut] needs pytest_add_cli_args_test_selection")
    # The staged tree has no README.md: collect only the selected test files.
    text = text.replace('testpaths = ["tests", "README.md"]', 'testpaths = ["tests"]')
    text = text.replace(' --doctest-glob=README.md"', '"')
    (where / "pyproject.toml").write_text(text, encoding="utf-8")


def main() -> int:
    parser = argparse.ArgumentParser(description="mutation testing with mutmut (see docstring)")
    parser.add_argument("target", choices=sorted(TARGETS))
    parser.add_argument("--max-children", type=int, default=1)
    parser.add_argument("--fresh", action="store_true", help="forget earlier results")
    parser.add_argument(
        "--mutants",
        nargs="+",
        default=[],
        help="run only these mutants (names as mutmut prints them, globs allowed), e.g. the "
        "survivors of an earlier run after adding tests",
    )
    parser.add_argument(
        "--stage",
        type=Path,
        default=STAGE,
        help="the directory to stage and run in (default build/mutation); one per concurrent "
        "run, since mutmut keeps its results there",
    )
    parser.add_argument(
        "--tests",
        nargs="+",
        default=None,
        help="run the mutants against these test files instead of the target's selection "
        "(a subset kills fewer: its survivors are only 'not killed by the subset'; use a "
        "stage of its own, since a new selection resets mutmut's results)",
    )
    args = parser.parse_args()
    where = args.stage.resolve()
    if args.fresh and (where / "mutants").exists():
        shutil.rmtree(where / "mutants")
    stage(args.target, where, args.tests or TESTS[args.target])
    mutmut = Path(sys.executable).parent / "mutmut"
    start = time.monotonic()
    run = subprocess.run(
        [str(mutmut), "run", "--max-children", str(args.max_children), *args.mutants],
        cwd=where,
        check=False,
    )
    elapsed = time.monotonic() - start
    listing = subprocess.run(
        [str(mutmut), "results", "--all", "true"],
        cwd=where,
        check=False,
        capture_output=True,
        text=True,
    ).stdout
    patterns = [re.compile(p.replace(".", r"\.").replace("*", ".*")) for p in TARGETS[args.target]]
    rows = []
    for line in listing.splitlines():
        name, _, status = line.strip().rpartition(": ")
        path = "/".join(name.split(".")[:-1]).split("/x_")[0].split("/xǁ")[0]
        if name and any(p.match(path + ".py") or p.match(path + "/") for p in patterns):
            rows.append((name, status))
    (where / f"results-{args.target}.txt").write_text(
        "".join(f"{n}: {s}\n" for n, s in rows), encoding="utf-8"
    )
    counts = Counter(s for _, s in rows)
    total = len(rows) - counts["skipped"]
    killed = sum(counts[s] for s in KILLED)
    print(f"mutation {args.target}: {dict(counts)}")
    if total:
        print(f"score {killed}/{total} = {100 * killed / total:.1f}% in {elapsed:.0f} s")
    return run.returncode


if __name__ == "__main__":
    raise SystemExit(main())
