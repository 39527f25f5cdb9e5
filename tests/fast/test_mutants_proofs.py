"""Tests that kill the mutants mutmut found surviving in proofs (docs/RELIABILITY.md)."""
