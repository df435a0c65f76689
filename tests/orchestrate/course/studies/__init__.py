"""Tests of orchestrate.course.studies."""
