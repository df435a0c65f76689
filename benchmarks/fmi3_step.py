"""Benchmark: the per-step cost of an FMI 3.0 instance against the same model as FMI 2.0.

The two-mass oscillator of the conformance suite, built from one C source as
FMI 3.0 (``oscillator_mass3``) and FMI 2.0 (``oscillator_mass2``), coupled by
Jacobi at h = 1 ms over 20 s (20 000 steps of two instances, five outputs
recorded at every step).  Each system is timed in CPU time, best of
``--repeat`` interleaved rounds; prints microseconds per step and the FMI 3 / FMI 2
ratio (the target is at most 1.1).

Run:  python benchmarks/fmi3_step.py [--repeat 5]   (from the repository root; needs a C compiler)
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from orchestrate import simulate  # noqa: E402
from tests.conformance.cfmu3.build import build_fmu  # noqa: E402
from tests.conformance.two_mass_oscillator import oscillator_system  # noqa: E402

STOP, STEP = 20.0, 1e-3
VARIABLES = ["mass_1.x", "mass_1.v", "mass_2.x", "mass_2.v", "mass_2.F_out"]


def seconds_per_step(path: Path) -> float:
    """CPU seconds of one run of the oscillator on the FMU at ``path``, per communication step."""
    began = time.process_time()
    result = simulate(oscillator_system(path), stop_time=STOP, step_size=STEP, progress=False,
                      variables=VARIABLES)
    spent = time.process_time() - began
    assert result.status == "completed"
    return spent / (STOP / STEP)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="rounds (the best of each is kept)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        paths = {version: build_fmu(f"oscillator_mass{version}", Path(folder)) for version in (2, 3)}
        best = {2: float("inf"), 3: float("inf")}
        for _ in range(args.repeat):
            for version, path in paths.items():
                best[version] = min(best[version], seconds_per_step(path))
    for version in (2, 3):
        print(f"FMI {version}.0: {best[version] * 1e6:7.2f} us per step (two instances)")
    print(f"FMI 3 / FMI 2: {best[3] / best[2]:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
