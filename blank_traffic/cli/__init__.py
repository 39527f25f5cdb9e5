"""The command line ``blank-traffic``: subcommands ``simulate``, ``examples`` and those of
EXTENSIONS.  Bad input is one line on stderr and exit status 2, Ctrl-C one line and exit
status 130, never a traceback.  Only the standard library and ``blank_traffic.spec`` are
imported at module level; numpy, z3 and matplotlib load only for the options that need them.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import textwrap
from collections.abc import Callable, Sequence
from contextlib import ExitStack
from fractions import Fraction
from typing import IO, Any

from blank_traffic import __version__, diagram
from blank_traffic.spec import (
    Config,
    ModelError,
    NotAdmissible,
    Particles,
    parse_signed,
    signed_admissible,
    signed_step,
)
from blank_traffic.spec import jams as spec_jams
from blank_traffic.spec import w as spec_w
from blank_traffic.spec.limits import COMMAND_MAX_SITE_STEPS, refuse_work
from blank_traffic.spec.notation import tokens as notation_tokens
from blank_traffic.support.output import (
    PAPER,
    atomic_path,
    claims_stdout,
    provenance,
    reserve_stdout,
    set_command,
)
from blank_traffic.support.output import check_outputs as check_files
from blank_traffic.support.progress import Progress

#: Seconds a run goes before its progress bar is drawn (blank_traffic.support.progress).
PROGRESS_DELAY = 1.0
#: Bytes a site of a parsed configuration takes, for the memory estimate of a diagram.
BYTES_PER_SITE = 200

SUMMARY = "Deterministic traffic flow of M. Blank (J. Stat. Phys. 120 (2005) 627) from the shell."

TOP_DESCRIPTION = f"""{SUMMARY}

Particles on the integer lattice accelerate by a up to the maximal velocity v; one step of
time is T = A o sigma (e:maps).  Configurations are written in the paper's notation:
'.' a hole, a particle by its velocity ('0', '1', 'a' for the acceleration, '3/4').
Everything is exact (fractions): pass --a 1/3, not 0.333."""

TOP_EPILOG = """examples:
  blank-traffic simulate 01..1. --a 1/2 --steps 3
      the Introduction's period-6 example, one row per time step
  blank-traffic simulate .0...00 --a 1/2 --steps 4 --boundary line --jams
      Fig. 4 (right): jams in parentheses, basins in brackets, life-times under the diagram
  blank-traffic examples fig4-right
      a worked example of the paper: its own reading beside what the spec computes
  blank-traffic prove thm-2.1
      a formal check of Theorem 2.1 (z3); its verdict and, if refuted, the counterexample

Each subcommand explains itself: blank-traffic SUBCOMMAND --help.
Exit status: 0 done, 1 a check or a run found a failure, 2 bad input, 130 interrupted."""

SIMULATE_DESCRIPTION = """\
Print the space-time diagram of a configuration (Fig. 2): one row a time step.

Notation (Section 1, Fig. 2): '.' is a hole, a particle is written by its velocity:
'0', '1', '2' ... integers, 'a' the acceleration, other rationals as '3/4'; '-1' and '-a'
only with --signed.  Write a configuration compact, one character a site ('01..1.'),
or with spaces between sites ('0 1 . . 2/3 .').  Sites are numbered from 0.

Boundary: 'ring' (default) reads the configuration as one spatial period (the paper's
numerics); 'line' reads it as the window of Z from site 0, every other site a hole, and
widens the rows as particles move right.

--jams marks every jam x[n, m] (e:jam-def1)-(e:jam-def2) in parentheses, as in the
text of Section 2, and its basin of attraction (Theorem 2.1) in square brackets, as in
Fig. 4; under the diagram it prints each jam's life-time (by the dynamics) and its basin
by Theorem 2.1 as printed and as corrected (docs/ERRATA.md, E5-E7).

--signed runs the dynamics with velocities of both signs on the line (Section 1, the rules
(e:dyn-adm1)-(e:adm-cor2)) under one of two readings: 'figure' reproduces Fig. 2, 'literal'
applies the rules as printed (docs/ERRATA.md, E1-E4).

