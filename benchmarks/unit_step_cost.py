#!/usr/bin/env python3
"""Per-step cost of each unit through fmpy: a plain FMU2Slave loop of doStep + getReal(outputs).

Usage: python benchmarks/unit_step_cost.py [--steps N] [--repeat R] [--baseline REV]

For each unit the FMU in fmus/ (built first if out of date) is instantiated with
its defaults and stepped with its DefaultExperiment step size; one step is
``doStep`` followed by one ``getReal`` of all Real outputs.  Printed: the best of
R runs in CPU microseconds per step (process time: a busy machine skews it less
than wall time), and separately the cost of the bare doStep,
with get/set served in C by the front end (``C``) and with every call through
pythonfmu's Python (``pure``, FMU_COURSE_PURE_PYTHONFMU=1).  ``--baseline REV``
also builds the units from the runtime sources of git revision REV and measures
them in the same run, with the ratio of today's C path to them.
This is a measurement, not a test: the numbers depend on the machine.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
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
        start = time.process_time()
        for k in range(steps):
            do_step(k * h, h)
            if with_outputs:
                get_real(outputs)
        elapsed = time.process_time() - start
        slave.terminate()
        slave.fmi2FreeInstance(slave.component)  # keep the library loaded for the next run
        best = min(best, elapsed / steps * 1e6)
    return best


def baseline_runtime(revision: str, folder: Path) -> Path:
    """The units' runtime sources of git ``revision``, written into ``folder``/runtime.

    Modules this revision lacks that today's build needs (the entry point's helpers)
    are taken from today's sources.
    """
    runtime = folder / "runtime"
    runtime.mkdir(parents=True)
    listing = subprocess.run(["git", "-C", str(ROOT), "ls-tree", "--name-only", revision,
                              "fmus/runtime/"], capture_output=True, text=True, check=True).stdout
    for path in listing.split():
        if path.endswith(".py"):
            source = subprocess.run(["git", "-C", str(ROOT), "show", f"{revision}:{path}"],
                                    capture_output=True, text=True, check=True).stdout
            (runtime / Path(path).name).write_text(source, encoding="utf-8")
    for helper in ("pythonfmu_refs.py",):
        if not (runtime / helper).exists():
            shutil.copy(ROOT / "fmus" / "runtime" / helper, runtime / helper)
    return runtime


def measure_mode(name: str, fmu: Path, steps: int, repeat: int, pure: bool) -> tuple[float, float]:
    """(doStep + getReal, doStep only) [us/step] with the front end's C path or the pure path."""
    if pure:
        os.environ["FMU_COURSE_PURE_PYTHONFMU"] = "1"
    try:
        return (measure(name, fmu, steps, repeat, with_outputs=True),
                measure(name, fmu, steps, repeat, with_outputs=False))
    finally:
        os.environ.pop("FMU_COURSE_PURE_PYTHONFMU", None)


def main(argv: list[str] | None = None) -> int:
    sys.path.insert(0, str(ROOT))
    from fmus import UNITS
    from fmus.build import build_unit

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000, help="steps per run (default 2000)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per unit; best is kept")
    parser.add_argument("--baseline", metavar="REV", help="also measure the units of git revision REV")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="unit_cost_") as temp:
        builds = {"today": {name: build_unit(name).path for name in UNITS}}
        if args.baseline:
            runtime = baseline_runtime(args.baseline, Path(temp))
            builds[args.baseline] = {name: build_unit(name, Path(temp) / "out", runtime_dir=runtime).path
                                     for name in UNITS}
        load = " ".join(f"{x:.2f}" for x in os.getloadavg())
        print(f"us/step, best of {args.repeat} x {args.steps} steps; load average {load} "
              f"on {os.cpu_count()} CPUs")
        print(f"{'unit':<15} {'build':<10} {'mode':<5} {'h':>8} {'doStep+getReal':>15} "
              f"{'doStep only':>12} {'x baseline':>11}")
        from fmpy import read_model_description
        for name in UNITS:
            h = float(read_model_description(str(builds["today"][name])).defaultExperiment.stepSize)
            rows = {}
            for label, fmus in builds.items():
                for mode in ("C", "pure"):
                    rows[label, mode] = measure_mode(name, fmus[name], args.steps, args.repeat,
                                                     pure=mode == "pure")
            for (label, mode), (full, bare) in rows.items():
                ratio = ""
                if args.baseline:
                    ratio = f"{full / rows[args.baseline, 'pure'][0]:11.2f}"
                print(f"{name:<15} {label:<10} {mode:<5} {h:>8g} {full:>15.1f} {bare:>12.1f} {ratio}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
