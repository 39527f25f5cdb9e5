"""blank_traffic.proofs (see docs/DESIGN.md)."""
