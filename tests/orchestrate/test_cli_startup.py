"""The command line starts fast and stops cleanly.

``orchestrate --help`` and ``orchestrate list`` import none of the heavy packages
(each command imports what it needs when it runs), every subcommand's ``--help``
is still the complete one, and Ctrl-C while a command is still importing ends it
with one line and status 130.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from orchestrate import cli

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("control", "scipy", "matplotlib", "dask", "distributed", "pandas", "pyarrow")

PROBE = """\
import sys
from orchestrate.cli import main
try:
    main(sys.argv[1:])
except SystemExit:
    pass
print(' '.join(m for m in {heavy!r} if m in sys.modules), file=sys.stderr)
"""


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}


def _imported(*argv: str, heavy=HEAVY) -> list[str]:
    done = subprocess.run([sys.executable, "-c", PROBE.format(heavy=heavy), *argv],
                          capture_output=True, text=True, env=_env(), cwd=ROOT, timeout=120)
    return done.stderr.strip().splitlines()[-1].split() if done.stderr.strip() else []


def test_help_imports_no_heavy_module():
    assert _imported("--help", heavy=(*HEAVY, "numpy", "scipy", "fmpy")) == []


def test_list_imports_no_heavy_module():
    assert _imported("list") == []


def test_run_help_imports_no_heavy_module():
    assert _imported("run", "--help") == []


def test_the_algorithm_names_are_the_algorithms():
    from orchestrate.algorithms import ALGORITHMS

    assert cli.ALGORITHM_NAMES == tuple(ALGORITHMS)


def _help(parser) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), pytest.raises(SystemExit):
        parser.parse_args(["--help"])
    return out.getvalue()


def test_the_short_help_of_every_subcommand_is_its_modules_own():
    assert _help(cli.build_parser("")) == _help(cli.build_parser())


@pytest.mark.parametrize("command", [c for _, commands in cli.REGISTERED_COMMANDS.values()
                                     for c in commands] + ["run", "list"])
def test_every_subcommand_help_is_complete(command, monkeypatch):
    full = cli.build_parser()
    sub = next(a for a in full._actions if a.dest == "command").choices[command]
    out = io.StringIO()
    monkeypatch.setattr(sys, "argv", ["orchestrate", command, "--help"])
    with contextlib.redirect_stdout(out), pytest.raises(SystemExit):
        cli.main([command, "--help"])
    assert out.getvalue() == sub.format_help()


def test_ctrl_c_while_a_command_imports_is_one_line_and_status_130():
    console_script = "import sys\nfrom orchestrate.cli import main\nsys.exit(main())"
    process = subprocess.Popen([sys.executable, "-c", console_script, "analyze", "quarter_car",
                                "--format", "json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, env=_env(), cwd=ROOT,
                               # a shell's background job ignores SIGINT; the user's terminal does not
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(0.6)  # Python is up; python-control, scipy and matplotlib are still importing
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=120)
    assert "Traceback" not in err
    assert err == "orchestrate analyze: error: interrupted\n"
    assert process.returncode == 130
