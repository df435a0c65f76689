"""Benchmark: the steps of one communication point on several threads.

16 instances of the ``busy`` C test FMU (about 20 us of arithmetic a step, in a chain: each
follows the one before), h = 1 ms, every output recorded, stepped by the compiled executor
with ``threads=1`` and ``threads=N``.  Wall time of the stepping (threads only help the wall
clock; the set-up apart), best of
--repeat interleaved rounds; prints the throughput of each, the speed-up, the machine and
its load (a busy machine leaves fewer cores to the threads).

Run:  python benchmarks/threads_step.py [--threads 2] [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.quarter_car_step import machine  # noqa: E402
from orchestrate import System, simulate  # noqa: E402
from orchestrate.observers import Observer  # noqa: E402
from tests.conformance.cfmu.build import build_c_fmu  # noqa: E402

INSTANCES = 16
STEP = 1e-3
STOP = 0.5


class WallClock(Observer):
    """The wall time from the end of the initialization to the end of the run [s]: stepping alone."""

    def simulation_initialized(self, ports, start, stop, step_size) -> None:
        self.began = time.perf_counter()

    def simulation_finished(self, t) -> None:
        self.seconds = time.perf_counter() - self.began


def busy_chain(fmu: Path) -> System:
    system = System()
    for k in range(INSTANCES):
        system.add(f"unit_{k}", fmu, parameters={} if k else {"u": 1.0})
    for k in range(1, INSTANCES):
        system.connect(f"unit_{k - 1}.y", f"unit_{k}.u")
    return system


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--threads", type=int, default=2, help="threads of the parallel runs")
    parser.add_argument("--repeat", type=int, default=5, help="rounds (the best of each is kept)")
    args = parser.parse_args(argv)
    before = machine()
    steps = round(STOP / STEP)
    with tempfile.TemporaryDirectory() as tmp:
        system = busy_chain(build_c_fmu("busy", tmp))
        best: dict[int, float] = {}
        results = {}
        for _ in range(args.repeat):
            for threads in (1, args.threads):
                clock = WallClock()
                results[threads] = simulate(system, stop_time=STOP, step_size=STEP, progress=False,
                                            threads=threads, observers=[clock])
                best[threads] = min(best.get(threads, float("inf")), clock.seconds)
    same = results[1].values.tobytes() == results[args.threads].values.tobytes()
    print(f"{INSTANCES} busy C FMUs (about 20 us a step each), {steps} steps of {STEP:g} s, wall time, "
          f"best of {args.repeat} interleaved rounds")
    print(f"machine: {before}; after: load {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    for threads, seconds in best.items():
        print(f"  threads={threads}: {seconds:.3f} s, {steps / seconds:8.1f} communication points/s")
    print(f"speed-up {best[1] / best[args.threads]:.2f}x (target >= 1.7 with 2 threads on 2 cores); "
          f"results {'the same bit for bit' if same else 'DIFFER'}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
