"""Tests that kill the mutants mutmut found surviving in spec/ (docs/RELIABILITY.md).

Each expected value is worked out by hand from the paper's definitions (the comment says
how), or is a second, independent computation in the spec (the dynamics against the
theorem), never the function under test read back.
"""

from __future__ import annotations

import importlib
from fractions import Fraction as F
from pathlib import Path

import pytest
from blank_traffic.spec import HOLE, ModelError, NotAdmissible, limits, parse
from blank_traffic.spec import constructions as c
from blank_traffic.spec.params import whole

from blank_traffic import spec

H = HOLE
JAMS = importlib.import_module("blank_traffic.spec.jams")  # spec.jams is the function
X = parse("01..1.0.", "1/2")  # (0, 1, -1, -1, 1, -1, 0, -1): a ring of 8 sites


# --- messages name the parameter (DESIGN.md, Errors) ------------------------------------

NAMED = [
    (lambda: spec.step(X, 0), r"^a must be positive"),
    (lambda: spec.step(X, "1/2", 0), r"^v must be positive"),
    (lambda: spec.orbit(X, 0), r"^a must be positive"),
    (lambda: spec.orbit(X, "1/2", 0), r"^v must be positive"),
    (lambda: spec.orbit(X, "1/2", steps=-1), r"^steps must be a whole number"),
    (lambda: spec.travel(X, 0), r"^a must be positive"),
    (lambda: spec.travel(X, "1/2", 0), r"^v must be positive"),
    (lambda: spec.accelerate(X, 0), r"^a must be positive"),
    (lambda: spec.accelerate(X, "1/2", 0), r"^v must be positive"),
    (lambda: spec.time_average_velocity(X, 0), r"^a must be positive"),
    (lambda: spec.time_average_velocity(X, "1/2", 0), r"^v must be positive"),
    (lambda: spec.time_average_velocity((H, H), "1/2"), r"^the ring has no particles"),
    (lambda: spec.gamma1("1/2", 0), r"^v must be positive"),
    (lambda: spec.gamma2(0), r"^v must be positive"),
    (lambda: spec.fundamental_diagram("x", "1/2"), r"^rho: cannot read"),
    (lambda: spec.fundamental_diagram("1/3", "1/2", 0), r"^v must be positive"),
    (lambda: spec.fundamental_diagram(2, "1/2"), r"^rho must lie in \[0, 1\], got 2$"),
    (lambda: spec.is_admissible(X, 0), r"^v must be positive"),
    (lambda: spec.check_admissible(X, 0), r"^v must be positive"),
    (lambda: spec.density(X, 3, 2), r"^segment x\[3, 2\] is empty"),
    (lambda: spec.space_average_velocity((H,)), r"^the configuration has no particles"),
    (lambda: spec.step(X, "1/2", boundary="torus"), r"^boundary must be 'ring' or 'line'"),
]


