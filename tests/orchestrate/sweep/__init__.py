"""Tests of orchestrate.sweep."""
