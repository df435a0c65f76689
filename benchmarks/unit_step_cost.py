#!/usr/bin/env python3
"""Per-step cost of each unit through fmpy: a plain FMU2Slave loop of doStep + getReal(outputs).

Usage: python benchmarks/unit_step_cost.py [--steps N] [--repeat R]

For each unit the FMU in fmus/ (built first if out of date) is instantiated with
its defaults and stepped with its DefaultExperiment step size; one step is
``doStep`` followed by one ``getReal`` of all Real outputs.  Printed: the best of
R runs in microseconds per step, and separately the cost of the bare doStep.
This is a measurement, not a test: the numbers depend on the machine.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def measure(name: str, fmu: Path, steps: int, repeat: int, with_outputs: bool) -> float:
    """Best time per step [us] of ``steps`` steps, over ``repeat`` fresh runs."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu))
    h = float(md.defaultExperiment.stepSize)
    outputs = [v.valueReference for v in md.modelVariables
               if v.causality == "output" and v.type == "Real"]
    folder = extract(str(fmu), tempfile.mkdtemp(prefix=f"bench_{name}_"))
    best = float("inf")
    for run in range(repeat):
        slave = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                          modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName=f"{name}_{run}")
        slave.instantiate()
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        do_step, get_real = slave.doStep, slave.getReal
        start = time.perf_counter()
        for k in range(steps):
            do_step(k * h, h)
            if with_outputs:
                get_real(outputs)
        elapsed = time.perf_counter() - start
        slave.terminate()
        slave.fmi2FreeInstance(slave.component)  # keep the library loaded for the next run
        best = min(best, elapsed / steps * 1e6)
    return best


def main(argv: list[str] | None = None) -> int:
    sys.path.insert(0, str(ROOT))
    from fmus import UNITS
    from fmus.build import build_unit

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000, help="steps per run (default 2000)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per unit; best is kept")
    args = parser.parse_args(argv)
    print(f"{'unit':<15} {'h':>8} {'doStep+getReal':>15} {'doStep only':>12}   (us/step, "
          f"best of {args.repeat} x {args.steps} steps)")
    for name in UNITS:
        fmu = build_unit(name).path
        from fmpy import read_model_description
        h = float(read_model_description(str(fmu)).defaultExperiment.stepSize)
        full = measure(name, fmu, args.steps, args.repeat, with_outputs=True)
        bare = measure(name, fmu, args.steps, args.repeat, with_outputs=False)
        print(f"{name:<15} {h:>8g} {full:>15.1f} {bare:>12.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
