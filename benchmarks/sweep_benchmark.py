"""Sweep throughput: serial, on 2 local Dask workers, and against a plain FMU loop.

    python benchmarks/sweep_benchmark.py [--runs 24] [--stop-time 2.0] [--workers 2]

Workload: the suspension-design case (ISO 8608 road -> two-mass quarter car,
1 ms steps) over a grid of c_A, reduced to RMS body acceleration and RMS tyre load.
Prints runs per second serially and with the workers, the speed-up, and the
overhead per run of the sweep machinery (the run's start values checked on the
base system's check, Execution set-up, metrics, row) against the same runs written as a plain fmpy loop with reused
instances.  Not a test: the numbers depend on the machine.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def plain_loop(c_values, stop_time, step):
    """The same runs as a hand-written fmpy loop: instantiate once, fmi2Reset between runs."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    from fmus import fmu_path
    from fmus.runtime.quarter_car import PARAMETER_SETS

    units = {}
    for name in ("road_profile", "quarter_car"):
        path = str(fmu_path(name))
        md = read_model_description(path)
        slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                          modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        slave.instantiate()
        units[name] = (slave, {v.name: v.valueReference for v in md.modelVariables})
    road, rv = units["road_profile"]
    car, cv = units["quarter_car"]
    car_set = PARAMETER_SETS["passenger_car"]
    n = int(round(stop_time / step))
    out_vr = [cv["a_A"], cv["F_tyre"]]
    in_vr = [cv["y_S"], cv["dy_S"]]
    road_vr = [rv["y_S"], rv["dy_S"]]
    results = []
    began = time.perf_counter()
    for c_A in c_values:
        for slave in (road, car):
            slave.setupExperiment(startTime=0.0, stopTime=stop_time)
        road.setString([rv["kind"]], ["iso8608"])
        road.setReal([rv["speed"]], [20.0])
        car.setReal([cv[k] for k in ("m_A", "m_R", "c_R", "d", "c_A")],
                    [car_set["m_A"], car_set["m_R"], car_set["c_R"], car_set["d"], c_A])
        car.setBoolean([cv["fixed_body"]], [False])
        for slave in (road, car):
            slave.enterInitializationMode()
        car.setReal(in_vr, road.getReal(road_vr))
        for slave in (road, car):
            slave.exitInitializationMode()
        car.setReal(in_vr, road.getReal(road_vr))
        samples = np.empty((n + 1, 2))
        samples[0] = car.getReal(out_vr)
        for k in range(n):
            t = k * step
            road.doStep(t, step)
            car.doStep(t, step)
            car.setReal(in_vr, road.getReal(road_vr))
            samples[k + 1] = car.getReal(out_vr)
        times = np.arange(n + 1) * step
        results.append(np.sqrt(np.trapezoid(samples ** 2, times, axis=0) / times[-1]))
        for slave in (road, car):
            slave.terminate()
            slave.reset()
    elapsed = time.perf_counter() - began
    for slave in (road, car):
        slave.freeInstance()
    return elapsed, results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=24)
    parser.add_argument("--stop-time", type=float, default=2.0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=3,
                        help="rounds of serial and parallel sweeps; the best of each is reported "
                             "(other processes on the machine only ever slow a round down)")
    args = parser.parse_args()

    from distributed import Client

    from orchestrate.sweep import Sweep, run_sweep
    from orchestrate.sweep.cluster import local_cluster
    from orchestrate.course.studies.suspension_design import suspension_design_case

    base = suspension_design_case(stop_time=args.stop_time)
    sweep = Sweep(base, [f"quarter_car.c_A=8000:40000:{args.runs}"],
                  ["rms:quarter_car.a_A", "rms:quarter_car.F_tyre"])
    c_values = [r.parameters["quarter_car.c_A"] for r in sweep.runs]
    steps = int(round(args.stop_time / base.experiment.step_size))
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores "
          "(other processes on the machine lower the speed-up)")
    print(f"workload: {args.runs} runs of road_profile(iso8608) -> quarter_car, "
          f"{steps} steps of {base.experiment.step_size * 1e3:g} ms each")

    run_sweep(Sweep(base, ["quarter_car.c_A=8000:40000:2"], sweep.metrics), scheduler="serial",
              progress=False)  # warm-up: extraction, first instantiation
    plain, plain_results = min((plain_loop(c_values, args.stop_time, base.experiment.step_size)
                                for _ in range(args.repeat)), key=lambda x: x[0])

    began = time.perf_counter()
    cluster = local_cluster(args.workers)
    client = Client(cluster, set_as_default=False)
    startup = time.perf_counter() - began
    serial_rounds, parallel_rounds = [], []
    try:
        run_sweep(Sweep(base, ["quarter_car.c_A=8000:40000:4"], sweep.metrics), scheduler=client,
                  progress=False)  # warm the workers (import, extraction, instances)
        for _ in range(args.repeat):
            serial_rounds.append(run_sweep(sweep, scheduler="serial", progress=False))
            parallel_rounds.append(run_sweep(sweep, scheduler=client, progress=False))
    finally:
        client.close()
        cluster.close()
    serial = min(serial_rounds, key=lambda o: o.wall_time_s)
    parallel = min(parallel_rounds, key=lambda o: o.wall_time_s)
    check = np.array(serial.table[["rms:quarter_car.a_A", "rms:quarter_car.F_tyre"]])
    assert np.allclose(check, np.array(plain_results), rtol=1e-9), "plain loop and sweep disagree"
    assert parallel.table.equals(serial.table)
    print("rounds (s): serial " + " ".join(f"{o.wall_time_s:.2f}" for o in serial_rounds)
          + " | parallel " + " ".join(f"{o.wall_time_s:.2f}" for o in parallel_rounds))
    busy = sum(parallel.run_wall_times)
    print(f"parallel: mean run time in a worker {busy / len(parallel.run_wall_times) * 1e3:.1f} ms "
          f"(serial {sum(serial.run_wall_times) / len(serial.run_wall_times) * 1e3:.1f} ms); "
          f"worker busy time / wall time = {busy / parallel.wall_time_s:.2f} of {args.workers}")

    n = args.runs
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    per_plain, per_serial = plain / n, serial.wall_time_s / n
    print(f"plain fmpy loop           : {n / plain:7.2f} runs/s  ({per_plain * 1e3:7.1f} ms/run)")
    print(f"sweep, serial             : {n / serial.wall_time_s:7.2f} runs/s  ({per_serial * 1e3:7.1f} ms/run)")
    print(f"sweep, {args.workers} local workers    : {n / parallel.wall_time_s:7.2f} runs/s  "
          f"({parallel.wall_time_s / n * 1e3:7.1f} ms/run; cluster start-up {startup:.1f} s not included)")
    print(f"speed-up {args.workers} workers / serial : {serial.wall_time_s / parallel.wall_time_s:5.2f}x")
    print(f"sweep overhead per run    : {(per_serial - per_plain) * 1e3:+7.1f} ms "
          f"({per_serial / per_plain:4.2f}x the plain loop; negative: the master's prepared "
          "raw FMI calls beat fmpy's wrappers)")


if __name__ == "__main__":
    main()
