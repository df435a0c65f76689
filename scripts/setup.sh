#!/usr/bin/env bash
# Install the project with its test tools into the active Python environment
# and build the FMUs.  Used by the README's first command and by CI.
set -euo pipefail
cd "$(dirname "$0")/.."
python -m pip install -q -e ".[test]"
# ecospy installs its command line into a Windows-style Scripts/ folder without
# the executable bit; make it runnable.
python - <<'PY'
import os, stat, pathlib, ecospy
binaries = pathlib.Path(ecospy.__file__).parent / "binaries"
for name in ("ecos", "proxyfmu"):
    path = binaries / name
    if path.exists():
        path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
PY
python build_fmus.py
