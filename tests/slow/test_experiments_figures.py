"""docs/figures/: the data behind each committed figure equals what the code produces now
(no pixel comparison; ``make figures`` regenerates both)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from blank_traffic.experiments.figures import FIGURES, stable

FOLDER = Path(__file__).resolve().parents[2] / "docs" / "figures"


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_committed_figure_data_is_current(name: str) -> None:
    committed = json.loads((FOLDER / f"{name}.json").read_text())
    assert (FOLDER / f"{name}.png").stat().st_size > 1000
    assert stable(committed) == stable(json.loads(json.dumps(FIGURES[name]())))
