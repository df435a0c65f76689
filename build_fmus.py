#!/usr/bin/env python3
"""Build the project's FMUs into fmus/<name>.fmu (FMI 2.0) and fmus/fmi3/<name>.fmu (FMI 3.0).

Usage: python build_fmus.py [UNIT ...] [--force] [--out DIR]

Without a unit name every unit is built.  A unit whose sources are unchanged
since its FMU was built is left as it is (use --force to rebuild).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from fmus import FMU_DIR, UNITS
    from fmus.build import BuildError, build_unit

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("units", nargs="*", metavar="UNIT",
                        help=f"units to build (default: all of {', '.join(UNITS)})")
    parser.add_argument("--force", action="store_true", help="rebuild even if up to date")
    parser.add_argument("--out", type=Path, default=FMU_DIR, help="output folder (default: fmus/)")
    args = parser.parse_args(argv)
    unknown = [u for u in args.units if u not in UNITS]
    if unknown:
        parser.error(f"unknown unit(s) {', '.join(unknown)}: choose from {', '.join(UNITS)}")
    from fmus import frontend

    if sys.platform.startswith("linux") and not frontend.available():
        print("build_fmus: note: no C compiler (cc or gcc): the FMUs keep pythonfmu's own Linux "
              "binary, without the front end of fmus/frontend, and there are no FMI 3.0 builds "
              "(see README)", file=sys.stderr)
    failed = False
    for name in args.units or UNITS:
        start = time.perf_counter()
        try:
            result = build_unit(name, args.out, force=args.force)
        except BuildError as error:
            print(f"build_fmus: {name}: FAILED: {error}", file=sys.stderr)
            failed = True
            continue
        state = "built" if result.rebuilt else "up to date"
        print(f"{result.path}: {state} ({time.perf_counter() - start:.2f} s)")
        if result.path3 is not None:
            print(f"{result.path3}: {state} (FMI 3.0)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
