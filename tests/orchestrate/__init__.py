"""Tests of orchestrate's core (orchestrate/*.py): systems, algorithms, results, command line."""
