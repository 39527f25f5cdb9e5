"""Every claim the engines decide: the paper's (``blank_traffic.paper.registry``, in its
order) and then our own ring laws (``search.ring_laws``, docs/RING-LAWS.md), which need the
enumeration of rings and the experiments' laws and so live with the engines.  docs/CLAIMS.md
and the manifests list them in this order."""

from __future__ import annotations

from blank_traffic.paper.claims import Claim
from blank_traffic.paper.registry import CLAIMS as PAPER_CLAIMS
from blank_traffic.paper.registry import NO_FINITE_FORM

from .ring_laws import CLAIMS as RING_LAWS

__all__ = ["BY_ID", "CLAIMS", "NO_FINITE_FORM"]

CLAIMS: tuple[Claim, ...] = PAPER_CLAIMS + RING_LAWS

BY_ID: dict[str, Claim] = {c.id: c for c in CLAIMS}
