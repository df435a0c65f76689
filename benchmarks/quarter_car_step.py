"""Benchmark: the quarter_car_step scenario with orchestrate and with its peers.

road_profile -> quarter_car (report set, 0.1 m step on [1, 4) s), h = 1 ms, 8 s,
every output recorded at every step.  All runs use the same FMUs in one process
(the ecos command line is a child process); each is timed in CPU time (this
process, all its threads and its children), best of --repeat interleaved rounds,
so a busy machine does not skew the ratios.

Every run through FMI is made twice: with the FMUs' front end serving get and
set in C (``C``) and with every call going through pythonfmu's Python
(``pure``: FMU_COURSE_PURE_PYTHONFMU=1).  Peers run in their fastest mode and in
a like-for-like mode: ecospy without and with its CSV writer against
orchestrate without and with writing its CSV.  orchestrate runs with its compiled
executor (the default) and with its Python one; the floor is the same FMI calls
in a loop written in C (benchmarks/floor_loop.c).  ecospy and libcosim are also
timed stepping only (their set-up apart: loading, instantiating, initializing),
and so is orchestrate (its run less a run of one step).  Prints the time per
step, the ratio to orchestrate, C against pure for each run, the ratios of the
targets, the machine and its load.

Run:  python benchmarks/quarter_car_step.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import ctypes
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fmus import fmu_path  # noqa: E402
from fmus.runtime import quarter_car as qc  # noqa: E402
from fmus.runtime.slaves import QuarterCar, RoadProfile  # noqa: E402
from orchestrate import simulate  # noqa: E402
from orchestrate.fmu import FMUFile, Slave  # noqa: E402
from orchestrate.observers import Observer  # noqa: E402
from orchestrate.course.scenarios import get_scenario  # noqa: E402
from tests.helpers.front_end import PURE  # noqa: E402
from benchmarks.c_loop import floor_run, library as floor_library  # noqa: E402

STEP = 1e-3
STOP = 8.0
STEPS = round(STOP / STEP)
ROAD = {"kind": "step", "amplitude": 0.1, "t_start": 1.0, "t_end": 4.0}
CAR_OUTPUTS = [v.name for v in qc.SPEC.by_causality("output")]
ROAD_OUTPUTS = ["y_S", "dy_S", "t_next"]


def cpu_seconds() -> float:
    """CPU time used so far by this process and its finished children [s].

    CPU time, not wall time: the figures stay comparable on a busy machine.
    """
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def best(function, repeat: int) -> tuple[float, object]:
    """Smallest CPU time of ``repeat`` calls [s] and the last return value."""
    times, value = [], None
    for _ in range(repeat):
        began = cpu_seconds()
        value = function()
        times.append(cpu_seconds() - began)
    return min(times), value


def analytic_y_R(t: np.ndarray) -> np.ndarray:
    """Closed-form tyre path of the fixed-body car on the report's step road [m]."""
    p = qc.PARAMETER_SETS["report"]
    m, c, d, c_R = p["m_R"], p["c_A"] + p["c_R"], p["d"], p["c_R"]
    wn, zeta = math.sqrt(c / m), d / (2 * math.sqrt(c * m))
    wd = wn * math.sqrt(1 - zeta**2)

    def unit_step(tau):
        tau = np.maximum(tau, 0.0)
        s = 1 - np.exp(-zeta * wn * tau) * (np.cos(wd * tau) + zeta * wn / wd * np.sin(wd * tau))
        return np.where(tau > 0, s, 0.0)

    return 0.1 * c_R / c * (unit_step(t - 1.0) - unit_step(t - 4.0))


def set_start_values(setters, references: dict[str, int], values: dict[str, object]) -> None:
    """Set ``values`` through typed setters ``(set_real, set_boolean, set_string)``."""
    set_real, set_boolean, set_string = setters
    for key, value in values.items():
        if isinstance(value, bool):
            set_boolean([references[key]], [value])
        elif isinstance(value, str):
            set_string([references[key]], [value])
        else:
            set_real([references[key]], [float(value)])


