"""Benchmark: machine instructions per quarter_car_step step, C path against pure path.

Counts with valgrind's callgrind what one step of orchestrate's quarter_car_step
(Jacobi, every output recorded, h = 1 ms) executes, with the FMUs' front end
serving get/set in C and calling the units' steps directly (``C``) and with
every call through pythonfmu (``pure``, FMU_COURSE_PURE_PYTHONFMU=1).
Instruction counts do not depend on the machine's load, so the ratio is
comparable between runs on a shared machine (time per instruction is not the
same in both paths: read the timed benchmarks too).  Each mode runs twice, for
--short and --long steps, and the difference is divided by the extra steps, so
start-up and imports cancel out; the objects made by the imports are frozen
(``gc.freeze``) so that a full garbage collection of them, whose cost does not depend
on the path, does not fall at random into one run.

Run:  python benchmarks/step_instructions.py [--short 200] [--long 1200]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_steps(steps: int) -> None:
    """quarter_car_step in orchestrate for ``steps`` steps (what valgrind measures)."""
    import gc

    sys.path.insert(0, str(ROOT))
    from tests.helpers.front_end import stepped_quarter_car_step

    gc.collect()
    gc.freeze()  # what the imports made: a full collection would scan it, at random steps
    execution, _, _ = stepped_quarter_car_step(steps)
    execution.close()


def instructions(steps: int, pure: bool, folder: Path) -> int:
    """Instructions valgrind counts for a run of ``steps`` steps."""
    env = dict(os.environ, PYTHONHASHSEED="0")  # the same dictionaries in every run
    env.pop("FMU_COURSE_PURE_PYTHONFMU", None)
    if pure:
        env["FMU_COURSE_PURE_PYTHONFMU"] = "1"
    out = folder / f"callgrind.{steps}.{int(pure)}"
    completed = subprocess.run(
        ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
         sys.executable, __file__, "--child", str(steps)],
        capture_output=True, text=True, env=env)
    found = re.search(r"Collected : (\d+)", completed.stderr)
    if completed.returncode != 0 or not found:
        raise SystemExit(f"valgrind run failed:\n{completed.stderr[-2000:]}")
    return int(found.group(1))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--short", type=int, default=200, help="steps of the shorter run")
    parser.add_argument("--long", type=int, default=1200, help="steps of the longer run")
    parser.add_argument("--child", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child is not None:
        run_steps(args.child)
        return 0
    if shutil.which("valgrind") is None:
        raise SystemExit("valgrind is not installed: apt-get install valgrind")
    if not args.long > args.short > 0:
        raise SystemExit("--long must be larger than --short, both positive")
    per_step = {}
    with tempfile.TemporaryDirectory(prefix="callgrind_") as temp:
        for pure in (False, True):
            counts = [instructions(n, pure, Path(temp)) for n in (args.short, args.long)]
            per_step[pure] = (counts[1] - counts[0]) / (args.long - args.short)
    print(f"quarter_car_step in orchestrate, instructions per step (callgrind, "
          f"{args.long} - {args.short} steps):")
    print(f"  C path (get/set and both steps in C)         {per_step[False]:10.0f}")
    print(f"  pure pythonfmu path                           {per_step[True]:10.0f}")
    print(f"  C / pure                                      {per_step[False] / per_step[True]:10.3f}"
          "  (goal for the time per step: <= 0.65)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
