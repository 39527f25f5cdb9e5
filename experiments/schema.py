"""The JSON schemas of the files ``--from`` reads (the outputs of ``fd``, ``hysteresis``
and ``atlas --json``), and the validator that checks a file against them before any of it
is used (issue 17, item 5).

The schemas are JSON Schema (draft 2020-12) documents written as Python dicts, so that
``jsonschema`` (a test extra) can check them in the tests; the bare install validates
with ``validate`` below, which implements the keywords these schemas use: ``type``,
``properties``, ``required``, ``items``, ``minItems``, ``maxItems``, ``enum``, ``const``,
``pattern``, ``minimum``, ``maximum``, ``maxLength``, and one keyword of its own,
``fraction`` (bounds of an exact "p/q" string, ignored by ``jsonschema``).  The message
names the first bad field by its path, e.g. ``points[3].V``.
"""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Any

#: An exact number as the outputs write it: "p" or "p/q", at most 60 digits a part.
FRACTION_PATTERN = r"^-?[0-9]{1,60}(/[1-9][0-9]{0,59})?$"


def frac(low: str | None = None, high: str | None = None, open_low: bool = False) -> dict:
    """A "p/q" string, with bounds checked by ``validate`` (low < x when ``open_low``)."""
    bounds: dict[str, Any] = {}
    if low is not None:
        bounds["min"], bounds["open_min"] = low, open_low
    if high is not None:
        bounds["max"] = high
    return {"type": "string", "pattern": FRACTION_PATTERN, "fraction": bounds}


WHOLE = {"type": "integer", "minimum": 0, "maximum": 2**63}
COUNT = {"type": "integer", "minimum": 1, "maximum": 2**63}
TEXT = {"type": "string", "maxLength": 10_000}
LIST_MAX = 10_000_000

PARAMETERS = {
    "a": frac("0", None, open_low=True),
    "v": frac("0", None, open_low=True),
}

FD = {
    "type": "object",
    "required": ["kind", "parameters", "gamma1", "gamma2", "points", "random_starts"],
    "properties": {
        "kind": {"const": "blank-traffic fd"},
        "parameters": {
            "type": "object",
            "required": ["a", "v", "length", "seeds"],
            "properties": {**PARAMETERS, "length": COUNT, "seeds": COUNT},
        },
        "gamma1": frac("0", "1"),
        "gamma2": frac("0", "1"),
        "points": {
            "type": "array",
            "minItems": 1,
            "maxItems": LIST_MAX,
            "items": {
                "type": "object",
                "required": ["family", "density", "V", "on_fd", "branch"],
                "properties": {
                    "family": TEXT,
                    "density": frac("0", "1"),
                    "V": frac("0"),
                    "on_fd": {"type": "boolean"},
                    "branch": {"enum": ["upper", "lower", "other"]},
                },
            },
        },
        "random_starts": {
            "type": "array",
            "maxItems": LIST_MAX,
            "items": {
                "type": "object",
                "required": ["family", "density", "upper", "rings", "fraction", "wilson95"],
                "properties": {
                    "family": TEXT,
                    "density": frac("0", "1"),
                    "upper": WHOLE,
                    "rings": COUNT,
                    "fraction": frac("0", "1"),
                    "wilson95": {
                        "type": "array",
                        "minItems": 2,
                        "maxItems": 2,
                        "items": {"type": "string", "pattern": r"^[01]\.[0-9]{1,20}$"},
                    },
                },
            },
        },
    },
}

ROW = {
    "type": "object",
    "required": ["density", "V"],
    "properties": {"density": frac("0", "1"), "V": frac("0")},
}

HYSTERESIS = {
    "type": "object",
    "required": ["kind", "parameters", "gamma1", "gamma2", "loops"],
    "properties": {
        "kind": {"const": "blank-traffic hysteresis"},
        "parameters": {
            "type": "object",
            "required": ["a", "v", "length", "protocol"],
            "properties": {**PARAMETERS, "length": COUNT, "protocol": TEXT},
        },
        "gamma1": frac("0", "1"),
        "gamma2": frac("0", "1"),
        "loops": {
            "type": "array",
            "minItems": 1,
            "maxItems": LIST_MAX,
            "items": {
                "type": "object",
                "required": ["seed", "up", "down", "leave_up", "return_down"],
                "properties": {
                    "seed": {"type": ["integer", "null"], "minimum": 0},
                    "up": {"type": "array", "maxItems": LIST_MAX, "items": ROW},
                    "down": {"type": "array", "maxItems": LIST_MAX, "items": ROW},
                    "leave_up": {"anyOf": [{"type": "null"}, frac("0", "1")]},
                    "return_down": {"anyOf": [{"type": "null"}, frac("0", "1")]},
                },
            },
        },
    },
}

ATLAS = {
    "type": "object",
    "required": ["kind", "parameters", "gamma1", "gamma2", "rings", "densities", "beyond_fd"],
    "properties": {
        "kind": {"const": "blank-traffic atlas"},
        "parameters": {
            "type": "object",
            "required": ["a", "v", "max_length"],
            "properties": {**PARAMETERS, "max_length": COUNT},
        },
        "gamma1": frac("0", "1"),
        "gamma2": frac("0", "1"),
        "rings": WHOLE,
        "rings_per_second": {"type": "number", "minimum": 0},
        "densities": {
            "type": "array",
            "maxItems": LIST_MAX,
            "items": {
                "type": "object",
                "required": ["density", "V", "fd"],
                "properties": {
                    "density": frac("0", "1"),
                    "V": {"type": "array", "maxItems": LIST_MAX, "items": frac("0")},
                    "fd": {"type": "array", "maxItems": LIST_MAX, "items": frac("0")},
                },
            },
        },
        "beyond_fd": {
            "type": "array",
            "maxItems": LIST_MAX,
            "items": {
                "type": "object",
                "required": ["density", "V"],
                "properties": {"density": frac("0", "1"), "V": frac("0")},
            },
        },
    },
}

#: The schema of each command's output, by command.
SCHEMAS = {"fd": FD, "hysteresis": HYSTERESIS, "atlas": ATLAS}

_TYPES: dict[str, tuple[type, ...]] = {
    "object": (dict,),
    "array": (list,),
    "string": (str,),
    "integer": (int,),
    "number": (int, float),
    "boolean": (bool,),
    "null": (type(None),),
}


def _is(value: object, name: str) -> bool:
    if isinstance(value, bool) and name in ("integer", "number"):
        return False
    return isinstance(value, _TYPES[name])


def _show(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def first_error(value: Any, schema: dict[str, Any], where: str = "") -> str | None:
    """The first way ``value`` breaks ``schema``, as "FIELD: what is wrong", or None."""
    here = where or "the file"
    if "anyOf" in schema:
        errors = [first_error(value, option, where) for option in schema["anyOf"]]
        if all(errors):
            return errors[-1]
    if "const" in schema and value != schema["const"]:
        return f"{here}: expected {schema['const']!r}, got {_show(value)}"
    if "enum" in schema and value not in schema["enum"]:
        return f"{here}: expected one of {schema['enum']}, got {_show(value)}"
    if "type" in schema:
        names = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(_is(value, name) for name in names):
            return f"{here}: expected {' or '.join(names)}, got {_show(value)}"
    if isinstance(value, str):
        if "maxLength" in schema and len(value) > schema["maxLength"]:
            return f"{here}: longer than {schema['maxLength']} characters"
        if "pattern" in schema and not re.search(schema["pattern"], value):
            what = "an exact number 'p/q'" if schema["pattern"] == FRACTION_PATTERN else "text"
            return f"{here}: expected {what} matching {schema['pattern']}, got {_show(value)}"
        if "fraction" in schema:
            return _fraction_error(value, schema["fraction"], here)
    if _is(value, "number"):
        if "minimum" in schema and value < schema["minimum"]:
            return f"{here}: expected at least {schema['minimum']}, got {_show(value)}"
        if "maximum" in schema and value > schema["maximum"]:
            return f"{here}: expected at most {schema['maximum']}, got {_show(value)}"
    if isinstance(value, list):
        if "minItems" in schema and len(value) < schema["minItems"]:
            return f"{here}: expected at least {schema['minItems']} entries, got {len(value)}"
        if "maxItems" in schema and len(value) > schema["maxItems"]:
            return f"{here}: expected at most {schema['maxItems']} entries, got {len(value)}"
        if "items" in schema:
            for k, item in enumerate(value):
                error = first_error(item, schema["items"], f"{where}[{k}]")
                if error:
                    return error
    if isinstance(value, dict):
        for key in schema.get("required", []):
            if key not in value:
                return f"{(where + '.' if where else '')}{key}: missing"
        for key, sub in schema.get("properties", {}).items():
            if key in value:
                error = first_error(value[key], sub, f"{where}.{key}" if where else key)
                if error:
                    return error
    return None


def _fraction_error(text: str, bounds: dict[str, Any], here: str) -> str | None:
    value = Fraction(text)  # the pattern bounds its size
    if "min" in bounds:
        low = Fraction(bounds["min"])
        if value < low or (bounds.get("open_min") and value == low):
            sign = ">" if bounds.get("open_min") else ">="
            return f"{here}: expected a number {sign} {low}, got {text!r}"
    if "max" in bounds and value > Fraction(bounds["max"]):
        return f"{here}: expected a number <= {bounds['max']}, got {text!r}"
    return None
