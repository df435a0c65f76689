"""Tests of orchestrate.ssp."""
