"""Tests of orchestrate.course.explore."""