A long run prints its rows as they come; with rows going to a file or a pipe, a progress
bar is drawn on stderr when it is a terminal.  A run of more than --max-work site-steps, or
one needing more than --max-memory, is refused with an estimate before it starts."""

SIMULATE_EPILOG = """examples:
  blank-traffic simulate 01..1. --a 1/2 --steps 3
  blank-traffic simulate ...1..0 --a 1/2 --steps 4 --boundary line --jams
  blank-traffic simulate --signed "1 . . . . . -1 . 1 . 0 0 0 . 0 0 . . . . ." --a 1/2 --steps 6
  blank-traffic simulate --config-file ring.txt --a 1/3 --steps 1000 --json run.json
  blank-traffic simulate --random 1000000 3000000 --a 1/3 --steps 1000 --seed 1"""

EXAMPLES_DESCRIPTION = """The paper's worked examples by name: the Introduction's period-6 example,
Fig. 2, the jam example of Section 2, Fig. 4, the linear jam growth of Section 4 and the
witnesses of docs/ERRATA.md.  Without NAME, list them; with NAME, print the paper's own text and
reading beside what the spec computes, and, where they differ, the erratum."""


# --- argument types: cheap checks before any number is built --------------------------------

_RATIONAL = re.compile(r"\s*[+-]?(\d+/\d+|(\d+\.?\d*|\.\d+)([eE][+-]?\d{1,3})?)\s*", re.ASCII)
_WHOLE = re.compile(r"\s*\d{1,30}\s*")
_SIZE = re.compile(r"\s*(\d{1,20})\s*([kKmMgGtT]?)[bB]?\s*")


def rational(name: str) -> Callable[[str], Fraction]:
    """An argparse type: a positive exact rational ('1/3', '2', '0.25', '1e-2'), read by the
    spec once the text is known to be short (an exponent has at most 3 digits)."""

    def read(text: str) -> Fraction:
        if len(text) > 202 or not text.isascii() or not _RATIONAL.fullmatch(text):
            raise argparse.ArgumentTypeError(
                f"cannot read {text[:30]!r} as a positive rational; write e.g. 1/3, 2 or 0.25 "
                "(ASCII digits, an exponent of at most 3 digits)"
            )
        try:
            return spec_positive(text, name)
        except ModelError as err:
            raise argparse.ArgumentTypeError(str(err)) from None

    read.__name__ = "rational"
    return read


def spec_positive(text: str, name: str) -> Fraction:
    from blank_traffic.spec import positive

    return positive(text.strip(), name)


def whole(name: str, least: int = 0) -> Callable[[str], int]:
    """An argparse type: a whole number >= ``least`` in ASCII digits (at most 30), or a
    power of ten written like 1e12; ``name`` is the parameter the message names."""

    def read(text: str) -> int:
        stripped = text.strip()
        if re.fullmatch(r"[1-9]\d{0,2}[eE]\d{1,2}", stripped, re.ASCII):
            mantissa, exponent = re.split("[eE]", stripped)
            value = int(mantissa) * 10 ** int(exponent)
        elif not text.isascii() or not _WHOLE.fullmatch(text):
            raise argparse.ArgumentTypeError(
                f"{name} must be a whole number >= {least} (ASCII digits, at most 30), "
                f"got {text[:30]!r}"
            )
        else:
            value = int(stripped)
        if value < least:
            raise argparse.ArgumentTypeError(
                f"{name} must be a whole number >= {least}, got {value}"
            )
        return value

    read.__name__ = "whole"
    return read


def memory_size(text: str) -> int:
    """An argparse type: a number of bytes, e.g. 500M, 8G or 1000000."""
    found = _SIZE.fullmatch(text) if text.isascii() else None
    if found is None:
        raise argparse.ArgumentTypeError(f"expected a size such as 500M or 8G, got {text[:30]!r}")
    unit = {"": 1, "k": 2**10, "m": 2**20, "g": 2**30, "t": 2**40}[found.group(2).lower()]
    return int(found.group(1)) * unit


def default_max_memory() -> int:
    """Half of the machine's memory (4 GiB when the system does not say)."""
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") // 2
    except (ValueError, OSError, AttributeError):
        return 4 * 2**30


def gib(size: int) -> str:
    return f"{size / 2**30:.1f} GiB"


def check_budget(
    work: int,
    memory: int,
    args: argparse.Namespace,
    what: str,
    hint: str = "run fewer steps or sites",
) -> None:
    """Refuse, before it starts, a run estimated at more than --max-work site-steps
    (``spec.limits.refuse_work``) or --max-memory, with the estimate."""
    refuse_work(work, what, args.max_work, hint=hint)
    limit = default_max_memory() if args.max_memory is None else args.max_memory
    if memory > limit:
        raise ModelError(
            f"{what} needs about {gib(memory)} of memory, more than --max-memory {gib(limit)} "
            "(default: half of this machine's memory); run a smaller input or raise --max-memory"
        )


# --- simulate ----------------------------------------------------------------------------------


