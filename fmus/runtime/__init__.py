"""Runtime of the units: equations, stepping models and FMI plumbing.

This package is embedded in every FMU under a name unique to the unit and its
source version (so that several FMUs in one Python process never share code by
accident), and it imports only the Python standard library, plus pythonfmu in
:mod:`.fmi_slave` and :mod:`.slaves`, which the FMU also embeds.
"""
