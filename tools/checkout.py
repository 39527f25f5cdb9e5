"""What the maintainer scripts of tools/ share: the checkout they belong to, and the
command line's rules for running them (``blank_traffic.cli.run``: bad input one line
``PROG: error: ...``, PROG the script's name, and exit status 2, never a traceback).

The scripts are not installed: they run from a checkout with its venv's python
(``make install`` makes an editable install), e.g. ``.venv/bin/python tools/vectors.py``.
Their default paths are the checkout's (the parent of this folder), whatever the current
folder; a script run by a python whose ``blank_traffic`` is another tree's refuses.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

#: The checkout these scripts belong to.
ROOT = Path(__file__).resolve().parent.parent


def require_checkout() -> None:
    """The ``blank_traffic`` imported must be this checkout's (its editable install): with
    another tree's, a script would read that tree and write into it."""
    import blank_traffic.spec as spec
    from blank_traffic.spec import ModelError

    imported = Path(spec.__file__).resolve().parent.parent
    if imported != ROOT:
        raise ModelError(
            f"the blank_traffic imported is the one in {imported}, not this checkout's "
            f"({ROOT}); run the script with {ROOT / '.venv' / 'bin' / 'python'} "
            "(make install there)"
        )


def run_script(
    prog: str,
    description: str,
    register: Callable[[argparse.ArgumentParser], None],
    argv: Sequence[str] | None = None,
) -> int:
    """Run the script ``prog`` (e.g. ``tools/vectors.py``) on ``argv`` (default: the
    command line): its parser has ``description`` and is filled by ``register`` (the
    options and ``run``, as a subcommand of blank-traffic is)."""
    try:
        from blank_traffic import cli
    except ModuleNotFoundError:
        print(
            f"{prog}: error: {sys.executable} cannot import blank_traffic; run {prog} with "
            f"the checkout's {Path('.venv') / 'bin' / 'python'} (make install)",
            file=sys.stderr,
        )
        return 2

    def build() -> argparse.ArgumentParser:
        require_checkout()
        parser = cli.new_parser(prog, description)
        register(parser)
        return parser

    arguments = list(sys.argv[1:] if argv is None else argv)
    return cli.run(build, arguments, prog, exit_now=argv is None)
