"""Tests of orchestrate.explore."""
