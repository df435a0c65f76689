"""Tests of orchestrate.course.scenarios."""