def read_configuration(args: argparse.Namespace) -> str:
    """CONFIG, or the text of --config-file (``-`` for stdin), whatever its size."""
    if args.config_file is not None:
        if args.config is not None:
            raise ModelError("give either CONFIG or --config-file, not both")
        if args.config_file == "-":
            text = sys.stdin.read()
        else:
            try:
                size = os.path.getsize(args.config_file)
                limit = default_max_memory() if args.max_memory is None else args.max_memory
                if size * BYTES_PER_SITE > limit:
                    raise ModelError(
                        f"--config-file {args.config_file}: {size} characters need about "
                        f"{gib(size * BYTES_PER_SITE)} of memory, more than --max-memory "
                        f"{gib(limit)}; raise --max-memory"
                    )
                with open(args.config_file, encoding="utf-8") as handle:
                    text = handle.read()
            except OSError as err:
                raise ModelError(
                    f"--config-file {args.config_file}: cannot read it ({err.strerror or err})"
                ) from None
            except UnicodeDecodeError:
                raise ModelError(
                    f"--config-file {args.config_file}: not UTF-8 text; write the configuration "
                    "in the paper's notation"
                ) from None
        return joined_lines(text)
    if args.config is None or not args.config.strip():
        raise ModelError(
            "simulate needs a non-empty CONFIG (or --config-file PATH, or --random N L), "
            "e.g. blank-traffic simulate 01..1. --a 1/2"
        )
    return args.config


def joined_lines(text: str) -> str:
    """A configuration written over several lines: compact lines end to end, lines with
    spaces between their sites joined by spaces."""
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    if any(any(c.isspace() for c in line) for line in lines):
        return " ".join(text.split())
    return "".join(lines)


def check_outputs(args: argparse.Namespace) -> None:
    """Every path the command will write, and what drawing needs, checked before any work."""
    outputs = [("--json", args.json), ("--png", args.png), ("--svg", args.svg)]
    check_files(outputs, {"--png": ["png"], "--svg": ["svg"]})  # docs/DESIGN.md, Outputs
    for option, path in outputs[1:]:
        if path is not None:
            plotter(option)


def plotter(option: str) -> Any:
    """blank_traffic.support.plot, once matplotlib is known to be installed."""
    from blank_traffic.support.extras import require

    require("matplotlib", f"simulate {option}")
    try:
        import blank_traffic.support.plot as plot
    except ImportError:
        raise ModelError(
            f"simulate {option}: this version has no blank_traffic.support.plot to draw with"
        ) from None
    return plot


def cmd_simulate(args: argparse.Namespace) -> int:
    check_outputs(args)
    if args.random is not None:
        if args.config is not None or args.config_file is not None:
            raise ModelError("give either CONFIG or --random N L, not both")
        if args.jams or args.signed or args.png or args.svg:
            raise ModelError(
                "--random prints a summary; --jams, --signed, --png and --svg "
                "need a configuration (CONFIG or --config-file)"
            )
        from blank_traffic.support.extras import require

        require("numpy", "simulate --random")
        from blank_traffic.cli.simulate_random import simulate_random

        return simulate_random(args)
    text = read_configuration(args)
    if args.signed:
        return simulate_signed(text, args)
    boundary = args.boundary or "ring"
    x = diagram.parse(text, args.a)
    sites = max(1, len(x))
    plots = args.png is not None or args.svg is not None
    check_budget(
        sites * (args.steps + 1),
        sites * BYTES_PER_SITE * (args.steps + 2 if plots else 2),
        args,
        f"a diagram of {sites} sites and {args.steps} steps",
    )
    if args.jams:
        check_budget(jams_work(x, args.a, boundary, args.steps), 0, args, "--jams on this input")
    return run_diagram(x, boundary, args)


def jams_work(x: Config, a: Fraction, boundary: str, steps: int) -> int:
    """Site-steps of --jams: each jam's life-time and joining particles run T up to w (m + 1)
    steps on the whole window (spec.lifetime, spec.basin_by_dynamics), and each row's basins
    look back over the row for every jam."""
    found = spec_jams(x, boundary)
    w = spec_w(0, a)  # ceil(1/a), (e:weight)
    first = sum(2 * w * (m + 1) for _, m in found) if boundary == "line" else 0
    return (first + (steps + 1) * max(1, len(found))) * max(1, len(x))


def run_diagram(x: Config, boundary: str, args: argparse.Namespace) -> int:
    """Rows of the diagram, the JSON file and the footer of --jams, one state at a time."""
    a, v, steps = args.a, args.v, args.steps
    bracket = args.basin if args.jams and diagram.theorem_applies(a, v, boundary) else None
    kept: list[Config] = []
    plots = args.png is not None or args.svg is not None
    with ExitStack() as stack:
        sink = stack.enter_context(JsonStates(args, "config")) if args.json is not None else None
        bar = stack.enter_context(progress(steps))
        rows = Rows(sys.stdout)
        for t, state in enumerate(diagram.states(x, a, v, steps, boundary)):
            jams = annotate(state, a, boundary, bool(args.jams), bracket)
            opening, closing = diagram.marks(state, jams, bracket)
            width = len(state)
            rows.add(diagram.tokens(state, a, width), opening, closing)
            if sink is not None:
                sink.add(t, [str(xi) for xi in state], jams)
            if plots:
                kept.append(state)
            if t:
                bar.update()
        rows.close()
        extra: dict[str, Any] = {}
        if args.jams:
            reports = diagram.jam_reports(x, a, v, boundary)
            for line in diagram.footer(reports, a, v, boundary):
                print(line)
            extra["jams_at_t0"] = [r.as_json() for r in reports]
        if sink is not None:
            sink.finish(extra)
    if plots:
        draw(kept, args)
    return 0