class Stepped:
    """A run's value and the CPU time its stepping alone took [s] (its set-up apart)."""

    def __init__(self, value, seconds: float) -> None:
        self.value, self.seconds = value, seconds


# -- the runs ------------------------------------------------------------------------
def run_orchestrate():
    case = get_scenario("quarter_car_step").cases()[0]
    return simulate(case.system, stop_time=STOP, step_size=STEP, algorithm="jacobi", progress=False)


class StepClock(Observer):
    """The CPU time from the end of the initialization to the end of the run [s]: stepping alone."""

    def simulation_initialized(self, ports, start, stop, step_size) -> None:
        self.began = cpu_seconds()

    def simulation_finished(self, t) -> None:
        self.seconds = cpu_seconds() - self.began


def run_orchestrate_stepping(executor: str = "compiled"):
    """orchestrate's run, and its stepping alone (told by an observer of the start and the end)."""
    clock = StepClock()
    case = get_scenario("quarter_car_step").cases()[0]
    result = simulate(case.system, stop_time=STOP, step_size=STEP, algorithm="jacobi", progress=False,
                      executor=executor, observers=[clock])
    return Stepped(result, clock.seconds)


def run_c_floor():
    """The FMI calls of the raw ctypes loop in a loop written in C (benchmarks/floor_loop.c)."""
    pair = RawPair()
    try:
        floor_library()  # compiled before the clock starts
        began = cpu_seconds()
        rows = floor_run([(pair.road, ROAD_OUTPUTS, []),
                          (pair.car, CAR_OUTPUTS, [("y_S", pair.road, "y_S"), ("dy_S", pair.road, "dy_S")])],
                         STEPS, STEP)
        return Stepped(rows, cpu_seconds() - began)
    finally:
        pair.close()


class RawPair:
    """The two FMUs instantiated through orchestrate.fmu, for hand-written loops."""

    def __init__(self) -> None:
        self.road = Slave(FMUFile.open(fmu_path("road_profile")), "road_profile")
        self.car = Slave(FMUFile.open(fmu_path("quarter_car")), "quarter_car")
        for slave, values in ((self.road, ROAD), (self.car, qc.PARAMETER_SETS["report"])):
            slave.setup_experiment(0.0, STOP)
            slave.set(values)
            slave.enter_initialization_mode()
            slave.exit_initialization_mode()

    def close(self) -> None:
        for slave in (self.road, self.car):
            slave.terminate()
            slave.free()


def front_end_counter(slave: Slave, name: str) -> int:
    """The front end's counter ``fmu_course_<name>`` of ``slave`` (0 without the front end)."""
    function = getattr(slave.dll, f"fmu_course_{name}", None)
    if function is None:
        return 0
    function.restype, function.argtypes = ctypes.c_ulong, [ctypes.c_void_p]
    return function(slave.component)


