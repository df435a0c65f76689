#!/usr/bin/env python3
"""Per-step cost of each unit's FMI 3.0 build against its FMI 2.0 build, through fmpy.

Usage: python benchmarks/fmi3_unit_step.py [--steps N] [--repeat R] [--instructions | --c]

For each unit both builds in fmus/ (built first if out of date) are instantiated with their
defaults and stepped with the DefaultExperiment step size; one step is the step call and one
get of all Float64 (Real) outputs.  Two loops per build, in the same process, interleaved:

``calls``
    the FMU's functions called with prepared arguments, pointers passed as addresses
    (``fmi2DoStep`` + ``fmi2GetReal`` against ``fmi3DoStep`` with its four out-arguments +
    ``fmi3GetFloat64``), as orchestrate calls them: what the FMU costs;
``methods``
    fmpy's methods (``FMU2Slave.doStep`` + ``getReal`` against ``FMU3Slave.doStep`` +
    ``getFloat64``): fmpy makes four ctypes objects for every ``fmi3DoStep`` and ctypes
    converts each of its pointer arguments through ``from_param``, which the FMI 2 call has not.

Printed: the best of R runs in CPU microseconds per step, the FMI 3 / FMI 2 ratio (target at
most 1.1) and the front end's count of calls that entered Python per step of each build.
``--instructions`` counts the instructions of a ``calls`` step with valgrind's callgrind
instead (a loaded machine does not blur them); ``--c`` calls both builds from a C program
(``benchmarks/unit_step_c.c``) in one process, without a Python host's argument conversion.  This is a measurement, not a test: the
numbers depend on the machine.
"""

from __future__ import annotations

import argparse
import ctypes
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _instance(fmu: Path, version: int, name: str):
    """(slave, Real/Float64 output references, step size, FMI 2 component) of a fresh instance."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave

    md = read_model_description(str(fmu))
    folder = extract(str(fmu), tempfile.mkdtemp(prefix=f"bench3_{name}_"))
    kind = FMU2Slave if version == 2 else FMU3Slave
    slave = kind(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier,
                 instanceName=name)
    slave.instantiate()
    if version == 2:
        slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    outputs = [v.valueReference for v in md.modelVariables
               if v.causality == "output" and v.type in ("Real", "Float64")]
    component = slave.component
    if version == 3:
        inner = slave.dll.fmu_course_fmi2_component
        inner.restype, inner.argtypes = ctypes.c_void_p, [ctypes.c_void_p]
        component = inner(slave.component)
    return slave, outputs, float(md.defaultExperiment.stepSize), component


def _python_entries(slave, component) -> int:
    counter = slave.dll.fmu_course_python_entries
    counter.restype, counter.argtypes = ctypes.c_ulong, [ctypes.c_void_p]
    return counter(component)


def _loop(slave, version: int, outputs: list[int], h: float, steps: int, methods: bool) -> float:
    """CPU seconds of ``steps`` steps with an output get each."""
    from fmpy.fmi3 import fmi3Boolean, fmi3Float64

    if methods:
        step = slave.doStep
        get = slave.getReal if version == 2 else slave.getFloat64
        start = time.process_time()
        for k in range(steps):
            step(k * h, h)
            get(outputs)
        return time.process_time() - start
    n = len(outputs)
    refs = (ctypes.c_uint32 * n)(*outputs)
    values = (ctypes.c_double * n)()
    component = slave.component
    pointer, address = ctypes.c_void_p, ctypes.addressof
    refs_at, values_at = address(refs), address(values)
    if version == 2:
        do_step = _raw(slave, "fmi2DoStep", pointer, ctypes.c_double, ctypes.c_double, ctypes.c_int)
        get = _raw(slave, "fmi2GetReal", pointer, pointer, ctypes.c_size_t, pointer)
        start = time.process_time()
        for k in range(steps):
            do_step(component, k * h, h, 1)
            get(component, refs_at, n, values_at)
        return time.process_time() - start
    do_step = _raw(slave, "fmi3DoStep", pointer, ctypes.c_double, ctypes.c_double, ctypes.c_bool,
                   pointer, pointer, pointer, pointer)
    get = _raw(slave, "fmi3GetFloat64", pointer, pointer, ctypes.c_size_t, pointer, ctypes.c_size_t)
    out = [address(x) for x in (fmi3Boolean(), fmi3Boolean(), fmi3Boolean(), fmi3Float64())]
    start = time.process_time()
    for k in range(steps):
        do_step(component, k * h, h, True, *out)
        get(component, refs_at, n, values_at, n)
    return time.process_time() - start


def _raw(slave, name: str, *argtypes):
    """The FMU's function ``name`` with plain argument types (pointers as addresses), so that the
    host's argument conversion is the same for both versions (as orchestrate's own step does)."""
    address = ctypes.cast(getattr(slave.dll, name), ctypes.c_void_p).value
    return ctypes.CFUNCTYPE(ctypes.c_int, *argtypes)(address)


def measure(name: str, fmus: dict[int, Path], steps: int, repeat: int, methods: bool
            ) -> tuple[dict[int, float], dict[int, float]]:
    """Best microseconds per step and Python entries per step of each FMI version, rounds interleaved."""
    best = {2: float("inf"), 3: float("inf")}
    entries = {}
    for run in range(repeat):
        for version, fmu in fmus.items():
            slave, outputs, h, component = _instance(fmu, version, f"{name}_{version}_{run}")
            before = _python_entries(slave, component)
            elapsed = _loop(slave, version, outputs, h, steps, methods)
            entries[version] = (_python_entries(slave, component) - before) / steps
            best[version] = min(best[version], elapsed / steps * 1e6)
            slave.terminate()
            slave.freeInstance()
    return best, entries


def run_loop(name: str, version: int, steps: int) -> None:
    """One ``calls`` loop of ``steps`` steps (what ``--instructions`` counts under valgrind)."""
    from fmus import fmu_path

    slave, outputs, h, _ = _instance(fmu_path(name, version), version, name)
    _loop(slave, version, outputs, h, steps, methods=False)


def instructions_per_step(name: str, version: int, steps: int) -> float:
    """Instructions of one ``calls`` step, counted by callgrind: runs of ``steps`` and 2 ``steps``
    steps, their difference divided by ``steps`` (start-up and loading cancel out)."""
    import re
    import subprocess

    counts = []
    with tempfile.TemporaryDirectory(prefix="bench3_valgrind_") as folder:
        for n in (steps, 2 * steps):
            out = Path(folder) / f"callgrind.{n}"
            completed = subprocess.run(
                ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", sys.executable, __file__,
                 "--child", name, str(version), str(n)], capture_output=True, text=True, cwd=ROOT)
            found = re.search(r"Collected : (\d+)", completed.stderr)
            if completed.returncode != 0 or not found:
                raise SystemExit(f"valgrind run failed:\n{completed.stderr[-2000:]}")
            counts.append(int(found.group(1)))
    return (counts[1] - counts[0]) / steps


def c_cost(name: str, steps: int, repeat: int, binary: Path) -> str:
    """``unit_step_c``'s line for unit ``name``: ns per step of FMI 2, of FMI 3, and their ratio."""
    import subprocess

    from fmpy import extract, read_model_description

    from fmus import fmu_path

    folders = {v: Path(extract(str(fmu_path(name, v)), tempfile.mkdtemp(prefix=f"bench3c_{name}_")))
               for v in (2, 3)}
    md = read_model_description(str(fmu_path(name, 3)))
    outputs = [str(v.valueReference) for v in md.modelVariables if v.causality == "output" and v.type == "Float64"]
    command = [str(binary), str(folders[2] / "binaries" / "linux64" / f"{name}.so"), str(folders[2] / "resources"),
               str(folders[3] / "binaries" / "x86_64-linux" / f"{name}.so"), str(folders[3] / "resources") + "/",
               md.guid, md.defaultExperiment.stepSize, str(steps), str(repeat), *outputs]
    return subprocess.run(command, capture_output=True, text=True, check=True, timeout=600).stdout.strip()


