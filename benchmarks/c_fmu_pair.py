"""Benchmark: a pair of C FMUs in a feedback loop, with orchestrate and with its peers.

The two-mass oscillator of the conformance suite (tests/conformance/two_mass_oscillator.py):
two instances of the ``oscillator_mass`` C FMU, coupled both ways (force one way,
displacement and velocity the other), h = 1 ms, 20 s, every output recorded at every
step.  The FMUs are plain C: a step costs what the master adds to the FMUs' own work.

Runs, each best of --repeat interleaved rounds, CPU time (this process, all threads, its
children): orchestrate with its compiled executor (the default) and its Python one; the
raw ctypes loop of the same FMI calls; the floor, the same calls in a loop written in C
(benchmarks/floor_loop.c); ecospy (Ecos, C++) without and with its CSV writer; libcosim
(libcosimpy, C++) from the system exported as SSP.  Stepping alone (set-up apart) is
timed for orchestrate (an observer told of the end of the initialization and of the run),
ecospy (``step_until``), libcosim (``simulate_until``) and the loops.  Prints the time
per step, the ratios of the targets, the machine and its load.

Run:  python benchmarks/c_fmu_pair.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.c_loop import floor_run, library as floor_library  # noqa: E402
from benchmarks.quarter_car_step import Stepped, StepClock, cpu_seconds, machine  # noqa: E402
from orchestrate import simulate  # noqa: E402
from orchestrate.fmu import FMUFile, Slave  # noqa: E402
from tests.conformance.cfmu.build import build_c_fmu  # noqa: E402
from tests.conformance.two_mass_oscillator import MASS_1, MASS_2, analytic, oscillator_system  # noqa: E402

STEP = 1e-3
STOP = 20.0
STEPS = round(STOP / STEP)
OUTPUTS = ["x", "v", "F_out"]


def run_orchestrate(fmu: Path, executor: str) -> Stepped:
    clock = StepClock()
    result = simulate(oscillator_system(fmu), stop_time=STOP, step_size=STEP, progress=False,
                      executor=executor, observers=[clock])
    return Stepped(result, clock.seconds)


def _pair(fmu: Path) -> tuple[Slave, Slave]:
    slaves = []
    for name, values in (("mass_1", MASS_1), ("mass_2", MASS_2)):
        slave = Slave(FMUFile.open(fmu), name)
        slave.setup_experiment(0.0, STOP)
        slave.set(values)
        slave.enter_initialization_mode()
        slave.exit_initialization_mode()
        slaves.append(slave)
    return slaves[0], slaves[1]


def _close(*slaves: Slave) -> None:
    for slave in slaves:
        slave.terminate()
        slave.free()


def run_raw_ctypes(fmu: Path) -> Stepped:
    """The FMI calls of a Jacobi step from a Python loop, with prepared ctypes arrays."""
    one, two = _pair(fmu)
    gets = [s.channel(OUTPUTS, "Real", "get") for s in (one, two)]
    set_one, set_two = one.channel(["F_in"], "Real", "set"), two.channel(["x_in", "v_in"], "Real", "set")
    step, get, put = one.dll.fmi2DoStep, one.dll.fmi2GetReal, one.dll.fmi2SetReal
    c1, c2 = one.component, two.component
    (g1, g2), rows = gets, np.empty((STEPS + 1, 7))
    began = cpu_seconds()
    for n in range(STEPS):
        t = n * STEP
        step(c1, t, STEP, 1)
        step(c2, t, STEP, 1)
        get(c1, g1.vrs, 3, g1.values)
        set_two.values[0], set_two.values[1] = g1.values[0], g1.values[1]
        put(c2, set_two.vrs, 2, set_two.values)
        get(c2, g2.vrs, 3, g2.values)
        set_one.values[0] = g2.values[2]
        put(c1, set_one.vrs, 1, set_one.values)
        row = rows[n + 1]
        row[0] = t + STEP
        row[1:4] = g1.array
        row[4:] = g2.array
    seconds = cpu_seconds() - began
    _close(one, two)
    return Stepped(rows, seconds)


def run_floor(fmu: Path) -> Stepped:
    """The same FMI calls in a loop written in C."""
    one, two = _pair(fmu)
    floor_library()  # compiled before the clock starts
    began = cpu_seconds()
    rows = floor_run([(one, OUTPUTS, [("F_in", two, "F_out")]),
                      (two, OUTPUTS, [("x_in", one, "x"), ("v_in", one, "v")])], STEPS, STEP)
    seconds = cpu_seconds() - began
    _close(one, two)
    return Stepped(rows, seconds)


def run_ecospy(fmu: Path, directory: Path, writer: bool) -> Stepped:
    from ecospy import EcosSimulation, EcosSimulationStructure

    structure = EcosSimulationStructure()
    for name in ("mass_1", "mass_2"):
        structure.add_model(name, str(fmu))
    structure.make_real_connection("mass_1::x", "mass_2::x_in")
    structure.make_real_connection("mass_1::v", "mass_2::v_in")
    structure.make_real_connection("mass_2::F_out", "mass_1::F_in")
    structure.add_parameter_set("initial", {
        **{f"mass_1::{k}": v for k, v in MASS_1.items()}, **{f"mass_2::{k}": v for k, v in MASS_2.items()}})
    sim = EcosSimulation(structure=structure, step_size=STEP)
    if writer:
        sim.add_csv_writer(str(directory / "ecospy.csv"))
    sim.init(parameter_set="initial")
    began = cpu_seconds()
    sim.step_until(STOP)
    seconds = cpu_seconds() - began
    sim.terminate()
    sim.free()
    return Stepped(None, seconds)


def run_libcosim(ssp: Path) -> Stepped:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=round(STEP * 1e9))
    began = cpu_seconds()
    if not execution.simulate_until(round(STOP * 1e9)):
        raise RuntimeError("libcosim did not reach the stop time")
    return Stepped(execution.status().current_time, cpu_seconds() - began)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="rounds (the best of each run is kept)")
    args = parser.parse_args(argv)
    before = machine()
    with tempfile.TemporaryDirectory() as tmp:
        directory = Path(tmp)
        fmu = build_c_fmu("oscillator_mass", directory)
        from orchestrate.ssp import export_ssp

        ssp = export_ssp(oscillator_system(fmu), directory / "pair.ssp", 0.0, STOP, STEP)
        runs = {
            "orchestrate (jacobi), compiled executor": lambda: run_orchestrate(fmu, "compiled"),
            "orchestrate (jacobi), Python executor": lambda: run_orchestrate(fmu, "python"),
            "raw ctypes FMI calls from Python": lambda: run_raw_ctypes(fmu),
            "floor: the FMI calls in a C loop": lambda: run_floor(fmu),
            "ecospy step_until, no writer": lambda: run_ecospy(fmu, directory, False),
            "ecospy + its CSV writer": lambda: run_ecospy(fmu, directory, True),
            "libcosim (libcosimpy) from our SSP": lambda: run_libcosim(ssp),
        }
        total = {name: [] for name in runs}
        stepping = {name: [] for name in runs}
        values = {}
        for _ in range(args.repeat):
            for name, run in runs.items():
                began = cpu_seconds()
                outcome = run()
                total[name].append(cpu_seconds() - began)
                stepping[name].append(outcome.seconds)
                values[name] = outcome.value
    per = 1e6 / STEPS
    result = values["orchestrate (jacobi), compiled executor"]
    exact = analytic(result.time)
    error = np.max(np.abs(result["mass_1.x"] - exact[:, 0]))
    same = values["orchestrate (jacobi), Python executor"].values.tobytes() == result.values.tobytes()
    print(f"two-mass oscillator, two C FMUs in a feedback loop: h = {STEP:g} s, {STEPS} steps, every "
          f"output recorded; best of {args.repeat} interleaved rounds, CPU time")
    print(f"machine: {before}; after: load {' '.join(f'{x:.2f}' for x in __import__('os').getloadavg())}")
    print(f"orchestrate: max |x1 - exact| = {error:.1e} m; compiled and Python executors "
          f"{'give the same bits' if same else 'DIFFER'}\n")
    print(f"{'run':44s} {'stepping us/step':>16s} {'whole run us/step':>18s}")
    best_stepping = {name: min(t) for name, t in stepping.items()}
    for name in runs:
        print(f"{name:44s} {best_stepping[name] * per:16.2f} {min(total[name]) * per:18.2f}")
    orch = best_stepping["orchestrate (jacobi), compiled executor"]
    print("\ntargets, stepping alone, in this run:")
    print(f"  orchestrate / libcosim        {orch / best_stepping['libcosim (libcosimpy) from our SSP']:5.2f}"
          "  (target <= 0.5)")
    print(f"  orchestrate / ecospy          {orch / best_stepping['ecospy step_until, no writer']:5.2f}"
          "  (target <= 1.0)")
    print(f"  orchestrate / floor (C loop)  {orch / best_stepping['floor: the FMI calls in a C loop']:5.2f}")
    print(f"  orchestrate / its Python executor "
          f"{orch / best_stepping['orchestrate (jacobi), Python executor']:5.2f}")
    return 0 if same and math.isfinite(error) else 1


if __name__ == "__main__":
    sys.exit(main())
