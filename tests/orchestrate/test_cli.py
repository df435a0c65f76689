"""The ``orchestrate`` command line: list, run one scenario, run all; bad input ends with
status 2 and a short message on stderr, never a Python traceback.

Commands that must be seen from outside run as subprocesses (the installed console
script); the matrix of bad inputs runs ``orchestrate.cli.main`` in process (the same
function the console script calls) to keep the suite fast.
"""

from __future__ import annotations

import pandas as pd
import pytest

from orchestrate import cli
from tests.helpers.analytic import REPORT_SYSTEM
from tests.helpers.cli import orchestrate

#: The study's scenarios (SPEC section 2).
SPEC_SCENARIOS = ("quarter_car_step", "quarter_car_sine", "predator_prey", "fishing_steady",
                  "fishing_continuous", "fishing_window")


def test_list_names_every_scenario_and_algorithm():
    run = orchestrate("list")
    assert run.returncode == 0, run.stderr
    listed = {line.split()[0] for line in run.stdout.splitlines() if line.startswith("  ")}
    assert set(SPEC_SCENARIOS) <= listed
    for algorithm in ("jacobi", "gauss_seidel", "breakpoints", "adaptive"):
        assert algorithm in run.stdout
    assert run.stderr == ""


def test_run_one_scenario_writes_what_run_scenario_writes(fmu_paths, tmp_path):
    from orchestrate.course.scenarios import run_scenario

    out = tmp_path / "cli"
    run = orchestrate("run", "quarter_car_step", "-o", str(out))
    assert run.returncode == 0, run.stderr
    assert "quarter_car_step: completed at t = 8" in run.stdout
    assert "Traceback" not in run.stderr
    csv = out / "quarter_car_step.csv"
    assert csv.is_file() and csv.with_suffix(".json").is_file()
    assert len(list(out.glob("quarter_car_step_*.png"))) >= 2
    in_process = run_scenario("quarter_car_step", tmp_path / "api", progress=False, figures=False)
    assert csv.read_bytes() == in_process.files[0].read_bytes()
    frame = pd.read_csv(csv)
    y, _ = REPORT_SYSTEM.pulse(frame["time"].to_numpy(), 0.1, 1.0, 4.0)
    assert (frame["quarter_car.y_R"] - y).abs().max() < 1e-9


def test_run_all_runs_every_scenario(fmu_paths, tmp_path):
    """`run all` (shortened with --stop, CSV only): one CSV per case of every scenario."""
    run = orchestrate("run", "all", "-o", str(tmp_path), "--stop", "1", "--no-figures")
    assert run.returncode == 0, run.stderr
    for sid in SPEC_SCENARIOS:
        assert f"  {sid}:" in run.stdout
        assert list(tmp_path.glob(f"{sid}*.csv")), sid
    assert len(list(tmp_path.glob("fishing_window_*.csv"))) == 4
    for csv in tmp_path.glob("*.csv"):
        frame = pd.read_csv(csv)
        assert frame["time"].iloc[-1] == 1.0 and csv.with_suffix(".json").is_file()
    assert not list(tmp_path.glob("*.png"))


def test_run_with_set_changes_the_parameter(fmu_paths, tmp_path):
    """--set reaches the model: a stiffer tyre (c_R 40000) changes the steady offset."""
    status = cli.main(["run", "quarter_car_step", "-o", str(tmp_path), "--no-figures",
                       "--set", "quarter_car.c_R=40000", "--stop", "4"])
    assert status == 0
    frame = pd.read_csv(tmp_path / "quarter_car_step.csv")
    held = frame[(frame.time > 3.0) & (frame.time < 4.0)]["quarter_car.y_R"]
    assert (held - 40000.0 / 42000.0 * 0.1).abs().max() < 1e-9


# -- bad input ---------------------------------------------------------------------------------

def test_bad_input_from_the_console_script(fmu_paths, tmp_path):
    """A value the FMU refuses: the process exits 2 with the FMU's reason, no traceback.
    (The other bad inputs run in process below: each process start costs seconds.)"""
    words = ["quarter_car", "m_R", "-1", "fmi2ExitInitializationMode"]
    run = orchestrate("run", "quarter_car_step", "--set", "quarter_car.m_R=-1", "-o",
                      str(tmp_path / "out"))
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    assert run.stderr.startswith("orchestrate run: error: ")
    for word in words:
        assert word in run.stderr
    assert not (tmp_path / "out").exists() or not list((tmp_path / "out").iterdir())


BAD_INPUT = {
    "unknown_scenario": (["run", "nope"], ["unknown scenario 'nope'", "fishing_window"]),
    "set_without_value": (["run", "quarter_car_step", "--set", "quarter_car.m_R"],
                          ["is not instance.variable=VALUE"]),
    "set_without_instance": (["run", "quarter_car_step", "--set", "m_R=100"],
                             ["is not instance.variable=VALUE"]),
    "set_unknown_parameter": (["run", "quarter_car_step", "--set", "quarter_car.bogus=1"],
                              ["quarter_car.bogus", "no variable 'bogus'", "m_R"]),
    "set_unknown_instance": (["run", "quarter_car_step", "--set", "quarter_carr.m_R=100"],
                             ["quarter_carr", "quarter_car"]),
    "set_not_a_number": (["run", "quarter_car_step", "--set", "quarter_car.m_R=heavy"],
                         ["quarter_car.m_R", "needs a number", "heavy"]),
    "set_refused_value": (["run", "quarter_car_step", "--set", "quarter_car.m_R=-1"],
                          ["m_R", "-1"]),
    "set_an_output": (["run", "quarter_car_step", "--set", "quarter_car.y_R=1"],
                      ["quarter_car.y_R", "output"]),
    "negative_step": (["run", "quarter_car_step", "--step", "-0.001"], ["step size", "positive"]),
    "stop_not_a_number": (["run", "quarter_car_step", "--stop", "soon"], ["--stop", "soon"]),
    "unknown_algorithm": (["run", "quarter_car_step", "--algorithm", "rk4"], ["--algorithm", "rk4"]),
    "no_command": ([], ["required"]),
    "integer_beyond_int32": (["run", "quarter_car_step", "--set", "road_profile.seed=99999999999"],
                             ["road_profile.seed", "99999999999", "2147483647"]),
    "set_a_connected_input": (["run", "predator_prey", "--set", "predator_prey.u=2"],
                              ["predator_prey.u", "fishing_input.u -> predator_prey.u"]),
}


@pytest.mark.parametrize("case", BAD_INPUT, ids=list(BAD_INPUT))
def test_bad_input_exits_2_with_a_message(fmu_paths, tmp_path, capsys, case):
    args, words = BAD_INPUT[case]
    out = tmp_path / "out"
    if args:
        args = [*args, "-o", str(out)]
    try:
        status = cli.main(args)
    except SystemExit as stop:  # argparse's own errors
        status = stop.code
    captured = capsys.readouterr()
    assert status == 2, captured
    assert "Traceback" not in captured.err
    for word in words:
        assert word in captured.err, (word, captured.err)
    lines = captured.err.strip().splitlines()
    assert len(lines) <= 8  # short: at most argparse's usage, then the error
    assert any(line.startswith("orchestrate") and "error: " in line for line in lines)
    assert not out.exists() or not list(out.iterdir())  # nothing written


def test_an_output_folder_that_cannot_be_made_is_a_clear_error(fmu_paths, tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    status = cli.main(["run", "quarter_car_step", "-o", str(blocker / "results"), "--stop", "0.01"])
    assert status == 2
    err = capsys.readouterr().err
    assert "orchestrate run: error: cannot use" in err and "Traceback" not in err