def main(argv: list[str] | None = None) -> int:
    sys.path.insert(0, str(ROOT))
    from fmus import UNITS, fmu_path
    from fmus.build import build_unit

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000, help="steps per run (default 2000)")
    parser.add_argument("--repeat", type=int, default=5, help="runs per build and loop; best is kept")
    parser.add_argument("--instructions", action="store_true",
                        help="count instructions per step of the calls loop with valgrind instead of timing")
    parser.add_argument("--c", action="store_true",
                        help="call both builds from C (benchmarks/unit_step_c.c) instead of from Python")
    parser.add_argument("--child", nargs=3, metavar=("UNIT", "VERSION", "STEPS"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        run_loop(args.child[0], int(args.child[1]), int(args.child[2]))
        return 0
    for name in UNITS:
        build_unit(name)
    if args.c:
        import subprocess

        from fmus import frontend

        with tempfile.TemporaryDirectory(prefix="bench3c_") as folder:
            binary = Path(folder) / "unit_step_c"
            subprocess.run([frontend.compiler(), "-O2", f"-I{frontend.fmi_headers()}",
                            str(ROOT / "benchmarks" / "unit_step_c.c"), "-o", str(binary), "-ldl"], check=True)
            print(f"ns/step called from C, best of {args.repeat} x {args.steps} steps; load average "
                  f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}")
            print(f"{'unit':<15} {'FMI 2':>9} {'FMI 3':>9} {'3 / 2':>6}")
            for name in UNITS:
                two, three, ratio = c_cost(name, args.steps, args.repeat, binary).split()
                print(f"{name:<15} {two:>9} {three:>9} {ratio:>6}")
        return 0
    if args.instructions:
        print(f"instructions/step of the calls loop (callgrind, {args.steps} and {2 * args.steps} steps)")
        print(f"{'unit':<15} {'FMI 2':>10} {'FMI 3':>10} {'3 / 2':>6}")
        for name in UNITS:
            counts = {v: instructions_per_step(name, v, args.steps) for v in (2, 3)}
            print(f"{name:<15} {counts[2]:10.0f} {counts[3]:10.0f} {counts[3] / counts[2]:6.3f}")
        return 0
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"us/step, best of {args.repeat} x {args.steps} steps; load average {load} on {os.cpu_count()} CPUs")
    print(f"{'unit':<15} {'loop':<8} {'FMI 2':>8} {'FMI 3':>8} {'3 / 2':>6}  Python entries/step (2, 3)")
    for name in UNITS:
        fmus = {2: fmu_path(name, 2), 3: fmu_path(name, 3)}
        for methods in (False, True):
            best, entries = measure(name, fmus, args.steps, args.repeat, methods)
            print(f"{name:<15} {'methods' if methods else 'calls':<8} {best[2]:8.2f} {best[3]:8.2f} "
                  f"{best[3] / best[2]:6.3f}  {entries[2]:.2f}, {entries[3]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
