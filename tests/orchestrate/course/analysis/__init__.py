"""Tests of orchestrate.course.analysis."""
