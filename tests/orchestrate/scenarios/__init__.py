"""Tests of orchestrate.scenarios."""
