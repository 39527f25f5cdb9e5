"""The paper's own examples, regenerated exactly by the spec."""

from blank_traffic.spec import orbit, parse, render


def test_period_six_example_of_the_introduction() -> None:
    """Section 1: 01..1. -> a.1..0 -> 1..1.0 -> .1..0a with a = 1/2, v = 1."""
    rows = [render(s, "1/2") for s in orbit(parse("01..1.", "1/2"), "1/2", 1, 3)]
    assert rows == ["01..1.", "a.1..0", "1..1.0", ".1..0a"]
