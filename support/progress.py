"""A progress bar for long work, drawn on stderr only when it is a terminal and only once
the work has run for more than a second (short runs and pipes stay quiet)."""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import TextIO


class Progress:
    """``with Progress(total, "fd") as bar: ... bar.update()``."""

    def __init__(
        self, total: int, label: str, stream: TextIO | None = None, delay: float = 1.0
    ) -> None:
        self.total = max(0, int(total))
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.delay = delay
        self.done = 0
        self.start = time.monotonic()
        self.drawn = False
        self.enabled = _is_terminal(self.stream)

    def update(self, n: int = 1) -> None:
        """Count ``n`` more units of work done, and redraw when it is time; at the total
        the bar ends its line (a bar used without ``with`` closes itself)."""
        self.done += n
        if self.enabled and time.monotonic() - self.start >= self.delay:
            self.draw()
        if self.done >= self.total > 0:
            self.close()

    def close(self) -> None:
        """End the bar's line, once, if it was drawn."""
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()
            self.drawn = False

    def draw(self) -> None:
        """Redraw the bar in place."""
        width = 30
        filled = width * self.done // self.total if self.total else width
        percent = 100 * self.done // self.total if self.total else 100
        self.stream.write(
            f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] {percent:3d}% "
            f"{self.done}/{self.total}"
        )
        self.stream.flush()
        self.drawn = True

    def __enter__(self) -> Progress:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()


def _is_terminal(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
