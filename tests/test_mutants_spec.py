"""Tests that kill the mutants mutmut found surviving in spec (docs/RELIABILITY.md)."""
