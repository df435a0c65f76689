"""An FMU that declares no independent variable counts seconds (FMI 2.0's default time unit).

The C FMUs of this suite are written by hand, not by pythonfmu, and declare no
``time``: a plain simulate labels their time ``s``, in the result, its CSV
sidecar and its plot.  Beside a unit that declares months, the declared unit
is the experiment's (an FMU declaring nothing does not disagree).
"""

from __future__ import annotations

import json

import matplotlib.pyplot as plt
from fmpy import read_model_description

from orchestrate import System, simulate
from orchestrate.experiment import DEFAULT_TIME_UNIT


def test_a_foreign_fmu_without_a_declaration_counts_seconds(c_fmu, tmp_path):
    path = c_fmu("first_order_lag")
    assert not [v for v in read_model_description(str(path)).modelVariables
                if v.causality == "independent"]
    system = System()
    system.add("lag", path)
    result = simulate(system, stop_time=1.0, step_size=0.1)
    assert result.info["time_unit"] == DEFAULT_TIME_UNIT == "s"
    sidecar = json.loads(result.to_csv(tmp_path / "lag.csv").with_suffix(".json").read_text())
    assert sidecar["units"]["time"] == "s"
    figure = result.plot()
    assert figure.axes[0].get_xlabel() == "time [s]"
    plt.close(figure)


def test_a_foreign_fmu_beside_one_counting_months_takes_the_declared_months(c_fmu, fmu_paths):
    system = System()
    system.add("lag", c_fmu("first_order_lag"))
    system.add("predator_prey", fmu_paths["predator_prey"])
    assert simulate(system, stop_time=1.0, step_size=0.1).info["time_unit"] == "month"
