"""Shared helpers of the tests: independent references, small systems, command-line runners, fixture builders."""
