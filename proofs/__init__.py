"""blank_traffic.proofs (see DESIGN.md)."""