@pytest.mark.parametrize(("call", "message"), NAMED)
def test_messages_name_the_parameter(call, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        call()


# --- exact values, by hand ---------------------------------------------------------------


def test_density_of_segments_and_defaults() -> None:
    # (e:den-fin): N_p(x[n, m]) / (m - n + 1); particles of X at sites 0, 1, 4, 6
    assert spec.density(X) == F(4, 8)
    assert spec.density(X, 2, 5) == F(1, 4)
    assert spec.density(X, 0, 0) == 1
    assert spec.density(X, 3, 3) == 0  # n = m is a segment of one site
    assert spec.density(X, n=1) == F(3, 7)  # sites 1..7
    assert spec.density(X, m=2) == F(2, 3)  # sites 0..2


def test_critical_densities() -> None:
    # Lemma 3.1: gamma_1 = 1/(1 + w v), w = ceil(1/a); (ineq:vel-low) gamma_2 = 1/(1 + v)
    assert spec.gamma1("1/2") == F(1, 3)
    assert spec.gamma1("1/2", 2) == F(1, 5)
    assert spec.gamma1("1/3", "3/2") == F(2, 11)
    assert spec.gamma2(2) == F(1, 3)
    assert spec.gamma2("1/2") == F(2, 3)


def test_fundamental_diagram_values() -> None:
    # (e:00), a = 1/2 (w = 2), v = 1: gamma_1 = 1/3, gamma_2 = 1/2
    fd = spec.fundamental_diagram
    assert fd("1/4", "1/2") == {1}  # min{1, (4 - 1)/2}; below gamma_1
    assert fd("1/3", "1/2") == {1}  # both branches meet at gamma_1
    assert fd("2/5", "1/2") == {F(3, 4), 1}  # (5/2 - 1)/2 = 3/4, and v on [gamma_1, gamma_2]
    assert fd("1/2", "1/2") == {F(1, 2), 1}
    assert fd("3/5", "1/2") == {F(1, 3)}  # above gamma_2: the lower branch only
    assert fd(0, "1/2") == {1}
    assert fd(1, "1/2") == {0}
    assert fd("1/3", "1/2", 2) == {1, 2}  # v = 2: min{2, (3 - 1)/2}, and v on [1/5, 1/3]


def test_accelerate_by_hand() -> None:
    # (e:maps) A: x_i -> min{x_i + a, i_+ - i - 1, v}; particles of X at 0, 1, 4, 6
    assert spec.accelerate(X, "1/2") == (0, 1, H, H, 1, H, F(1, 2), H)
    assert spec.accelerate(X, "1/2", 2) == (0, F(3, 2), H, H, 1, H, F(1, 2), H)
    # a = 2, v = 2: on the ring the last particle's room is 8 + 0 - 6 - 1 = 1; on the line v
    assert spec.accelerate(X, 2, 2) == (0, 2, H, H, 1, H, 1, H)
    assert spec.accelerate(X, 2, 2, "line") == (0, 2, H, H, 1, H, 2, H)


def test_sigma_by_hand() -> None:
    # (e:maps) sigma: each particle moves [x_i] sites, wrapping on the ring
    assert spec.sigma(X) == (0, H, 1, H, H, 1, 0, H)
    assert spec.sigma((H, H, H, 1)) == (1, H, H, H)
    assert spec.sigma((H, H, H, 1), "line") == (H, H, H, H, 1)
    assert spec.sigma((2, H, H, H)) == (H, H, 2, H)  # checked with v = 2, the largest present
    with pytest.raises(NotAdmissible):
        spec.sigma((1, 0), "line")


def test_space_average_velocity_by_hand() -> None:
    # V^space: the mean of [x_i] over the particles
    assert spec.space_average_velocity(X) == F(1, 2)  # [0], [1], [1], [0]
    assert spec.space_average_velocity((F(3, 2), H, H, 0)) == F(1, 2)
    assert spec.space_average_velocity((F(5, 2), H, H, H)) == 2


def test_time_average_velocity_by_hand() -> None:
    # a lone particle on a ring of 4 drives at v once accelerated; a full ring never moves
    assert spec.time_average_velocity((0, H, H, H), 1) == 1
    assert spec.time_average_velocity((0, H, H, H, H, H), "1/2", 2) == 2
    assert spec.time_average_velocity((0, 0, 0), "1/2") == 0
    # two particles on 3 sites, v = 1: one of them waits every other step
    assert spec.time_average_velocity((0, 0, H), 1) == F(1, 2)


@pytest.mark.parametrize(
    ("text", "a", "jam", "tau"),
    [
        ("..001.", "1/2", (2, 3), 4),
        ("00.", "1", (0, 1), 2),
        ("0.0001.", "1/2", (2, 4), 8),
        (".0.00.", "1/3", (3, 4), 9),
        ("000.", "1/2", (0, 2), 6),
        ("1.0.00.", "1/2", (4, 5), 8),
    ],
)
def test_lifetime_by_theorem_agrees_with_the_dynamics_where_it_holds(
    text: str, a: str, jam: tuple[int, int], tau: int
) -> None:
    # e.g. "00.", a = 1: J(0) = {0, 1}, J(1) = {0} (the leader has velocity 1), J(2) empty
    x = parse(text, a)
    n, m = jam
    assert spec.lifetime(x, n, m, a, horizon=200) == tau
    assert spec.lifetime_by_theorem(x, n, m, a) == tau


# --- exact messages: every parameter name a message shows (the "message" survivors) ------
#
# The expected text of a bad a, v or number is the spec's own message for that parameter
# name (spec.positive / spec.to_fraction called with the name the docstring gives), so the
# table checks which name each function passes, exactly, whatever the wording of
# positive's message; the function-specific messages are written out.


def message(call) -> str:
    with pytest.raises(ModelError) as err:
        call()
    return str(err.value)


def bad(value: object, name: str, check=spec.positive) -> str:
    return message(lambda: check(value, name))


P = ((0, F(0)),)  # one signed particle at site 0, velocity 0
EXACT = [
    # a = 0 where a is the acceleration
    ("step a", lambda: spec.step(X, 0), bad(0, "a")),
    ("orbit a", lambda: spec.orbit(X, 0), bad(0, "a")),
    ("accelerate a", lambda: spec.accelerate(X, 0), bad(0, "a")),
    ("travel a", lambda: spec.travel(X, 0), bad(0, "a")),
    ("time_average_velocity a", lambda: spec.time_average_velocity(X, 0), bad(0, "a")),
    ("parse a", lambda: spec.parse("0.", 0), bad(0, "a")),
    ("parse_signed a", lambda: spec.parse_signed("0.", 0), bad(0, "a")),
    ("render a", lambda: spec.render((F(0), H), 0), bad(0, "a")),
    ("render_signed a", lambda: spec.render_signed(P, 0, 0, 1), bad(0, "a")),
    ("signed_step a", lambda: spec.signed_step(P, 0), bad(0, "a")),
    ("w a", lambda: spec.w(0, 0), bad(0, "a")),
    ("weight a", lambda: spec.weight(X, 0, 1, 0), bad(0, "a")),
    ("jam_history a", lambda: list(spec.jam_history(X, 0, 0, 0, 1, 1)), bad(0, "a")),
    ("lifetime a", lambda: spec.lifetime(X, 0, 0, 0), bad(0, "a")),
    ("lifetime_by_theorem a", lambda: spec.lifetime_by_theorem(X, 0, 0, 0), bad(0, "a")),
    ("basin_by_theorem a", lambda: spec.basin_by_theorem(X, 0, 0, 0), bad(0, "a")),
    ("basin_by_dynamics a", lambda: spec.basin_by_dynamics(X, 0, 0, 0), bad(0, "a")),
    ("gamma1 a", lambda: spec.gamma1(0), bad(0, "a")),
    ("fundamental_diagram a", lambda: spec.fundamental_diagram("1/2", 0), bad(0, "a")),
    # v = 0 where v is the maximal velocity
    ("step v", lambda: spec.step(X, "1/2", 0), bad(0, "v")),
    ("orbit v", lambda: spec.orbit(X, "1/2", 0), bad(0, "v")),
    ("accelerate v", lambda: spec.accelerate(X, "1/2", 0), bad(0, "v")),
    ("travel v", lambda: spec.travel(X, "1/2", 0), bad(0, "v")),
    ("time_average_velocity v", lambda: spec.time_average_velocity(X, "1/2", 0), bad(0, "v")),
    ("is_admissible v", lambda: spec.is_admissible(X, 0), bad(0, "v")),
    ("check_admissible v", lambda: spec.check_admissible(X, 0), bad(0, "v")),
    ("signed_admissible v", lambda: spec.signed_admissible(P, 0), bad(0, "v")),
    ("signed_step v", lambda: spec.signed_step(P, "1/2", 0), bad(0, "v")),
    ("jam_history v", lambda: list(spec.jam_history(X, 0, 0, "1/2", 0, 1)), bad(0, "v")),
    ("lifetime v", lambda: spec.lifetime(X, 0, 0, "1/2", 0), bad(0, "v")),
    ("basin_by_dynamics v", lambda: spec.basin_by_dynamics(X, 0, 0, "1/2", 0), bad(0, "v")),
    ("gamma1 v", lambda: spec.gamma1("1/2", 0), bad(0, "v")),
    ("gamma2 v", lambda: spec.gamma2(0), bad(0, "v")),
    ("fundamental_diagram v", lambda: spec.fundamental_diagram("1/2", 1, 0), bad(0, "v")),
    # numbers that are not numbers, named as the docstrings say
    ("w z", lambda: spec.w("x", "1/2"), bad("x", "z", spec.to_fraction)),
    ("rho", lambda: spec.fundamental_diagram("x", "1/2"), bad("x", "rho", spec.to_fraction)),
    (
        "signed velocity",
        lambda: spec.signed_step(((0, "x"),), "1/2"),
        bad("x", "site 0 velocity", spec.to_fraction),
    ),
    (
        "signed site",
        lambda: spec.signed_step((("x", 0),), "1/2"),
        bad("x", "particle 0: site", lambda value, name: whole(value, name, None)),
    ),
    # the function-specific messages, written out
    (
        "signed pair",
        lambda: spec.signed_step(((0, 0, 0),), "1/2"),
        "particle 0: expected a (site, velocity) pair, got (0, 0, 0)",
    ),
    (
        "signed pair k",
        lambda: spec.signed_step(((0, 0), (2, 0), "ab"), "1/2"),
        "particle 2: expected a (site, velocity) pair, got 'ab'",
    ),
    (
        "token",
        lambda: spec.parse("0x.", "1/2"),
        "site 1: cannot read token 'x'; use '.', an integer, 'a', or a rational like '3/4'",
    ),
    (
        "token 01",
        lambda: spec.parse("0 01", "1/2"),
        "site 1: cannot read token '01'; use '.', an integer, 'a', or a rational like '3/4'",
    ),
    (
        "token 1/02",  # each side of the slash in canonical form, no leading zero
        lambda: spec.parse("0 1/02", "1/2"),
        "site 1: cannot read token '1/02'; use '.', an integer, 'a', or a rational like '3/4'",
    ),
    (
        "token -0",
        lambda: spec.parse_signed("0 -0", "1/2"),
        "site 1: cannot read token '-0'; use '.', an integer, 'a', or a rational like '3/4'",
    ),
    (
        "negative velocity",
        lambda: spec.parse("0-1", "1/2"),
        "site 1: negative velocity '-1'; configurations have velocities >= 0 "
        "(use parse_signed for the signed dynamics of Section 1)",
    ),
    (
        "weight empty",
        lambda: spec.weight(X, 3, 2, "1/2"),
        "segment x[3, 2] is empty; W needs n <= m",
    ),
    (
        "no particles",
        lambda: spec.space_average_velocity((H, H)),
        "the configuration has no particles; V^space needs at least one",
    ),
    (
        "ring without particles",
        lambda: spec.time_average_velocity((H, H), "1/2"),
        "the ring has no particles; the time average velocity needs one",
    ),
]


@pytest.mark.parametrize(("call", "expected"), [e[1:] for e in EXACT], ids=[e[0] for e in EXACT])
def test_exact_messages(call, expected: str) -> None:
    assert message(call) == expected


def test_positive_and_to_fraction_messages_written_out() -> None:
    """The wording the table above takes from the spec, written out once."""
    assert bad(0, "a") == "a must be positive, got 0; pass e.g. a=1 or a='1/2'"
    assert bad("-1/2", "v") == "v must be positive, got -1/2; pass e.g. v=1 or v='1/2'"
    assert bad("x", "z", spec.to_fraction) == (
        "z: cannot read 'x' as a number; write e.g. '1/3', '2' or '0.25' (ASCII digits)"
    )


def test_jams_read_the_ring_round() -> None:
    # x = 0 . 0 0: on the ring site 0's left neighbour is site 3 (a particle), so the only
    # jam starts at site 2 and runs round through site 0 to the hole at site 1 (m = 4);
    # on the line site -1 is a hole: jams [0, 0] and [2, 3]
    x = (F(0), H, F(0), F(0))
    assert spec.jams(x, "ring") == ((2, 4),)
    assert spec.jams(x, "line") == ((0, 0), (2, 3))
    assert spec.jams(x) == ((0, 0), (2, 3))  # the default is the line


# --- survivors of the 'other' category: boundaries and defaults, by hand ---------------


def test_signed_order_and_collision_messages() -> None:
    # (e:adm) for signed particles: sites increase strictly, and j - i > max(0, x_l, -x_r,
    # x_l - x_r) for neighbours (i, x_l), (j, x_r)
    with pytest.raises(NotAdmissible) as err:
        spec.signed_step(((2, 0), (1, 0)), "1/2")
    assert str(err.value) == "site 1: sites must increase strictly, but site 1 follows 2"
    with pytest.raises(NotAdmissible) as err:
        spec.signed_step(((1, 0), (1, 0)), "1/2")
    assert str(err.value) == "site 1: sites must increase strictly, but site 1 follows 1"
    assert err.value.site == 1
    with pytest.raises(NotAdmissible) as err:
        spec.signed_step(((0, 2), (1, 0)), "1/2", 2)
    assert str(err.value) == (
        "site 0: velocity 2 and the next particle at site 1 with velocity 0 violate (e:adm); "
        "the pair would collide"
    )
    assert err.value.site == 0
    # 2 - 0 > max(0, -1, 2, 1) = 2 fails; 2 - 0 > max(0, 1, 1, 2) = 2 fails
    assert not spec.signed_admissible(((0, -1), (2, -2)), 2)
    assert not spec.signed_admissible(((0, 1), (2, -1)), 2)
    assert spec.signed_admissible(((0, 1), (3, -1)), 2)  # 3 > 2


def test_defaults_of_travel_and_signed_step() -> None:
    # a lone particle, a = 1: velocities 0, 1, then v: three steps cover 0 + 1 + 1 (v = 1)
    x = (F(0), H, H, H, H)
    assert spec.travel(x, 1, steps=3) == (2,)
    assert spec.travel(x, 1, 2, 3) == (3,)  # 0 + 1 + 2 with v = 2
    assert spec.travel((F(1), H, H, H, H), 1) == (1,)  # one step by default
    # on the line the window grows: the leader at site 1 drives on at velocity 1
    assert spec.travel((F(0), F(1)), "1/2", 1, 3, "line") == (1, 3)
    # signed: v = 1 caps the leader's 1 + 1/2
    p = ((0, F(1)), (5, F(0)))
    assert spec.signed_step(p, "1/2") == ((1, F(1)), (5, F(1, 2)))
    assert spec.signed_step(p, "1/2", 2) == ((1, F(3, 2)), (5, F(1, 2)))


def test_fundamental_diagram_uses_v_in_gamma1() -> None:
    # v = 2, a = 1/2: gamma_1 = 1/(1 + 2 2) = 1/5 < 1/4 <= gamma_2 = 1/3: both branches,
    # lower min{2, (4 - 1)/2} = 3/2 and upper v = 2 (gamma_1 with v = 1 would be 1/3 > 1/4)
    assert spec.fundamental_diagram("1/4", "1/2", 2) == {F(3, 2), 2}


def test_w_of_negative_velocities_is_zero() -> None:
    # (e:weight): w(z) = 0 for z < 0
    assert spec.w(-1, "1/2") == 0
    assert spec.w("-1/3", "1/3") == 0
    assert spec.w(0, "1/3") == 3


def test_sigma_and_basin_check_their_own_boundary() -> None:
    # 0 . 1: on the ring the particle at site 2 runs into site 0; on the line it may go
    x = (F(0), H, F(1))
    with pytest.raises(NotAdmissible):
        spec.sigma(x)
    assert spec.sigma(x, "line") == (F(0), H, H, F(1))
    # on the line a trailing hole changes nothing (sites outside the window are holes), and
    # 0 . 1 . is admissible on the ring too: both must give the same basin
    assert spec.basin_by_theorem(x, 0, 0, "1/2") == spec.basin_by_theorem(x + (H,), 0, 0, "1/2")


def test_signed_tokens() -> None:
    # "-1" is one token; the next character starts the next token
    assert spec.parse_signed("-1a", "1/2") == ((0, F(-1)), (1, F(1, 2)))
    assert spec.parse_signed("-10", "1/2") == ((0, F(-1)), (1, F(0)))
    assert spec.parse_signed("0.-1", "1/2") == ((0, F(0)), (2, F(-1)))


# --- spec/limits.py and spec/constructions.py (the start families) -----------------------


def test_size_text_units() -> None:
    # binary units, three significant digits; from 1000 bits on the exact power of ten
    table = {
        0: "0 B",
        1023: "1.02e+03 B",
        1024: "1 KiB",
        1536: "1.5 KiB",
        2**20: "1 MiB",
        5 * 2**30: "5 GiB",
        2**40: "1 TiB",
        2**50: "1 PiB",
        2**60: "1 EiB",
        2**70: "1.02e+03 EiB",  # EiB is the last unit
        2**999: "4.65e+282 EiB",  # 1000 bits: still a float
        2**1000: "10^301 B",  # 1001 bits
    }
    assert {n: limits.size_text(n) for n in table} == table


CONSTRUCTION_MESSAGES = [
    (lambda: c.check_length(2.0), "length must be a whole number >= 1, got 2.0"),
    (lambda: c.check_length(True), "length must be a whole number >= 1, got True"),
    (lambda: c.check_length(0), "length must be a whole number >= 1, got 0"),
    (
        lambda: c.free("x", 4),
        "rho: cannot read 'x' as a number; write e.g. '1/3', '2' or '0.25' (ASCII digits)",
    ),
    (lambda: c.free("3/2", 4), "rho must lie in (0, 1], got 3/2; a ring needs a particle"),
    (
        lambda: c.random("1/100", 10, 0),
        "rho = 1/100 on L = 10 sites rounds to no particle; use a longer ring (L >= 51) or a "
        "larger rho",
    ),
    (
        lambda: c.random("1/3", 1, 0),  # 1/3 + 1/2 rounds down to 0; L >= 2
        "rho = 1/3 on L = 1 sites rounds to no particle; use a longer ring (L >= 2) or a "
        "larger rho",
    ),
    (lambda: c.free("1/2", 4, 0), "v must be positive, got 0; pass e.g. v=1 or v='1/2'"),
    (
        lambda: c.free("1/2", 4, "3/2"),
        "v = 3/2: the free start needs a whole v (a free particle moves [v] < v sites per "
        "step); use v = 1, 2, ...",
    ),
    (
        lambda: c.free("2/3", 3),
        "rho = 2/3: the free start is defined only up to gamma_2 = 1/(1 + v) = 1/2 (each "
        "particle needs v = 1 holes ahead); use a smaller rho or the random start",
    ),
    (lambda: c.velocity_grid(0), "a must be positive, got 0; pass e.g. a=1 or a='1/2'"),
    (
        lambda: c.random_velocities("1/2", 4, 0, 0),
        "a must be positive, got 0; pass e.g. a=1 or a='1/2'",
    ),
    (
        lambda: c.random_velocities("1/2", 4, 0, "1/2", 0),
        "v must be positive, got 0; pass e.g. v=1 or v='1/2'",
    ),
    (
        lambda: c.start("jammed", "1/2", 4, "1/2", 0),
        "v must be positive, got 0; pass e.g. v=1 or v='1/2'",
    ),
    (
        lambda: c.start("x", "1/2", 4, "1/2"),
        "start must be one of free, jammed, random, random-velocities, perturbed, got 'x'",
    ),
    (
        lambda: c.instability_sites((F(0), "y"), "1/2"),
        "site 1: cannot read 'y' as a number; write e.g. '1/3', '2' or '0.25' (ASCII digits)",
    ),
    (lambda: spec.n_holes((0,), "a", 1), "n must be a whole number, got 'a'"),
    (lambda: spec.n_holes((0,), 1, "b"), "m must be a whole number, got 'b'"),
]


@pytest.mark.parametrize(("call", "expected"), CONSTRUCTION_MESSAGES)
def test_construction_messages(call, expected: str) -> None:
    assert message(call) == expected


def test_small_rings_and_counts() -> None:
    assert c.check_length(1) == 1
    assert c.random("1/10", 10, 0).count(H) == 9  # round(1/10 * 10) = 1 particle suffices
    assert c.jammed(1, 1) == (0,)
    assert spec.n_holes(X, 3, 2) == 0  # an empty segment has no holes
    # S_{k,0} over the particle sites k > 0 of 0 0 . 0: k = 1 (1/1), k = 3 (2/3)
    assert list(c.running_densities((F(0), F(0), H, F(0)), 0)) == [(1, 1), (3, F(2, 3))]


def test_perturbation_by_hand() -> None:
    # free(1/2, 8): velocity 1 at 0, 2, 4, 6; S_{k,l} = 1/2 > gamma_1 = 1/3 at every even
    # site, each a weak maximum: n = 2, 4, 6; kept greedily with gaps >= 2, 4: 2, 4
    free = c.free("1/2", 8)
    assert c.instability_sites(free, "1/2") == [2, 4]
    assert c.perturbation(free, "1/2") == (0, H, 0, H, 0, H, 1, H)
    # one particle ahead of site 0 at S = 1/4: above gamma_1 = 1/5 for v = 2 (a = 1/2),
    # not above 1/3 for the default v = 1
    x = (F(1), H, H, H, F(1), H, H, H, H, H)
    assert c.instability_sites(x, "1/2") == []
    assert c.instability_sites(x, "1/2", 2) == [4]
    assert c.perturbation(x, "1/2") == (0, H, H, H, 1, H, H, H, H, H)
    assert c.perturbation(x, "1/2", 2) == (0, H, H, H, 0, H, H, H, H, H)
    assert c.perturbation((F(1, 2), H, H), "1/2") == (0, H, H)  # site 0 always at rest
    # v = 2: free places velocity 2 at 0 and 3; S_{3,0} = 1/3 > gamma_1(1/2, 2) = 1/5
    assert c.perturbed("1/6", 12, "1/2", 2) == (0, H, H, 0, *[H] * 8)


def test_start_passes_every_parameter() -> None:
    assert c.start("free", "1/6", 12, "1/2", 2) == (2, H, H, 2, *[H] * 8)
    assert c.start("jammed", "1/2", 4, "1/2") == (0, 0, H, H)
    assert c.start("perturbed", "1/6", 12, "1/2", 2) == c.perturbed("1/6", 12, "1/2", 2)
    assert c.start("perturbed", "1/2", 8, "1/2") == (0, H, 0, H, 0, H, 1, H)
    assert c.start("random", "1/2", 8, "1/2") == c.random("1/2", 8, 0) != c.random("1/2", 8, 1)
    drawn = c.start("random-velocities", "1/2", 8, "1/2", 2, seed=3)
    assert drawn == c.random_velocities("1/2", 8, 3, "1/2", 2)
    assert drawn != c.random_velocities("1/2", 8, 3, "1/2")  # v = 2 allows velocity 2


def brute_first_local_maximum(x: spec.Config, start: int, threshold: F) -> int | None:
    """The definition, term by term: every S_{k,start} with both neighbours compared."""
    terms = [
        (k, F(sum(e >= 0 for e in x[start + 1 : k + 1]), k - start))
        for k in range(start + 1, len(x))
        if x[k] >= 0
    ]
    for j, (k, s) in enumerate(terms):
        left = j == 0 or s >= terms[j - 1][1]
        right = j == len(terms) - 1 or s >= terms[j + 1][1]
        if left and right and s > threshold:
            return k
    return None


def test_first_local_maximum_is_the_definition() -> None:
    import random

    rng = random.Random(11)
    for _ in range(400):
        size = rng.randint(1, 14)
        x = tuple(F(0) if rng.random() < rng.random() else H for _ in range(size))
        start = rng.randrange(size)
        threshold = F(rng.randint(0, 6), 6)
        assert c.first_local_maximum(x, start, threshold) == brute_first_local_maximum(
            x, start, threshold
        ), (x, start, threshold)
    # S from 0 over 0 . 0 0 . . 0 0: 1/2, 2/3, 1/2, 4/7: the maximum 2/3 at site 3, then
    # the last term 4/7 >= 1/2 before it
    x = (F(0), H, F(0), F(0), H, H, F(0), F(0))
    assert c.first_local_maximum(x, 0, F(1, 3)) == 3
    assert c.first_local_maximum(x, 0, F(2, 3)) is None
    assert c.first_local_maximum(x, 3, F(1, 3)) == 7  # 1/3, 1/2 (last, rising)
    assert c.first_local_maximum(x, 0, F(3, 5)) == 3


# --- spec/limits.py, spec/notation.py, spec/signed.py: the survivors of the dde1d5f run ----


def test_machine_memory_is_the_kernel_total() -> None:
    # Linux: SC_PHYS_PAGES x SC_PAGE_SIZE is MemTotal of /proc/meminfo (kB), read here
    # independently
    meminfo = Path("/proc/meminfo")
    if not meminfo.exists():
        pytest.skip("no /proc/meminfo on this system")
    total = int(meminfo.read_text().split("\n")[0].split()[1]) * 1024
    assert limits.machine_memory() == total


def test_count_and_work_limits() -> None:
    assert limits.count_text(2**999) == "5.36e+300"  # 1000 bits: still a float
    assert limits.count_text(2**1000) == "10^301"
    with pytest.raises(ModelError) as err:
        limits.check_work(5, "job", default=4)
    assert str(err.value) == (
        "job would take about 5 site updates, more than the limit of 4 (SPEC_MAX_UPDATES); "
        "ask for less, or pass max_work= to lift the limit"
    )
    limits.check_work(1, "job", max_work=1)  # a limit of one unit is a limit


NOTATION_MESSAGES = [
    (
        lambda: spec.parse(5, "1/2"),
        "text must be a str in the paper's notation such as '01..1.', got int 5",
    ),
    (
        lambda: spec.parse("0-", "1/2"),
        "site 1: cannot read token '-'; use '.', an integer, 'a', or a rational like '3/4'",
    ),
    (
        lambda: spec.parse_signed("-0", "1/2"),
        "site 0: cannot read token '-0'; use '.', an integer, 'a', or a rational like '3/4'",
    ),
    (lambda: spec.parse_signed("1", "1/2", origin="x"), "origin must be a whole number, got 'x'"),
    (lambda: spec.render((F(0),), "1/2", 5), "sep must be a str such as ' ' or None, got 5"),
    (lambda: spec.render_signed([], "1/2", "x", 2), "start must be a whole number, got 'x'"),
    (lambda: spec.render_signed([], "1/2", 0, "y"), "stop must be a whole number, got 'y'"),
    (
        lambda: spec.render_signed([], "1/2", 3, 2),
        "stop = 2 is below start = 3; render sites start..stop-1",
    ),
    (
        lambda: spec.signed_step(5, "1/2"),
        "particles: expected a sequence of velocities (hole -1), got int 5",
    ),
]


@pytest.mark.parametrize(("call", "expected"), NOTATION_MESSAGES)
def test_notation_messages(call, expected: str) -> None:
    assert message(call) == expected


def test_signed_notation_by_hand() -> None:
    # origin may be negative; a sign binds to the next token, '-0' is no velocity
    assert spec.parse_signed("1 . -1", "1/2", origin=-2) == ((-2, 1), (0, -1))
    assert spec.parse_signed("1.-a", "1/2") == ((0, 1), (2, F(-1, 2)))
    assert spec.parse_signed("a -a", "1/3") == ((0, F(1, 3)), (1, F(-1, 3)))
    assert spec.render((F(0), H, F(1)), "1/2", " ") == "0 . 1"
    p = ((-2, F(1)), (0, F(-1)), (4, F(1, 2)))
    # sites -3..1: site -2 is the first inside, 0 the last particle inside; 4 outside
    assert spec.render_signed(p, "1/2", -3, 2) == ". 1 . -1 ."
    assert spec.render_signed(p, "1/2", -2, 4) == "1 . -1 . . ."  # start included, stop not
    assert spec.render_signed(p, "1/2", 0, 5) == "-1 . . . a"
    assert spec.render_signed(p, "1/2", 3, 3) == ""  # an empty row
    with pytest.raises(
        ModelError,
        match=r"^render_signed: a row of 10{18} sites would need "
        r"about 6\.94 EiB of memory, more than the limit of ",
    ):
        spec.render_signed([], "1/2", -(10**18), 0)


def test_signed_corrections_by_hand() -> None:
    from blank_traffic.spec import signed

    literal, figure = signed.RULES["literal"], signed.RULES["figure"]
    # (e:adm-cor1), literal: only where (e:adm) fails for the pair with the next particle;
    # (0, 5/2), (3, 0): 3 > max{0, 5/2, 0, 5/2} holds, so 5/2 stays (the next but one,
    # (4, -1), is not its neighbour); (3, 0), (4, -1): 1 > max{0, 0, 1, 1} fails: min{0, 0}
    sites, vel = [0, 3, 4], [F(5, 2), F(0), F(-1)]
    assert signed.correct_forward(sites, vel, literal) == [F(5, 2), 0, -1]
    # (e:adm-cor2) from the second particle on: the first has no particle behind it
    assert signed.correct_backward([0, 5], [F(-1), F(0)], figure) == [-1, 0]
    # room behind the second: 5 - 0 - 1 - max{0, x_{(i-1)_-} = 0} = 4; printed: max{-3, 4}
    assert signed.correct_backward([0, 5], [F(0), F(-3)], literal) == [0, 4]
    assert signed.correct_backward([0, 5], [F(0), F(-3)], figure) == [0, -3]


# --- spec/averages.py, model.py, params.py, jams.py: the survivors of the dde1d5f run -----


def one_at_rest() -> spec.Config:
    return (F(0), H, H, H)  # L = 4, N = 1: state_bytes 64 + 8 * 4 + ENTRY_BYTES


def test_time_average_velocity_default_caps(monkeypatch: pytest.MonkeyPatch) -> None:
    from blank_traffic.spec import averages

    monkeypatch.setattr(averages, "SPEC_MAX_UPDATES", 40)  # default cap SPEC_MAX_UPDATES // L = 10
    monkeypatch.setattr(averages, "SPEC_QUICK_UPDATES", 20)  # the quick cap 20 // L = 5
    # ceil(v/a) = 100 > 10: the quick cap, and the refusal says why
    assert message(lambda: spec.time_average_velocity(one_at_rest(), "1/100")) == (
        "max_steps: the orbit did not repeat within 5 steps (default SPEC_MAX_UPDATES // L = 10)"
        "; at a = 1/100 a particle needs ceil(v/a) = 100 steps to reach v from rest, more "
        "than the default cap; pass a larger max_steps"
    )
    # ceil(v/a) = 10 = the default cap: the whole cap; velocity 1 at step 10, the orbit
    # repeats at step 14
    assert message(lambda: spec.time_average_velocity(one_at_rest(), "1/10")) == (
        "max_steps: the orbit did not repeat within 10 steps (default SPEC_MAX_UPDATES // L = "
        "10); pass a larger max_steps"
    )
    monkeypatch.setattr(averages, "SPEC_QUICK_UPDATES", 2)  # 2 // L = 0: at least one step
    assert "within 1 steps (default SPEC_MAX_UPDATES // L = 10); at a = 1/100" in message(
        lambda: spec.time_average_velocity(one_at_rest(), "1/100")
    )
    monkeypatch.setattr(averages, "SPEC_MAX_UPDATES", 4)  # 4 // 8 = 0: at least one step
    assert message(lambda: spec.time_average_velocity(X, "1/2")).startswith(
        "max_steps: the orbit did not repeat within 1 steps (default SPEC_MAX_UPDATES // L = 1)"
        "; at a = 1/2 a particle needs ceil(v/a) = 2 steps"
    )
    # the table of states within MAX_MEMORY: 308 bytes a state (64 + 32 + 112 + 100)
    per_state = 64 + 8 * 4 + spec.model.ENTRY_BYTES + 100
    monkeypatch.setattr(averages, "SPEC_MAX_UPDATES", 40)
    monkeypatch.setattr(averages, "MAX_MEMORY", 3 * per_state)
    monkeypatch.setattr(averages, "SPEC_QUICK_UPDATES", 10**6)
    assert message(lambda: spec.time_average_velocity(one_at_rest(), "1/100")).startswith(
        "max_steps: the orbit did not repeat within 3 steps (default SPEC_MAX_UPDATES // L = 3)"
    )


def test_time_average_velocity_explicit_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    from blank_traffic.spec import averages

    monkeypatch.setattr(averages, "SPEC_MAX_UPDATES", 44)  # the default shown: 44 // 8 = 5
    assert message(lambda: spec.time_average_velocity(X, "1/100", max_steps=3)) == (
        "max_steps: the orbit did not repeat within 3 steps (default SPEC_MAX_UPDATES // L = 5); "
        "pass a larger max_steps"
    )
    monkeypatch.setattr(averages, "SPEC_MAX_UPDATES", 4)
    assert "(default SPEC_MAX_UPDATES // L = 1); pass" in message(
        lambda: spec.time_average_velocity(X, "1/100", max_steps=3)
    )
    assert message(lambda: spec.time_average_velocity(X, "1/2", max_steps=0)) == (
        "max_steps must be a whole number >= 1, got 0"
    )
    # a fixed point repeats after one step; a particle driving round 2 sites after two
    assert spec.time_average_velocity((F(0), F(0)), "1/2", max_steps=1) == 0
    assert spec.time_average_velocity((F(1), H), 1, max_steps=2) == 1
    assert message(lambda: spec.time_average_velocity((F(1), H), 1, max_steps=1)).startswith(
        "max_steps: the orbit did not repeat within 1 steps"
    )
    # keeping 10 states of 308 bytes: 3080 bytes fit, one byte less does not
    per_state = 64 + 8 * 4 + spec.model.ENTRY_BYTES + 100
    x = one_at_rest()
    assert spec.time_average_velocity(x, "1/2", max_steps=10, max_memory=10 * per_state) == 1
    assert message(
        lambda: spec.time_average_velocity(x, "1/2", max_steps=10, max_memory=10 * per_state - 1)
    ) == (
        "time_average_velocity: 10 states would need about 3.01 KiB of memory, more than the "
        "limit of 3.01 KiB; ask for less, or pass max_memory= to lift the limit"
    )


def test_orbit_step_and_admissibility_defaults() -> None:
    x = (F(1), H, H, H)
    assert spec.orbit(x, "1/2") == (x, (H, F(1), H, H))  # one step, v = 1
    assert spec.step(x, "1/2") == (H, F(1), H, H)  # v = 1 caps 1 + 1/2
    assert not spec.is_admissible((F(2), H, H, H))  # |x_i| <= v = 1
    assert spec.is_admissible((F(2), H, H, H), 2)
    size = 64 + 8 * len(X) + spec.model.ENTRY_BYTES * 4  # state_bytes(X): 4 particles
    assert len(spec.orbit(X, "1/2", steps=9, max_memory=10 * size)) == 10
    assert message(lambda: spec.orbit(X, "1/2", steps=9, max_memory=10 * size - 1)) == (
        "orbit: 10 configurations would need about 5.62 KiB of memory, more than the limit of "
        "5.62 KiB; ask for less, or pass max_memory= to lift the limit"
    )
    assert spec.travel((), "1/2", steps=5, max_work=5) == ()  # an empty window costs a step


def test_sigma_refuses_what_it_cannot_shift() -> None:
    # 0 + 3/2 >= i_+ = 1 although [3/2] = 1 and the particle ahead moves on: no collision
    with pytest.raises(NotAdmissible):
        spec.sigma((F(3, 2), F(1), H, H), "line")
    # on the ring the particle at 3 has i_+ = 4 (site 0 again): 3 + 1 < 4 fails
    with pytest.raises(NotAdmissible):
        spec.sigma((F(1), H, H, F(1)))
    assert spec.sigma((F(1), H, H, F(1)), "line") == (H, F(1), H, H, F(1))


PARAM_MESSAGES = [
    (lambda: spec.density(X, "x"), "n must be a whole number, got 'x'"),
    (lambda: spec.density(X, 0, "y"), "m must be a whole number, got 'y'"),
    (lambda: spec.n_particles(X, "x", 1), "n must be a whole number, got 'x'"),
    (lambda: spec.n_particles(X, 0, "y"), "m must be a whole number, got 'y'"),
    (
        lambda: spec.basin_by_dynamics(parse("a....00", "1/2"), 5, "y", "1/2"),
        "m must be a whole number, got 'y'",
    ),
    (
        lambda: spec.to_fraction("1" * 203, "x"),
        "x: '11111111111111111111'... is too long to be a parameter",
    ),
    (
        lambda: spec.to_fraction("1" * 202, "x"),
        "x: numerator or denominator has more than 100 digits; use a smaller number",
    ),
    (
        lambda: spec.to_fraction("\u0663", "x"),
        "x: cannot read '\u0663' as a number; write e.g. '1/3', '2' or '0.25' (ASCII digits)",
    ),
    (
        lambda: spec.to_fraction("1e101", "x"),
        "x: the exponent of '1e101' is beyond +-100; use a smaller number",
    ),
    (
        lambda: spec.to_fraction("1e100", "x"),
        "x: numerator or denominator has more than 100 digits; use a smaller number",
    ),
    (
        lambda: spec.to_fraction("1/0", "x"),
        "x: cannot read '1/0' as a number; write e.g. '1/3', '2' or '0.25'",
    ),
]


@pytest.mark.parametrize(("call", "expected"), PARAM_MESSAGES)
def test_param_messages(call, expected: str) -> None:
    assert message(call) == expected


def test_shown() -> None:
    from blank_traffic.spec.params import shown

    class Broken:
        def __repr__(self) -> str:
            raise RuntimeError("no repr")

    assert shown(2**127) == repr(2**127)  # 128 bits, 39 digits: printed
    assert shown(2**128) == "an integer of about 39 digits"  # 129 bits
    assert shown(Broken()) == "a Broken"
    assert shown("x" * 38) == repr("x" * 38)  # 40 characters with the quotes
    assert shown("x" * 39) == "'" + "x" * 36 + "..."  # 41: cut to 37 and '...'


def test_n_particles_and_basin_by_dynamics_by_hand(monkeypatch: pytest.MonkeyPatch) -> None:
    assert spec.n_particles(X, 0, 3) == 2
    assert spec.n_particles(X, 2, 7) == 2
    # a....00, a = 1/2: the particle at 0 reaches v = 1 and stays behind the jam when v = 1;
    # with v = 2 it catches up and joins J(t)
    x = parse("a....00", "1/2")
    assert spec.basin_by_dynamics(x, 5, 6, "1/2") == (5, 6)
    assert spec.basin_by_dynamics(x, 5, 6, "1/2", 2) == (0, 5, 6)
    monkeypatch.setattr(JAMS, "SPEC_MAX_UPDATES", 7)  # cap 7 // 7 = 1 step
    assert message(lambda: spec.basin_by_dynamics(x, 5, 6, "1/2")) == (
        "horizon: J(t) is still alive after 1 steps (SPEC_MAX_UPDATES // L) and may live up to "
        "w (m + 1) = 14; pass horizon= to follow it that far"
    )


# --- spec/jams.py: the survivors of the 48557b1 run -------------------------------------


def site_message(value: object, name: str) -> str:
    return message(lambda: whole(value, name, None))


JAM_MESSAGES = [
    ("weight n", lambda: spec.weight(X, "x", 1, "1/2"), site_message("x", "n")),
    ("weight m", lambda: spec.weight(X, 0, "x", "1/2"), site_message("x", "m")),
    ("lifetime n", lambda: spec.lifetime(X, "x", 0, "1/2"), site_message("x", "n")),
    ("lifetime m", lambda: spec.lifetime(X, 0, "x", "1/2"), site_message("x", "m")),
    # basin_by_theorem and jam_history leave n and m to check_jam
    ("check_jam n", lambda: spec.basin_by_theorem(X, "x", 0, "1/2"), site_message("x", "n")),
    ("check_jam m", lambda: spec.basin_by_theorem(X, 0, "x", "1/2"), site_message("x", "m")),
    (
        "jam_history n",
        lambda: list(spec.jam_history(X, "x", 0, "1/2", 1, 1)),
        site_message("x", "n"),
    ),
    (
        "jam_history horizon",
        lambda: list(spec.jam_history(X, 0, 0, "1/2", 1, "x")),
        bad("x", "horizon", lambda value, name: whole(value, name)),
    ),
    (
        "cond unknown",
        lambda: spec.basin_by_theorem(X, 0, 0, "1/2", cond="nope"),
        "cond must be one of 'printed', 'shifted', 'corrected' (or a spec.BasinCondition), "
        "got 'nope'",
    ),
    (
        "cond unhashable",  # a list cannot even be looked up in the table
        lambda: spec.basin_by_theorem(X, 0, 0, "1/2", cond=["printed"]),
        "cond must be one of 'printed', 'shifted', 'corrected' (or a spec.BasinCondition), "
        "got ['printed']",
    ),
]


@pytest.mark.parametrize(
    ("call", "expected"), [e[1:] for e in JAM_MESSAGES], ids=[e[0] for e in JAM_MESSAGES]
)
def test_jam_messages(call, expected: str) -> None:
    assert message(call) == expected


def test_site_and_horizon_messages_written_out() -> None:
    assert site_message("x", "n") == "n must be a whole number, got 'x'"
    assert bad("x", "horizon", lambda value, name: whole(value, name)) == (
        "horizon must be a whole number >= 0, got 'x'"
    )


def test_counts_past_the_window() -> None:
    # X has particles at 0, 1, 4, 6 in a window of 8; on the line every other site is a hole
    assert spec.n_particles(X, 0, 20) == 4
    assert spec.n_particles(X, -5, 20) == 4
    assert spec.n_holes(X, 0, 20) == 21 - 4
    assert spec.n_particles(X, 5, 7) == 1


def test_jam_history_stops_at_the_horizon() -> None:
    # 0 0 . with v = 1/2: no particle ever reaches velocity 1, so J = x[0, 1] outlives every
    # horizon and the history is the horizon + 1 pairs t = 0..horizon
    x = parse("00.", "1/2")
    assert spec.jams(x) == ((0, 1),)
    assert len(list(spec.jam_history(x, 0, 1, "1/2", "1/2", 3))) == 4
    assert spec.lifetime(x, 0, 1, "1/2", "1/2", horizon=3) is None


def test_within_work_cap_at_its_boundary(monkeypatch: pytest.MonkeyPatch) -> None:
    # one particle at rest on one site, a = 1/4: J(t) is the particle while its velocity
    # 0, 1/4, 1/2, 3/4 is below 1, so the history is t = 0..3 and tau = 4 = w (m + 1)
    x = (F(0),)
    assert spec.lifetime(x, 0, 0, "1/4") == 4
    monkeypatch.setattr(JAMS, "SPEC_MAX_UPDATES", 3)  # cap 3 // 1 = 3: t = 3 is still allowed
    assert spec.lifetime(x, 0, 0, "1/4") == 4
    monkeypatch.setattr(JAMS, "SPEC_MAX_UPDATES", 2)  # cap 2 // 1 = 2: refused at t = 3
    assert message(lambda: spec.lifetime(x, 0, 0, "1/4")) == (
        "horizon: J(t) is still alive after 2 steps (SPEC_MAX_UPDATES // L) and may live up to "
        "w (m + 1) = 4; pass horizon= to follow it that far"
    )
    assert spec.lifetime(x, 0, 0, "1/4", horizon=4) == 4  # an explicit horizon is not capped
    # a....00, a = 1/2, L = 7: cap 7 // 7 = 1 step, and the message names the bound 14
    monkeypatch.setattr(JAMS, "SPEC_MAX_UPDATES", 7)
    assert message(lambda: spec.lifetime(parse("a....00", "1/2"), 5, 6, "1/2")) == (
        "horizon: J(t) is still alive after 1 steps (SPEC_MAX_UPDATES // L) and may live up to "
        "w (m + 1) = 14; pass horizon= to follow it that far"
    )


def test_shift_refuses_to_pass_round_the_ring() -> None:
    from blank_traffic.spec.model import shift

    # 0 . 2 on a ring of 3: the particle at site 2 moves to 4, past site 3 = the particle at
    # site 0 once round; on the line it simply moves on
    with pytest.raises(NotAdmissible) as err:
        shift((F(0), H, F(2)), "ring")
    assert err.value.site == 2
    assert str(err.value) == (
        "site 2: velocity 2 carries the particle to site 4, onto or past the next particle "
        "(there at site 3); sigma needs an admissible configuration"
    )
    assert shift((F(0), H, F(2)), "line") == (F(0), H, H, H, F(2))
    # onto the next particle is refused as well as past it: 0 . 1 (ring), 1 0 (line)
    with pytest.raises(NotAdmissible) as err:
        shift((F(0), H, F(1)), "ring")
    assert str(err.value) == (
        "site 2: velocity 1 carries the particle to site 3, onto or past the next particle "
        "(there at site 3); sigma needs an admissible configuration"
    )
    with pytest.raises(NotAdmissible, match="^site 0: velocity 1 carries the particle to site 1,"):
        shift((F(1), F(0)), "line")
    # three particles: the wrap pair is checked against the last one, not skipped
    with pytest.raises(NotAdmissible, match="^site 4: velocity 2 carries .* to site 6,"):
        shift((F(0), H, F(0), H, F(2)), "ring")
    # a lone particle never meets itself, whatever its velocity
    assert shift((F(3), H), "ring") == (H, F(3))


def test_entries_messages_and_limits() -> None:
    from blank_traffic.spec import model

    order = "has no order; pass the velocities as a tuple or list in site order"
    assert message(lambda: model.entries("01")) == (
        "x: a configuration is a sequence of velocities; use parse(text, a) for text"
    )
    assert message(lambda: model.entries(b"01")) == (
        "x: a configuration is a sequence of velocities, not bytes"
    )
    assert message(lambda: model.entries({0})) == f"x: a set {order}"
    assert message(lambda: model.entries({0: 1})) == f"x: a dict {order}"
    assert model.entries(iter([0, -1])) == (0, -1)  # a generator: read up to the size limit
    # check_admissible's default v is 1
    with pytest.raises(
        NotAdmissible, match=r"^site 0: velocity 3/2 is outside \[0, v\] = \[0, 1\]"
    ):
        spec.check_admissible((F(3, 2), H, H))
    # check_memory: max_memory is a whole number >= 1, and 1 byte is a limit
    assert message(lambda: limits.check_memory(5, "job", max_memory="x")) == (
        "max_memory must be a whole number >= 1, got 'x'"
    )
    assert message(lambda: limits.check_memory(5, "job", max_memory=0)) == (
        "max_memory must be a whole number >= 1, got 0"
    )
    limits.check_memory(1, "job", max_memory=1)
    assert message(lambda: limits.check_memory(2, "job", max_memory=1)) == (
        "job would need about 2 B of memory, more than the limit of 1 B; ask for less, or pass "
        "max_memory= to lift the limit"
    )


def test_entries_size_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    import itertools

    import numpy as np
    from blank_traffic.spec import model

    # room for exactly 10 entries: a sized input is judged by its length, an iterator by
    # reading at most one entry more than fits
    monkeypatch.setattr(model, "MAX_MEMORY", 10 * model.ENTRY_BYTES)
    monkeypatch.setattr(limits, "MAX_MEMORY", 10 * model.ENTRY_BYTES)
    over = "would need about 1.2 KiB of memory, more than the limit of 1.09 KiB; ask for less"
    assert len(model.entries([0] * 10)) == 10
    assert model.entries(iter(range(10))) == tuple(range(10))
    assert message(lambda: model.entries([0] * 11)).startswith(
        f"x: a configuration of 11 sites {over}"
    )
    assert message(lambda: model.entries(iter([0] * 11))).startswith(
        f"x: a configuration of over 10 sites {over}"
    )
    # an endless iterator is refused after reading 11 entries, not read to its end
    assert message(lambda: model.entries(itertools.repeat(0))).startswith(
        f"x: a configuration of over 10 sites {over}"
    )
    assert message(lambda: model.entries(np.array(5))).startswith(
        "x: expected a sequence of velocities, got array(5) ("
    )


def test_exact_numbers_and_their_refusals() -> None:
    import numbers

    class Half:
        """A Rational that is not a Fraction: read by its numerator and denominator."""

        numerator, denominator = 1, 2

    numbers.Rational.register(Half)
    assert spec.to_fraction(Half(), "x") == F(1, 2)
    assert message(lambda: spec.to_fraction(float("inf"), "x")) == "x: inf is not a finite number"
    assert message(lambda: spec.to_fraction(float("-inf"), "x")) == "x: -inf is not a finite number"
    assert message(lambda: spec.to_fraction(float("nan"), "x")) == "x: nan is not a finite number"
    # a float is taken exactly up to denominator MAX_FLOAT_DENOMINATOR = 1024
    assert spec.to_fraction(1 / 1024, "x") == F(1, 1024)
    # the hint is the nearest fraction with denominator <= 1000 (1/1001 would be exact)
    assert message(lambda: spec.to_fraction(1 / 1001, "x")) == (
        "x: the float 0.000999000999000999 is not exactly a fraction with a small denominator; "
        "pass the string '1/1000' instead"
    )
    assert message(lambda: spec.to_fraction([1], "x")) == (
        "x: expected a number or a string such as '1/3', got [1]"
    )
    assert message(lambda: spec.positive("x", "a")) == bad("x", "a", spec.to_fraction)


def test_the_refusals_of_the_work_limit_seed_length_and_start() -> None:
    """Survivors of the 22 Dec fast-tier mutation run of spec/constructions.py, spec/jams.py
    and spec/limits.py: the default hint, the seed's name and bound, the longest ring, the
    start's a by name, and a jam with v < 1 checked before its answer."""
    assert message(lambda: limits.refuse_work(11, "x", 10)) == (
        "x is estimated at 11 site-steps, more than --max-work 10; ask for less, or pass a "
        "larger --max-work"
    )
    assert message(lambda: c.random(F(1, 2), 4, -1)) == "seed must be a whole number >= 0, got -1"
    assert c.random(F(1, 2), 4, 0).count(HOLE) == 2
    assert c.check_length(c.MAX_LENGTH) == c.MAX_LENGTH
    assert message(lambda: c.check_length(c.MAX_LENGTH + 1)) == (
        f"length {c.MAX_LENGTH + 1}: a spec configuration of more than {c.MAX_LENGTH} sites "
        "does not fit in memory; use a shorter ring"
    )
    assert message(lambda: c.start("free", F(1, 2), 4, "x")).startswith("a: cannot read 'x'")
    from blank_traffic.spec.jams import lifetime

    x = parse(".0.", F(1, 2))
    assert lifetime(x, 1, 1, F(1, 2), F(1, 2)) is None  # v < 1: nothing moves, J lives for ever
    assert lifetime(x, 1, 1, F(1, 2), F(1, 2), horizon=3) is None
    assert message(lambda: lifetime(x, 1, 1, F(1, 2), F(1, 2), horizon=-1)) == (
        "horizon must be a whole number >= 0, got -1"
    )


def test_every_commands_work_limit_is_resolved_in_one_place() -> None:
    """spec.limits.command_limit: None is the default of every command, a whole number >= 1
    is taken as it is, anything else is refused by the name it was given."""
    assert limits.command_limit(None) == limits.COMMAND_MAX_SITE_STEPS == 10**10
    assert limits.command_limit(1) == 1 and limits.command_limit(10**20) == 10**20
    assert message(lambda: limits.command_limit(0)) == "max_work must be a whole number >= 1, got 0"
    assert message(lambda: limits.command_limit(0, "--max-work")).startswith("--max-work must be")
    assert limits.ring_site_steps(10, F(1, 3), F(2)) == 10 * (10 + 6)