def run_raw_ctypes(counts: dict[str, float] | None = None):
    """The FMI calls of one Jacobi step issued directly, with prepared ctypes arrays.

    ``counts``, if given, receives per step of the loop the calls that entered Python
    and the steps made in C of each FMU (the front end's counters)."""
    pair = RawPair()
    road_get = pair.road.channel(ROAD_OUTPUTS, "Real", "get")
    car_get = pair.car.channel(CAR_OUTPUTS, "Real", "get")
    car_set = pair.car.channel(["y_S", "dy_S"], "Real", "set")
    # each FMU's own functions: the two libraries are separate copies of the front end
    road_step, road_getr = pair.road.dll.fmi2DoStep, pair.road.dll.fmi2GetReal
    do_step, getr, setr = pair.car.dll.fmi2DoStep, pair.car.dll.fmi2GetReal, pair.car.dll.fmi2SetReal
    rc, cc = pair.road.component, pair.car.component
    rv, rn, rvals = road_get.vrs, road_get.size, road_get.values
    cv, cn, cvals = car_get.vrs, car_get.size, car_get.values
    sv, sn, svals = car_set.vrs, car_set.size, car_set.values
    out = np.empty((STEPS + 1, len(ROAD_OUTPUTS) + len(CAR_OUTPUTS) + 1))
    road_arr, car_arr = road_get.array, car_get.array
    road_getr(rc, rv, rn, rvals)
    svals[0], svals[1] = rvals[0], rvals[1]
    setr(cc, sv, sn, svals)
    getr(cc, cv, cn, cvals)
    slaves = {"road_profile": pair.road, "quarter_car": pair.car}
    entries = {name: front_end_counter(slave, "python_entries") for name, slave in slaves.items()}
    for n in range(STEPS):
        t = n * STEP
        road_step(rc, t, STEP, 1)
        do_step(cc, t, STEP, 1)
        road_getr(rc, rv, rn, rvals)
        svals[0], svals[1] = rvals[0], rvals[1]
        setr(cc, sv, sn, svals)
        getr(cc, cv, cn, cvals)
        row = out[n + 1]
        row[0] = t + STEP
        row[1:4] = road_arr
        row[4:] = car_arr
    if counts is not None:
        for name, slave in slaves.items():
            counts[f"{name} Python entries"] = (front_end_counter(slave, "python_entries")
                                                - entries[name]) / STEPS
            counts[f"{name} steps in C"] = front_end_counter(slave, "c_steps") / STEPS
    pair.close()
    return out