def annotate(
    state: Config, a: Fraction, boundary: str, wanted: bool, bracket: str | None
) -> list[dict[str, Any]]:
    """The jams of one state and, on the line under Theorem 2.1's hypotheses, their basins
    by the theorem printed and corrected (the bracket drawn is ``bracket``'s)."""
    if not wanted:
        return []
    out: list[dict[str, Any]] = []
    for n, m in spec_jams(state, boundary):
        entry: dict[str, Any] = {"n": n, "m": m}
        if bracket is not None:
            shown = dict.fromkeys([*diagram.CONDITIONS, bracket])
            entry["basin"] = {c: diagram.basin(state, n, m, a, c) for c in shown}
            entry["bracket"] = entry["basin"][bracket]
        out.append(entry)
    return out


def simulate_signed(text: str, args: argparse.Namespace) -> int:
    """The signed dynamics of Section 1 under --reading, as rows over a window of Z."""
    if args.boundary == "ring":
        raise ModelError("--signed runs on the line Z (Section 1); drop --boundary ring")
    if args.jams or args.png or args.svg:
        raise ModelError("--jams, --png and --svg need nonnegative velocities; drop --signed")
    a, v, steps = args.a, args.v, args.steps
    particles = parse_signed(text, a)
    if not signed_admissible(particles, v):
        signed_step(particles, a, v, args.reading)  # bad input: NotAdmissible names the site
    size = len(notation_tokens(text))
    check_budget(
        max(1, size) * (steps + 1),
        max(1, size) * BYTES_PER_SITE * 2,
        args,
        f"a signed diagram of {size} sites and {steps} steps",
    )
    run = diagram.signed_states(particles, a, v, steps, args.reading)
    stopped: str | None = None
    with ExitStack() as stack:
        sink = stack.enter_context(JsonStates(args, "particles")) if args.json is not None else None
        bar = stack.enter_context(progress(steps))
        out = SignedRows(sys.stdout, size, a, v, particles)
        t = 0
        try:
            for t, state in enumerate(run):
                out.add(state)
                if sink is not None:
                    sink.add(t, [[site, str(xv)] for site, xv in state], [])
                if t:
                    bar.update()
        except NotAdmissible as err:
            stopped = (
                f"stopped after t = {t}: the {args.reading} reading left the configuration "
                f"inadmissible ({err}); see docs/ERRATA.md E3, E4"
            )
        out.close()
        if sink is not None:
            sink.finish({"stopped": stopped})
    if stopped is not None:
        print(f"blank-traffic: {stopped}", file=sys.stderr)
        return 1
    return 0


class Rows:
    """Rows of a diagram: collected while the diagram is small, so that all rows share one
    separator and width (as the paper prints them); beyond that printed as they come."""

    def __init__(self, stream: IO[str], limit: int = diagram.BUFFER_CELLS) -> None:
        self.stream = stream
        self.limit = limit
        self.buffer: list[tuple[list[str], dict[int, str], dict[int, str]]] = []
        self.cells = 0
        self.layout: diagram.Layout | None = None

    def add(self, row: list[str], opening: dict[int, str], closing: dict[int, str]) -> None:
        if self.layout is None:
            self.buffer.append((row, opening, closing))
            self.cells += len(row)
            if self.cells > self.limit:
                self.flush()
            return
        self.write(row, opening, closing)

    def flush(self) -> None:
        self.layout = diagram.layout(row for row, _, _ in self.buffer)
        for row, opening, closing in self.buffer:
            self.write(row, opening, closing)
        self.buffer = []

    def write(self, row: list[str], opening: dict[int, str], closing: dict[int, str]) -> None:
        assert self.layout is not None
        self.layout.width = max(self.layout.width, len(row))
        padded = row + ["."] * (self.layout.width - len(row))
        self.stream.write(diagram.join(padded, self.layout.compact, opening, closing) + "\n")

    def close(self) -> None:
        if self.layout is None:
            self.flush()
        self.stream.flush()


