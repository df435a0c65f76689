#!/usr/bin/env bash
# Install the project with its test tools into the active Python environment
# and build the FMUs.  Used by the README's first command and by CI.
set -euo pipefail
cd "$(dirname "$0")/.."

# System packages: the Ecos engine (ecospy, used by the tests as a non-Python
# FMI host) needs Intel TBB; libcosim (libcosimpy) needs libatomic; compiling a
# source-code FMU (System.add(..., compile=True), tested) needs CMake.  The
# notebooks' browser test drives Debian's chromium through its chromedriver;
# the explorer window's benchmark runs under Xvfb.
missing=""
ldconfig -p | grep -q 'libtbb\.so\.12' || missing="$missing libtbb12"
ldconfig -p | grep -q 'libatomic\.so\.1' || missing="$missing libatomic1"
command -v cmake >/dev/null || missing="$missing cmake"
[ -x /usr/bin/chromium ] || missing="$missing chromium"
[ -x /usr/bin/chromedriver ] || missing="$missing chromium-driver"
command -v Xvfb >/dev/null || missing="$missing xvfb"
if [ -n "$missing" ]; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing >/dev/null
  else
    sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing >/dev/null
  fi
fi

python -m pip install -q --upgrade pip
python -m pip install -q -e ".[all,test,bench]"
# ecospy ships its command-line tools without the executable bit: set it.
python - <<'PY'
import pathlib, stat, ecospy
binaries = pathlib.Path(ecospy.__file__).parent / "binaries"
for name in ("ecos", "proxyfmu"):
    path = binaries / name
    if path.exists():
        path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
PY
python build_fmus.py
