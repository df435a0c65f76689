"""Benchmark: the instructions of one step of an FMI 3.0 instance against the same model as FMI 2.0.

The system of :mod:`benchmarks.fmi3_step` (the two-mass oscillator built as FMI 3.0
and as FMI 2.0, Jacobi at h = 1 ms), counted by ``valgrind --tool=callgrind``
instead of timed, so that a shared machine's load does not blur the comparison.
Each version runs ``--steps`` and twice as many steps; the difference of their
instruction counts divided by ``--steps`` is the cost of one step (set-up,
imports and loading cancel out).  Prints instructions per step and the
FMI 3 / FMI 2 ratio.

Run:  python benchmarks/fmi3_step_instructions.py [--steps 2000]
(from the repository root; needs valgrind and a C compiler)
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

STEP = 1e-3
VARIABLES = ["mass_1.x", "mass_1.v", "mass_2.x", "mass_2.v", "mass_2.F_out"]


def run(path: Path, steps: int) -> None:
    """Simulate the oscillator on the FMU at ``path`` for ``steps`` communication steps."""
    from orchestrate import simulate
    from tests.conformance.two_mass_oscillator import oscillator_system

    result = simulate(oscillator_system(path), stop_time=steps * STEP, step_size=STEP, progress=False,
                      variables=VARIABLES)
    assert result.status == "completed"


def instructions(path: Path, steps: int, folder: Path) -> int:
    """The instructions callgrind counts in a run of ``steps`` steps on the FMU at ``path``."""
    out = folder / f"callgrind.{path.stem}.{steps}"
    # one BLAS thread: an idle BLAS thread spinning under valgrind would be counted too
    environment = {**os.environ, "PYTHONHASHSEED": "0", "PYTHONPATH": str(ROOT), "OPENBLAS_NUM_THREADS": "1"}
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", sys.executable,
                    __file__, "--run", str(path), "--steps", str(steps)],
                   check=True, env=environment, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return int(re.search(r"^(?:summary|totals): (\d+)", out.read_text(), re.M).group(1))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000, help="steps of the shorter run")
    parser.add_argument("--run", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.run:
        run(args.run, args.steps)
        return 0
    from tests.conformance.cfmu3.build import build_fmu

    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        paths = {version: build_fmu(f"oscillator_mass{version}", folder) for version in (2, 3)}
        jobs = [(version, steps) for version in (2, 3) for steps in (args.steps, 2 * args.steps)]
        with ThreadPoolExecutor(len(jobs)) as pool:
            counts = dict(zip(jobs, pool.map(lambda job: instructions(paths[job[0]], job[1], folder), jobs)))
    per_step = {version: (counts[version, 2 * args.steps] - counts[version, args.steps]) / args.steps
                for version in (2, 3)}
    for version in (2, 3):
        print(f"FMI {version}.0: {per_step[version]:9.0f} instructions per step (two instances)")
    print(f"FMI 3 / FMI 2: {per_step[3] / per_step[2]:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
