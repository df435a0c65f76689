"""Tests of orchestrate.studies."""
