"""Benchmark: the cost of feeding an input from a table instead of from a generator FMU.

quarter_car (report set) on a 0.1 m step road on [1, 4) s, h = 1 ms, 8 s, driven
three ways in one process: by the road_profile FMU through a connection; by the
same road as a table (``simulate(..., inputs=table)``); by the same table in
``fmpy.simulate_fmu(input=...)``.  CPU time, best of --repeat (see
quarter_car_step.py), so the ratios hold on a busy machine.

Run:  python benchmarks/file_inputs_cost.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from quarter_car_step import ROAD, STEP, STEPS, STOP, best  # noqa: E402

from fmus import fmu_path  # noqa: E402
from orchestrate import System, simulate  # noqa: E402

#: the step road of ROAD as rows (a time written twice is a step)
TABLE = np.array([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 0.1, 0.0), (4.0, 0.1, 0.0), (4.0, 0.0, 0.0),
                  (STOP, 0.0, 0.0)], dtype=[("time", float), ("y_S", float), ("dy_S", float)])


def car() -> System:
    return System().add("quarter_car", fmu_path("quarter_car"), parameter_set="report")


def run_generator():
    system = car().add("road_profile", fmu_path("road_profile"), ROAD)
    system.connect("road_profile.y_S", "quarter_car.y_S").connect("road_profile.dy_S", "quarter_car.dy_S")
    return simulate(system, stop_time=STOP, step_size=STEP, progress=False, variables=["quarter_car.y_R"])


def run_table():
    return simulate(car(), stop_time=STOP, step_size=STEP, progress=False, variables=["quarter_car.y_R"], inputs=TABLE)


def run_fmpy():
    import fmpy
    from orchestrate.fmu import FMUFile

    return fmpy.simulate_fmu(str(fmu_path("quarter_car")), stop_time=STOP, step_size=STEP,
                             output_interval=STEP, input=TABLE, output=["y_R"],
                             start_values=FMUFile.open(fmu_path("quarter_car")).parameter_set("report"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    rows = [(name, *best(run, args.repeat)) for name, run in
            (("road_profile FMU -> quarter_car", run_generator),
             ("table -> quarter_car (orchestrate inputs=)", run_table),
             ("table -> quarter_car (fmpy.simulate_fmu input=)", run_fmpy))]
    reference = rows[0][1]
    print(f"quarter_car, {STEPS} steps of {STEP:g} s; CPU time per step, best of {args.repeat}")
    for name, seconds, _ in rows:
        print(f"  {name:48s} {1e6 * seconds / STEPS:8.1f} us/step  ratio {seconds / reference:5.2f}")
    generator, table, theirs = (row[2] for row in rows)
    print(f"max |y_R| difference, table vs generator: "
          f"{np.max(np.abs(table['quarter_car.y_R'] - generator['quarter_car.y_R'])):.1e} m; "
          f"orchestrate vs fmpy on the table: {np.max(np.abs(table['quarter_car.y_R'] - theirs['y_R'])):.1e} m")


if __name__ == "__main__":
    main()
