"""File inputs are set in the exchange's pass, with the other inputs, in feedthrough order.

An algebraic loop of two C FMUs with direct feedthrough: ``adder`` (y = u1 - u2)
takes its ``u1`` from a table and its ``u2`` from ``gain`` (y = 0.5 u), which takes
the adder's ``y``.  A textbook Jacobi master written here on fmpy's ``FMU2Slave``
steps both, reads every output, then sets each instance's inputs, the table's
value included, and reads its outputs again, in feedthrough order: orchestrate must
give the same values at every communication point.
"""

from __future__ import annotations

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from orchestrate import System, simulate

H, STOP = 0.1, 1.0
#: u1 on every grid point (a table row there is set exactly); u1(0) = 0 makes the loop's
#: initial fixed point exactly 0
TIMES = np.round(np.arange(0.0, STOP + H / 2, H), 12)
U1 = np.array([0.0, 0.8, 0.9, 0.1, -0.8, -1.0, -0.3, 0.7, 1.0, 0.4, -0.5])


def _slave(path, name, tmp_path):
    description = read_model_description(str(path))
    slave = FMU2Slave(guid=description.guid, modelIdentifier=description.coSimulation.modelIdentifier,
                      unzipDirectory=extract(str(path), str(tmp_path / name)), instanceName=name)
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    return slave


def textbook_jacobi(adder_path, gain_path, tmp_path) -> np.ndarray:
    """(adder.y, gain.y) at every point of the textbook Jacobi master with the table's u1."""
    adder, gain = _slave(adder_path, "adder", tmp_path), _slave(gain_path, "gain", tmp_path)
    U1_, U2, Y, K2 = 0, 1, 2, 4
    GAIN_U, GAIN_Y, GAIN_K = 0, 1, 2
    adder.setReal([K2], [-1.0])
    gain.setReal([GAIN_K], [0.5])
    for slave in (adder, gain):
        slave.enterInitializationMode()
        slave.exitInitializationMode()
    rows = [(0.0, 0.0)]
    for k in range(1, len(TIMES)):
        adder.doStep((k - 1) * H, H)
        gain.doStep((k - 1) * H, H)
        gain_y = gain.getReal([GAIN_Y])[0]                  # outputs read after the step
        adder.setReal([U1_, U2], [U1[k], gain_y])           # then the adder's inputs, the table's too
        adder_y = adder.getReal([Y])[0]                     # its direct output read again
        gain.setReal([GAIN_U], [adder_y])                   # then the gain's input
        rows.append((adder_y, gain.getReal([GAIN_Y])[0]))
    for slave in (adder, gain):
        slave.terminate()
        slave.freeInstance()
    return np.array(rows)


def test_a_file_input_in_an_algebraic_loop_is_set_in_the_exchange(c_fmu, tmp_path):
    table = tmp_path / "u1.csv"
    table.write_text("time,adder.u1\n" + "".join(f"{t:.12g},{float(u)!r}\n" for t, u in zip(TIMES, U1)))
    system = System().add("adder", c_fmu("adder"), {"k2": -1.0}).add("gain", c_fmu("gain"), {"k": 0.5})
    system.connect("adder.y", "gain.u").connect("gain.y", "adder.u2")
    result = simulate(system, stop_time=STOP, step_size=H, inputs=table, progress=False)
    expected = textbook_jacobi(c_fmu("adder"), c_fmu("gain"), tmp_path)
    assert np.allclose(result.time, TIMES, rtol=0, atol=1e-12)
    got = np.column_stack([result["adder.y"], result["gain.y"]])
    assert np.array_equal(got, expected)
