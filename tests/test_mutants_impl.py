"""Tests that kill the mutants mutmut found surviving in impl (docs/RELIABILITY.md)."""