def run_fmpy_loop():
    """A plain fmpy loop: FMU2Slave setReal / doStep / getReal with Python lists."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    slaves = {}
    for name, values in (("road_profile", ROAD), ("quarter_car", qc.PARAMETER_SETS["report"])):
        path = str(fmu_path(name))
        md = read_model_description(path)
        vrs = {v.name: v.valueReference for v in md.modelVariables}
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=name, instanceName=name)
        s.instantiate()
        s.setupExperiment(startTime=0.0, stopTime=STOP)
        set_start_values((s.setReal, s.setBoolean, s.setString), vrs, values)
        s.enterInitializationMode()
        s.exitInitializationMode()
        slaves[name] = (s, vrs)
    road, rv = slaves["road_profile"]
    car, cv = slaves["quarter_car"]
    road_out = [rv[k] for k in ROAD_OUTPUTS]
    car_out = [cv[k] for k in CAR_OUTPUTS]
    car_in = [cv["y_S"], cv["dy_S"]]
    rows = []
    y = road.getReal(road_out)
    car.setReal(car_in, y[:2])
    for n in range(STEPS):
        t = n * STEP
        road.doStep(t, STEP)
        car.doStep(t, STEP)
        y = road.getReal(road_out)
        car.setReal(car_in, y[:2])
        rows.append([t + STEP, *y, *car.getReal(car_out)])
    for s, _ in slaves.values():
        s.terminate()
        s.freeInstance()
    return np.array(rows)


def run_floor():
    """The same slave classes stepped directly in Python, without FMI."""
    road = RoadProfile(instance_name="road_profile")
    car = QuarterCar(instance_name="quarter_car")
    spec_r, spec_c = road.MODEL.SPEC, car.MODEL.SPEC
    index_r = {v.name: i for i, v in enumerate(spec_r.variables)}
    index_c = {v.name: i for i, v in enumerate(spec_c.variables)}
    for slave, index, values in ((road, index_r, ROAD), (car, index_c, qc.PARAMETER_SETS["report"])):
        slave.setup_experiment(0.0)
        set_start_values((slave.set_real, slave.set_boolean, slave.set_string), index, values)
        slave.enter_initialization_mode()
        slave.exit_initialization_mode()
    road_out = [index_r[k] for k in ROAD_OUTPUTS]
    car_out = [index_c[k] for k in CAR_OUTPUTS]
    car_in = [index_c["y_S"], index_c["dy_S"]]
    out = np.empty((STEPS + 1, len(road_out) + len(car_out) + 1))
    y = road.get_real(road_out)
    car.set_real(car_in, y[:2])
    for n in range(STEPS):
        t = n * STEP
        road.do_step(t, STEP)
        car.do_step(t, STEP)
        y = road.get_real(road_out)
        car.set_real(car_in, y[:2])
        row = out[n + 1]
        row[0] = t + STEP
        row[1:4] = y
        row[4:] = car.get_real(car_out)
    return out


def run_solve_ivp():
    """Monolithic reference: scipy solve_ivp of the same equations, piece by piece of the road."""
    from scipy.integrate import solve_ivp

    p = qc.PARAMETER_SETS["report"]
    grid = np.arange(STEPS + 1) * STEP
    pieces, x = [], [0.0, 0.0]
    for a, b, y_S in ((0.0, 1.0, 0.0), (1.0, 4.0, 0.1), (4.0, STOP, 0.0)):
        points = grid[(grid >= a) & (grid <= b)]
        sol = solve_ivp(lambda t, s: qc.derivatives(list(s), y_S, p), (a, b), x, t_eval=points,
                        method="RK45", rtol=1e-8, atol=1e-11)
        keep = sol.t < b if b < STOP else np.ones_like(sol.t, bool)
        pieces.append((sol.t[keep], sol.y[0][keep]))
        x = sol.y[:, -1]
    return np.concatenate([t for t, _ in pieces]), np.concatenate([y for _, y in pieces])


def run_orchestrate_csv(directory: Path) -> Path:
    """orchestrate, then its result written as CSV (like ecospy's writer)."""
    return run_orchestrate().to_csv(directory / "orchestrate.csv")


def run_ecospy(directory: Path, writer: bool):
    """The Ecos C++ engine in process (ecospy), with or without its CSV writer on every step."""
    from ecospy import EcosSimulation, EcosSimulationStructure

    structure = EcosSimulationStructure()
    structure.add_model("road_profile", str(fmu_path("road_profile")))
    structure.add_model("quarter_car", str(fmu_path("quarter_car")))
    structure.make_real_connection("road_profile::y_S", "quarter_car::y_S")
    structure.make_real_connection("road_profile::dy_S", "quarter_car::dy_S")
    structure.add_parameter_set("initial", {
        **{f"road_profile::{k}": v for k, v in ROAD.items()},
        **{f"quarter_car::{k}": v for k, v in qc.PARAMETER_SETS["report"].items()},
    })
    sim = EcosSimulation(structure=structure, step_size=STEP)
    result = directory / "ecospy.csv"
    if writer:
        sim.add_csv_writer(str(result))
    sim.init(parameter_set="initial")
    began = cpu_seconds()
    sim.step_until(STOP)
    stepping = cpu_seconds() - began
    sim.terminate()
    sim.free()
    return Stepped(result, stepping)


def export_case_ssp(directory: Path) -> Path:
    """The scenario's system as an SSP package (for the peers that read SSP)."""
    from orchestrate.ssp import export_ssp

    case = get_scenario("quarter_car_step").cases()[0]
    return export_ssp(case.system, directory / "quarter_car_step.ssp", 0.0, STOP, STEP)


def run_libcosim(ssp: Path) -> int:
    """libcosim (libcosimpy) from our exported SSP, nothing observed; the time reached [ns]."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=round(STEP * 1e9))
    began = cpu_seconds()
    if not execution.simulate_until(round(STOP * 1e9)):
        raise RuntimeError("libcosim did not reach the stop time")
    return Stepped(execution.status().current_time, cpu_seconds() - began)


def run_fmpy_ssp(ssp: Path):
    """fmpy's own (experimental) SSP master."""
    from fmpy.ssp.simulation import simulate_ssp

    return simulate_ssp(str(ssp), start_time=0.0, stop_time=STOP, step_size=STEP)


MODES = {"C": "get/set served in C by the front end", "pure": "every call through pythonfmu's Python"}


def in_mode(function, mode: str):
    """``function`` run with the FMUs' get/set in C (mode "C") or all in Python ("pure")."""
    def run():
        if mode == "pure":
            os.environ[PURE] = "1"
        try:
            return function()
        finally:
            os.environ.pop(PURE, None)
    return run


def machine() -> str:
    """CPU model, cores and load average, for the report."""
    try:
        lines = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        info = dict(line.split(":", 1) for line in lines.splitlines() if ":" in line)
        cpu = f"{info.get('Model name', '?').strip()}, {info.get('CPU(s)', '?').strip()} CPUs"
    except (OSError, subprocess.CalledProcessError):
        cpu = f"{os.cpu_count()} CPUs"
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    return f"{cpu}; load average {load} (1, 5, 15 min)"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="rounds (the best of each peer is kept)")
    args = parser.parse_args(argv)
    grid = np.arange(STEPS + 1) * STEP
    reference = analytic_y_R(grid)
    machine_before = machine()
    with tempfile.TemporaryDirectory() as tmp:
        directory = Path(tmp)
        ssp = export_case_ssp(directory)
        through_fmi = {
            "orchestrate (jacobi)": run_orchestrate_stepping,
            "orchestrate, Python executor": lambda: run_orchestrate_stepping("python"),
            "orchestrate + its CSV": lambda: run_orchestrate_csv(directory),
            "raw ctypes FMI calls, no master": run_raw_ctypes,
            "floor: the same FMI calls in a C loop": run_c_floor,
            "plain fmpy loop (FMU2Slave)": run_fmpy_loop,
            "fmpy.ssp.simulate_ssp": lambda: run_fmpy_ssp(ssp),
            "ecospy step_until, no writer": lambda: run_ecospy(directory, writer=False),
            "ecospy + its CSV writer": lambda: run_ecospy(directory, writer=True),
            "libcosim (libcosimpy) from our SSP": lambda: run_libcosim(ssp),
        }
        peers = {f"{name} [{mode}]": in_mode(function, mode)
                 for name, function in through_fmi.items() for mode in MODES}
        peers["floor: slave classes, no FMI"] = run_floor
        peers["scipy solve_ivp, monolithic"] = run_solve_ivp
        times = {name: [] for name in peers}
        walls = {name: [] for name in peers}
        stepping: dict[str, list[float]] = {}
        values: dict[str, object] = {}
        failures: dict[str, str] = {}
        for _ in range(args.repeat):  # rounds interleave the peers: load changes hit all alike
            for name, function in peers.items():
                if name in failures:
                    continue
                began, wall = cpu_seconds(), time.perf_counter()
                try:
                    values[name] = function()
                except Exception as error:  # a peer that cannot run here is reported, not fatal
                    failures[name] = f"does not run: {type(error).__name__}: {str(error)[:70]}"
                    continue
                times[name].append(cpu_seconds() - began)
                walls[name].append(time.perf_counter() - wall)
                if isinstance(values[name], Stepped):
                    stepping.setdefault(name, []).append(values[name].seconds)
                    values[name] = values[name].value
    best_time = {name: min(t) if t else math.nan for name, t in times.items()}
    best_wall = {name: min(t) if t else math.nan for name, t in walls.items()}
    t_ivp_grid, y_ivp = values["scipy solve_ivp, monolithic"]
    notes = {"scipy solve_ivp, monolithic":
             f"max error {np.max(np.abs(y_ivp - analytic_y_R(t_ivp_grid))):.1e} m (rtol 1e-8)", **failures}
    for mode in MODES:
        result = values.get(f"orchestrate (jacobi) [{mode}]")
        raw = values.get(f"raw ctypes FMI calls, no master [{mode}]")
        if result is not None:
            notes[f"orchestrate (jacobi) [{mode}]"] = (
                f"max |y_R - analytic| = {np.max(np.abs(result['quarter_car.y_R'] - reference)):.1e} m")
        if result is not None and raw is not None:
            notes[f"raw ctypes FMI calls, no master [{mode}]"] = (
                f"max |y_R - orchestrate's| = "
                f"{np.max(np.abs(raw[1:, 5] - result['quarter_car.y_R'][1:])):.1e} m")
    t_orch = best_time["orchestrate (jacobi) [C]"]
    per = 1e6 / STEPS
    print(f"quarter_car_step: h = {STEP:g} s, {STEPS} steps, all outputs recorded every step; "
          f"best of {args.repeat} interleaved rounds (CPU time: this process and its children, "
          f"all threads)")
    print(f"machine: {machine_before}; after the runs: load {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print("modes: " + "; ".join(f"[{m}] {text}" for m, text in MODES.items()) + "\n")
    print(f"{'run':46s} {'CPU us/step':>11s} {'x orch. [C]':>11s} {'wall us/step':>12s}  note")
    for name, seconds in best_time.items():
        print(f"{name:46s} {seconds * per:11.2f} {seconds / t_orch:11.2f} "
              f"{best_wall[name] * per:12.2f}  {notes.get(name, '')}")
    print("\nC path against the pure-pythonfmu path (CPU per step, same run):")
    goals = {"orchestrate (jacobi)": 0.65, "ecospy step_until, no writer": 0.5,
             "libcosim (libcosimpy) from our SSP": 0.5}
    for name in through_fmi:
        fast, pure = best_time[f"{name} [C]"], best_time[f"{name} [pure]"]
        goal = f"  (goal <= {goals[name]})" if name in goals else ""
        print(f"  {name:44s} {fast / pure:5.2f}{goal}")
    print("\nstepping alone (set-up apart), CPU us/step:")
    best_stepping = {name: min(t) for name, t in stepping.items()}
    for name, seconds in best_stepping.items():
        print(f"  {name:46s} {seconds * per:8.2f}")
    floor = best_stepping["floor: the same FMI calls in a C loop [C]"]
    ecos = best_stepping.get("ecospy step_until, no writer [C]", math.nan)
    cosim = best_stepping.get("libcosim (libcosimpy) from our SSP [C]", math.nan)
    orch = best_stepping["orchestrate (jacobi) [C]"]
    print("\ntargets, [C] path, stepping alone, in this run:")
    print(f"  orchestrate / ecospy step_until      {orch / ecos:5.2f}  (target <= 1.0)")
    print(f"  orchestrate / floor (C loop)         {orch / floor:5.2f}  (target <= 1.5)")
    print(f"  orchestrate / libcosim               {orch / cosim:5.2f}")
    print(f"  orchestrate / its Python executor    "
          f"{orch / best_stepping['orchestrate, Python executor [C]']:5.2f}")
    t_raw = best_time["raw ctypes FMI calls, no master [C]"]
    print("\nPython entries per step in the raw loop, from the front end's counters (same run):")
    for mode in MODES:
        counts: dict[str, float] = {}
        in_mode(lambda: run_raw_ctypes(counts), mode)()
        print(f"  [{mode}] " + ", ".join(f"{name} {value:.3f}" for name, value in counts.items()))
    print("\nwhere a step's time goes, C path (none of the 5 FMI calls a step enters Python: the"
          " road profile and the quarter car step in C):")
    print(f"  the FMI calls from a C loop (the floor)                  {floor * per:6.2f} us")
    print(f"  the same calls from a Python loop (raw ctypes)           {t_raw * per:6.2f} us")
    print(f"  orchestrate's stepping (compiled executor)               {orch * per:6.2f} us")
    return 0


if __name__ == "__main__":
    sys.exit(main())
