"""blank_traffic.impl (see DESIGN.md)."""
