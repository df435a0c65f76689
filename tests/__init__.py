"""The test suite, arranged like the code: units/ (fmus), orchestrate/ and its subpackages, conformance/ (foreign FMUs), helpers/."""
