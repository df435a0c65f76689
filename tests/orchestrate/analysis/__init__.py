"""Tests of orchestrate.analysis."""
