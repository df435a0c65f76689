"""Enumeration ports (FMI 2.0: Integers with a declared type) in orchestrate.

The gear selector (C, ``cfmu/models/gear_selector``) has an Enumeration input
``demand``, an Enumeration output ``gear`` equal to it, an Enumeration output
``cycle`` that steps low, mid, high ((k mod 3) + 1 after k steps) and a Real
``ratio = 3 / demand``.  Recorded without a variable list (every output) and
set as a start value, they must give those values, as fmpy does.
"""

from __future__ import annotations

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from orchestrate import System, simulate


def test_the_fmu_validates(c_fmu):
    assert validate_fmu(str(c_fmu("gear_selector"))) == []


def test_enumeration_outputs_are_recorded_and_inputs_set(c_fmu):
    path = c_fmu("gear_selector")
    system = System().add("box", path, {"demand": 2})
    result = simulate(system, stop_time=1.0, step_size=0.1, progress=False)
    assert {"box.gear", "box.cycle", "box.ratio"} <= set(result.columns)
    steps = np.arange(len(result.time))
    assert np.array_equal(result["box.cycle"], steps % 3 + 1)
    assert np.all(result["box.gear"] == 2)
    assert np.all(result["box.ratio"] == 1.5)
    theirs = simulate_fmu(str(path), stop_time=1.0, step_size=0.1, start_values={"demand": 2},
                          output=["gear", "cycle", "ratio"])
    for name in ("gear", "cycle", "ratio"):
        assert np.array_equal(result[f"box.{name}"], theirs[name]), name
