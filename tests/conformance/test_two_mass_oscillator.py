"""The two-mass oscillator benchmark split into two C FMUs: a feedback loop with an analytic solution.

Mass 1 (spring and damper to the wall) takes the coupling force F; mass 2
(spring and damper to the wall, coupling spring and damper to mass 1) takes
the displacement and velocity of mass 1 and returns F, which depends directly
on them.  Each FMU integrates its mass to ~1e-13 within a step, so what differs
from the monolithic solution (a matrix exponential) is the coupling error.

Checked: ``jacobi`` and ``gauss_seidel`` equal the textbook Jacobi and
Gauss-Seidel loops written here on raw fmpy ``FMU2Slave`` calls, and both
converge at first order (the error halves with h).
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from orchestrate import simulate

from .two_mass_oscillator import MASS_1, MASS_2, analytic, oscillator_system

STOP = 5.0
# value references of oscillator_mass.xml
F_IN, X_IN, V_IN, X, V, F_OUT = range(6)
NAMES = {"m": 6, "c": 7, "d": 8, "c_k": 9, "d_k": 10, "x0": 11, "v0": 12}


def orchestrate_run(path, algorithm: str, h: float) -> tuple[np.ndarray, np.ndarray]:
    """(time, [x1, v1, x2, v2, F]) of orchestrate's run."""
    result = simulate(oscillator_system(path), stop_time=STOP, step_size=h, algorithm=algorithm,
                      variables=["mass_1.x", "mass_1.v", "mass_2.x", "mass_2.v", "mass_2.F_out"])
    return result.time, result.values


def raw_slaves(path, tmp_path) -> tuple[FMU2Slave, FMU2Slave]:
    description = read_model_description(str(path))
    folder = extract(str(path), str(tmp_path / "oscillator_mass"))
    slaves = []
    for name, parameters in (("mass_1", MASS_1), ("mass_2", MASS_2)):
        slave = FMU2Slave(guid=description.guid, unzipDirectory=folder,
                          modelIdentifier="oscillator_mass", instanceName=name)
        slave.instantiate()
        slave.setupExperiment(startTime=0.0, stopTime=STOP)
        slave.setReal([NAMES[k] for k in parameters], list(parameters.values()))
        slave.enterInitializationMode()
        slaves.append(slave)
    return slaves[0], slaves[1]


def textbook_exchange(one: FMU2Slave, two: FMU2Slave) -> list[float]:
    """Read the outputs, set the inputs; F (direct feedthrough of x_in, v_in) is read after they are set."""
    x1, v1 = one.getReal([X, V])
    x2, v2 = two.getReal([X, V])
    two.setReal([X_IN, V_IN], [x1, v1])
    force = two.getReal([F_OUT])[0]
    one.setReal([F_IN], [force])
    return [x1, v1, x2, v2, force]


def textbook_loop(path, tmp_path, h: float, step) -> np.ndarray:
    """Initialize both masses, then ``step(one, two, t, h, last_row) -> row`` to STOP; the rows."""
    one, two = raw_slaves(path, tmp_path)
    textbook_exchange(one, two)
    for slave in (one, two):
        slave.exitInitializationMode()
    rows = [textbook_exchange(one, two)]
    for n in range(round(STOP / h)):
        rows.append(step(one, two, n * h, h, rows[-1]))
    for slave in (one, two):
        slave.terminate()
        slave.freeInstance()
    return np.array(rows)


def jacobi_step(one: FMU2Slave, two: FMU2Slave, t: float, h: float, last: list[float]) -> list[float]:
    """Both masses step on the inputs of t, then the textbook exchange."""
    one.doStep(t, h)
    two.doStep(t, h)
    return textbook_exchange(one, two)


def gauss_seidel_step(one: FMU2Slave, two: FMU2Slave, t: float, h: float, last: list[float]) -> list[float]:
    """Mass 1 steps on mass 2's newest force, then mass 2 on mass 1's new state."""
    one.setReal([F_IN], [last[4]])
    one.doStep(t, h)
    x1, v1 = one.getReal([X, V])
    two.setReal([X_IN, V_IN], [x1, v1])
    two.doStep(t, h)
    x2, v2, force = two.getReal([X, V, F_OUT])
    return [x1, v1, x2, v2, force]


@pytest.mark.parametrize("algorithm, step", [("jacobi", jacobi_step), ("gauss_seidel", gauss_seidel_step)])
def test_orchestrate_is_the_textbook_loop(c_fmu, tmp_path, algorithm, step):
    path = c_fmu("oscillator_mass")
    time, values = orchestrate_run(path, algorithm, 0.01)
    expected = textbook_loop(path, tmp_path, 0.01, step)
    assert np.allclose(time, np.arange(len(expected)) * 0.01, rtol=0, atol=1e-12)
    assert np.max(np.abs(values - expected)) < 1e-12


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel"])
def test_the_coupling_error_is_first_order(c_fmu, algorithm):
    path = c_fmu("oscillator_mass")
    errors = []
    for h in (0.01, 0.005, 0.0025):
        time, values = orchestrate_run(path, algorithm, h)
        errors.append(np.max(np.abs(values[:, :4] - analytic(time))))
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    print(f"{algorithm}: max error {errors} for h = 0.01, 0.005, 0.0025; ratios {ratios}")
    assert all(1.8 <= r <= 2.2 for r in ratios), ratios
