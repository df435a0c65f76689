"""Tests of the FMI units (fmus/): their physics, FMI behaviour, front end, build and hosts."""
