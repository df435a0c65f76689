"""Running orchestrate's command lines from tests: the console script, and ``analyze`` in process."""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

from orchestrate.course.analysis import command as analysis_command


def orchestrate(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    """Run the installed ``orchestrate`` console script (or ``python -m orchestrate.cli``) with ``args``."""
    script = Path(sys.executable).with_name("orchestrate")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "orchestrate.cli"]
    return subprocess.run([*command, *args], capture_output=True, text=True, timeout=timeout)


def run_analyze(argv: list[str], capsys) -> tuple[int, str, str]:
    """``orchestrate analyze ARGV`` in process: (status, stdout, stderr)."""
    parser = argparse.ArgumentParser(prog="orchestrate")
    analysis_command.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["analyze", *argv])
    status = args.func(args)
    out, err = capsys.readouterr()
    return status, out, err
