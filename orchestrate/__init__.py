"""orchestrate: an fmpy-based master algorithm for FMI 2.0 Co-Simulation FMUs."""