class SignedRows:
    """Rows of a signed diagram over one window of Z: from site min(0, leftmost site) to the
    input's last site or the rightmost particle, whichever is further."""

    def __init__(
        self, stream: IO[str], size: int, a: Fraction, v: Fraction, first: Particles
    ) -> None:
        self.stream, self.size, self.a = stream, size, a
        self.buffer: list[Particles] = []
        self.window: tuple[int, int] | None = None
        # Streamed rows start far enough left for any particle moving left: a negative
        # velocity rises by a each step until it is >= 0, moving [v] sites a step at most.
        reach = int(v) * -(-v // a) if first and min(xv for _, xv in first) < 0 else 0
        self.stream_start = min([0, *(s - reach for s, _ in first)])

    def add(self, state: Particles) -> None:
        if self.window is None:
            self.buffer.append(state)
            if len(self.buffer) * max(1, self.size) > diagram.BUFFER_CELLS:
                self.flush(self.stream_start)
            return
        self.write(state)

    def flush(self, start: int | None = None) -> None:
        sites = [s for state in self.buffer for s, _ in state]
        if start is None:
            start = min([0, *sites])
        self.window = (start, max([self.size, *(s + 1 for s in sites)]))
        for state in self.buffer:
            self.write(state)
        self.buffer = []

    def write(self, state: Particles) -> None:
        assert self.window is not None
        start, stop = self.window
        stop = max([stop, *(s + 1 for s, _ in state)])
        self.window = (start, stop)
        self.stream.write(" ".join(diagram.signed_tokens(state, self.a, start, stop)) + "\n")

    def close(self) -> None:
        if self.window is None:
            self.flush()
        self.stream.flush()


class JsonStates:
    """``--json FILE`` written as the run goes (no state is kept), atomically: the file is
    the old one or the complete new one, never half of it."""

    def __init__(self, args: argparse.Namespace, key: str) -> None:
        self.path, self.key = args.json, key
        boundary = "line" if args.signed else (args.boundary or "ring")
        drawn = not args.signed and diagram.theorem_applies(args.a, args.v, boundary)
        self.header = {
            "provenance": provenance(),
            "command": "simulate",
            "a": str(args.a),
            "v": str(args.v),
            "steps": args.steps,
            "boundary": "line" if args.signed else (args.boundary or "ring"),
            "signed": bool(args.signed),
            "reading": args.reading if args.signed else None,
            "basin_drawn": args.basin if args.jams and drawn else None,
            "notation": "velocities as exact fractions 'p/q'; a hole is '-1' (Section 1)",
        }
        self.count = 0

    def __enter__(self) -> JsonStates:
        self.stack = ExitStack()
        temp = self.stack.enter_context(atomic_path(self.path))
        self.handle = self.stack.enter_context(open(temp, "w", encoding="utf-8"))
        head = json.dumps(self.header, indent=1)
        self.handle.write(head[: head.rindex("}")].rstrip() + ',\n "states": [')
        return self

    def add(self, t: int, state: Any, jams: list[dict[str, Any]]) -> None:
        entry: dict[str, Any] = {"t": t, self.key: state}
        if jams:
            entry["jams"] = jams
        self.handle.write(("," if self.count else "") + "\n  " + json.dumps(entry))
        self.count += 1

    def finish(self, extra: dict[str, Any]) -> None:
        tail = "".join(f',\n "{k}": {json.dumps(val)}' for k, val in extra.items())
        self.handle.write(f"\n ]{tail}\n}}\n")
        self.handle.flush()
        os.fsync(self.handle.fileno())

    def __exit__(self, *exc: object) -> None:
        try:
            self.stack.__exit__(*exc)  # type: ignore[arg-type]
        except OSError as err:
            raise ModelError(
                f"--json {self.path}: cannot write it ({err.strerror or err})"
            ) from None


def progress(steps: int) -> Progress:
    """A bar on stderr for a long run whose rows go to a file or a pipe (on a terminal the
    rows themselves show the progress)."""
    bar = Progress(steps, "simulate", delay=PROGRESS_DELAY)
    bar.enabled = bar.enabled and not _is_terminal(sys.stdout)
    return bar


def _is_terminal(stream: IO[str]) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def draw(states: list[Config], args: argparse.Namespace) -> None:
    """--png / --svg: the space-time picture by blank_traffic.support.plot (matplotlib)."""
    for option, path in (("--png", args.png), ("--svg", args.svg)):
        if path is not None:
            plotter(option).space_time(states, args.a, args.v, path)


# --- examples ------------------------------------------------------------------------------


def cmd_examples(args: argparse.Namespace) -> int:
    from blank_traffic import examples

    if args.name is None:
        for line in examples.listing():
            print(line)
        return 0
    for line in examples.show(examples.by_name(args.name)):
        print(line)
    return 0


# --- the parser ------------------------------------------------------------------------------


def plain(text: str) -> str:
    """Help text without reStructuredText marks (docstrings double as descriptions)."""
    text = re.sub(r":[a-z]+:`([^`]*)`", r"\1", text)
    return text.replace("``", "'").replace("`", "'")


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Descriptions and examples as written; option help wrapped to at most 100 columns."""

    def __init__(self, prog: str) -> None:
        super().__init__(prog, width=100, max_help_position=32)

    def add_argument(self, action: argparse.Action) -> None:
        super().add_argument(action)
        # argparse measures subcommand names one indentation short of where it prints them
        if isinstance(action, argparse._SubParsersAction):
            for choice in action._get_subactions():
                size = len(self._format_action_invocation(choice)) + self._current_indent + 4
                self._action_max_length = max(self._action_max_length, size)

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        # lines as written; a line longer than the page is wrapped at its own indentation
        out = []
        for line in text.splitlines():
            lead = line[: len(line) - len(line.lstrip())]
            out += textwrap.wrap(
                line,
                width,
                initial_indent=indent,
                subsequent_indent=indent + lead,
                break_on_hyphens=False,
                drop_whitespace=True,
            ) or [indent]
        return "\n".join(out)

    def _split_lines(self, text: str, width: int) -> list[str]:
        # never inside a label such as (e:dyn-adm1) or a quoted configuration
        return textwrap.wrap(" ".join(text.split()), width, break_on_hyphens=False)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog.split()[0]}: error: {' '.join(message.split())}\n")

    def format_help(self) -> str:
        return plain(super().format_help())

    def format_usage(self) -> str:
        return plain(super().format_usage())


def new_parser(prog: str, description: str) -> argparse.ArgumentParser:
    """A parser with the help and the one-line errors of the command line, named ``prog``
    (for the maintainer scripts of tools/, run by ``run``)."""
    return _Parser(prog=prog, description=description)


def power_text(n: int) -> str:
    """``n`` for a help text: 10^k for a power of ten, else its digits."""
    k = len(str(n)) - 1
    return f"10^{k}" if n == 10**k and k > 1 else str(n)


def add_max_work(parser: argparse.ArgumentParser, counted: str, default: int | None) -> None:
    """The --max-work of every command (simulate, search, fd, hysteresis, atlas): one help
    text, one type, the default ``spec.limits.COMMAND_MAX_SITE_STEPS``; ``counted`` says
    how the command estimates its site-steps.  ``default`` is the value on the parser
    (None where the command resolves it later, beside --from)."""
    parser.add_argument(
        "--max-work",
        type=whole("--max-work", 1),
        default=default,
        metavar="N",
        help="refuse, before it starts, a run estimated at more than N site-steps "
        f"({counted}; default {power_text(COMMAND_MAX_SITE_STEPS)})",
    )


def add_limits(parser: argparse.ArgumentParser) -> None:
    add_max_work(
        parser,
        "sites x steps; with --random N L, the L sites x steps",
        default=COMMAND_MAX_SITE_STEPS,
    )
    parser.add_argument(
        "--max-memory",
        type=memory_size,
        default=None,
        metavar="SIZE",
        help="refuse runs estimated to need more memory, e.g. 8G (default: half of the "
        "machine's memory)",
    )


def register_simulate(parser: argparse.ArgumentParser) -> None:
    """Fill the ``simulate`` subcommand's parser."""
    parser.description = SIMULATE_DESCRIPTION
    parser.epilog = SIMULATE_EPILOG
    parser.add_argument(
        "config",
        nargs="?",
        metavar="CONFIG",
        help="the configuration at t = 0 in the paper's notation, e.g. 01..1.",
    )
    parser.add_argument(
        "--config-file",
        metavar="PATH",
        help="read the configuration from PATH ('-' for stdin), of any size; compact lines "
        "are joined end to end",
    )
    parser.add_argument(
        "--a",
        type=rational("a"),
        required=True,
        metavar="A",
        help="the acceleration a > 0, exact: 1/2, 1/3, 2 or 0.25",
    )
    parser.add_argument(
        "--v",
        type=rational("v"),
        default=Fraction(1),
        metavar="V",
        help="the maximal velocity v > 0 (default 1, the case of Theorems 2.1 to 4.2)",
    )
    parser.add_argument(
        "--steps",
        type=whole("steps"),
        default=10,
        metavar="N",
        help="the number of steps of T; the diagram has N + 1 rows (default 10)",
    )
    parser.add_argument(
        "--boundary",
        choices=["ring", "line"],
        default=None,
        help="'ring': the configuration is one spatial period (default); 'line': the window "
        "of Z from site 0, every other site a hole",
    )
    parser.add_argument(
        "--jams",
        action="store_true",
        help="mark jams (parentheses) and basins (brackets) in every row; print each jam's "
        "life-time and basin (Theorem 2.1 printed and corrected) under the diagram",
    )
    parser.add_argument(
        "--basin",
        choices=list(diagram.BASIN_CHOICES),
        default="corrected",
        help="with --jams, the brackets show the basin by Theorem 2.1 'corrected' (default, "
        "docs/ERRATA.md E7), as 'printed' (the brackets of Fig. 4), or 'shifted' (E7)",
    )
    parser.add_argument(
        "--signed",
        action="store_true",
        help="velocities of both signs ('-1', '-a'): the dynamics (e:dyn-adm1)-(e:adm-cor2) "
        "of Section 1 on the line",
    )
    parser.add_argument(
        "--reading",
        choices=["figure", "literal"],
        default="figure",
        help="with --signed: 'figure' reproduces Fig. 2 (default); 'literal' applies the "
        "rules as printed (docs/ERRATA.md E1-E4)",
    )
    parser.add_argument(
        "--json",
        metavar="FILE",
        help="write every state (exact fractions 'p/q', a hole '-1') and, with --jams, the "
        "jams, basins and life-times to FILE, with the version and command line",
    )
    parser.add_argument(
        "--png", metavar="FILE", help="draw the space-time diagram to FILE (needs matplotlib)"
    )
    parser.add_argument(
        "--svg", metavar="FILE", help="draw the space-time diagram to FILE (needs matplotlib)"
    )
    parser.add_argument(
        "--random",
        nargs=2,
        type=whole("--random N L"),
        metavar=("N", "L"),
        help="N particles at random distinct sites of L, random admissible velocities, run "
        "on the fast engine; print a summary (mean velocity, flux, jams)",
    )
    parser.add_argument(
        "--seed",
        type=whole("--seed"),
        default=0,
        metavar="S",
        help="random seed of --random, a whole number >= 0 (default 0)",
    )
    add_limits(parser)
    parser.set_defaults(run=cmd_simulate)


def register_examples(parser: argparse.ArgumentParser) -> None:
    """Fill the ``examples`` subcommand's parser."""
    parser.description = EXAMPLES_DESCRIPTION
    parser.epilog = "examples:\n  blank-traffic examples\n  blank-traffic examples fig4-right"
    parser.add_argument(
        "name", nargs="?", metavar="NAME", help="the example to show (default: list them all)"
    )
    parser.set_defaults(run=cmd_examples)


def elsewhere(module: str, function: str) -> Callable[[argparse.ArgumentParser], None]:
    """The register function ``function`` of ``blank_traffic.cli.MODULE``, imported when
    called: a command loads only its own subcommand's module."""

    def register(parser: argparse.ArgumentParser) -> None:
        from importlib import import_module

        getattr(import_module(f"blank_traffic.cli.{module}"), function)(parser)

    return register


#: Subcommands: (name, function that fills its parser, sets ``description`` and ``run``).
EXTENSIONS: list[tuple[str, Callable[[argparse.ArgumentParser], None]]] = [
    ("simulate", register_simulate),
    ("examples", register_examples),
    ("prove", elsewhere("prove", "register")),
    ("search", elsewhere("search", "register")),
    ("conformance", elsewhere("reference", "register_conformance")),
    ("fd", elsewhere("experiments", "register_fd")),
    ("hysteresis", elsewhere("experiments", "register_hysteresis")),
    ("atlas", elsewhere("experiments", "register_atlas")),
    ("report", elsewhere("report", "register_report")),
]


def summary_line(description: str | None, width: int = 76) -> str:
    """A subcommand's line in the top-level list: the first sentence of its description
    (after a leading usage line in quotes), cut at a word to ``width`` columns."""
    text = " ".join(plain(description or "").split())
    text = re.sub(r"^'blank-traffic [^']*':?\s*", "", text)
    first = re.split(r"(?<!Fig\.)(?<!Sec\.)(?<!Eq\.)(?<=[.;:])\s", text, maxsplit=1)[0]
    first = first.rstrip(".;:")
    if len(first) <= width:
        return first
    return first[: first.rfind(" ", 0, width - 4)].rstrip(",;:") + " ..."


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser of every subcommand; with ``only``, that subcommand's alone is filled
    (the others are names, so that a command loads only its own module)."""
    parser = _Parser(prog="blank-traffic", description=TOP_DESCRIPTION, epilog=TOP_EPILOG)
    parser.add_argument(
        "--version",
        action="version",
        version=f"blank-traffic {__version__}\nthe reference implementation of\n"
        + PAPER.replace('", ', '",\n', 1),
        help="print the version and the paper it implements",
    )
    sub = parser.add_subparsers(
        dest="command",
        required=True,
        metavar="SUBCOMMAND",
        title="subcommands",
        parser_class=_Parser,
    )
    for name, register in EXTENSIONS:
        child = sub.add_parser(name, help="")
        if only is None or name == only:
            register(child)
            sub._choices_actions[-1].help = summary_line(child.description)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; the exit status: 0 done, 1 failure found, 2 bad input, 130 Ctrl-C."""
    arguments = list(sys.argv[1:] if argv is None else argv)
    set_command(arguments)

    def build() -> argparse.ArgumentParser:
        line = moved(arguments)
        if line is not None:
            raise ModelError(line)
        named = arguments[0] if arguments else None
        return build_parser(named if named in {name for name, _ in EXTENSIONS} else None)

    return run(build, arguments, exit_now=argv is None)


def run(
    build: Callable[[], argparse.ArgumentParser],
    arguments: list[str],
    prog: str = "blank-traffic",
    exit_now: bool = False,
) -> int:
    """Parse ``arguments`` with the parser ``build()`` makes and run the command they name
    (its ``run``), under the rules of the command line: bad input one line ``PROG: error:
    ...`` and exit status 2, Ctrl-C one line and 130 (at once with ``exit_now``), never a
    traceback.  The maintainer scripts of tools/ run by it too."""
    try:
        args = build().parse_args(arguments)
        with reserve_stdout(claims_stdout(args)):  # --json -: the prints go to stderr
            return int(args.run(args))
    except SystemExit as done:  # --help, --version, and argparse's one-line errors
        return done.code if isinstance(done.code, int) else (0 if done.code is None else 2)
    except ModelError as err:
        print(f"{prog}: error: {' '.join(str(err).split())}", file=sys.stderr)
        return 2
    except MemoryError:
        print(f"{prog}: error: out of memory; run a smaller input", file=sys.stderr)
        return 2
    except ModuleNotFoundError as err:
        line = missing_extra(err)
        if line is None:
            raise
        print(f"{prog}: error: {line}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        if exit_now:
            _exit_now(130)
        return 130
    except BrokenPipeError:
        _quiet_stdout()
        return 0


#: Maintainer commands that left the installed command line for the scripts of tools/
#: (issue 16): the old form (subcommand, then the word that names it) and its script.
MOVED = {
    ("vectors", "generate"): "python tools/vectors.py",
    ("vectors", "trace"): "python tools/traceability.py",
    ("prove", "--search-only"): "python tools/manifest.py --search-only",
    ("prove", "--write-manifest"): "python tools/manifest.py",
    ("search", "--write-claims"): "python tools/claims_doc.py",
}


def moved(arguments: list[str]) -> str | None:
    """The line for an old form of a maintainer command (``MOVED``), naming its script,
    or None: ``vectors`` by its next word, the options of ``prove`` and ``search`` anywhere
    but as the value of another option (``search X --json --write-claims`` names a file)."""
    head, raw = arguments[:1], arguments[1:]
    words = [word.split("=", 1)[0] for word in raw]
    for (command, word), script in MOVED.items():
        if head != [command] or word not in words:
            continue
        if command == "vectors":
            found = words[:1] == [word]
        else:
            valued = valued_options(command)
            found = any(
                w == word and (i == 0 or "=" in raw[i - 1] or words[i - 1] not in valued)
                for i, w in enumerate(words)
            )
        if found:
            return (
                f"{command} {word} is a maintainer command now: run {script} in a checkout "
                "of blank-traffic (tools/README.md)"
            )
    if head == ["vectors"]:
        return (
            "vectors generate and vectors trace are maintainer commands now: run python "
            "tools/vectors.py or python tools/traceability.py in a checkout of blank-traffic "
            "(tools/README.md); blank-traffic conformance reads the shipped vectors"
        )
    return None


def valued_options(command: str) -> set[str]:
    """The options of a subcommand that take a value (so the next word is that value)."""
    parser = build_parser(command)
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    actions = sub.choices[command]._actions
    return {name for action in actions if action.nargs != 0 for name in action.option_strings}


def missing_extra(err: ModuleNotFoundError) -> str | None:
    """The one line for an optional dependency that is not installed (the extra that
    provides it), or None when the missing module is not one of ours to name."""
    from blank_traffic.support.extras import EXTRA_OF

    top = (err.name or "").split(".")[0]
    if top not in EXTRA_OF:
        return None
    return (
        f"this command needs {top}, which is not installed; "
        f"install it with: pip install 'blank-traffic[{EXTRA_OF[top]}]'"
    )


def _exit_now(status: int) -> None:
    """End the program at once: tearing down numba and numpy can take over a second, and
    Ctrl-C must end a command within one.  Files were closed (or removed) on the way out."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(status)


def _quiet_stdout() -> None:
    """After the reader of stdout went away: no second error when Python flushes at exit."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass
