"""The one error hierarchy of blank-traffic (docs/DESIGN.md, Errors)."""

from __future__ import annotations


class ModelError(ValueError):
    """Bad input to the model: the message says what is wrong and how to fix it."""


class NotAdmissible(ModelError):
    """A configuration that violates (e:adm-pos) or (e:adm); ``site`` names where."""

    def __init__(self, site: int, message: str) -> None:
        super().__init__(f"site {site}: {message}")
        self.site = site
        self.reason = message


class ClaimViolation(AssertionError):
    """A statement of the paper checked at run time failed on this input (a finding)."""
