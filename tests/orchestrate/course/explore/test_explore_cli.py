"""``orchestrate explore`` and ``orchestrate animate``: exit statuses and one-line errors."""

from __future__ import annotations

import argparse
import sys

import matplotlib

matplotlib.use("Agg", force=True)

import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from orchestrate.course.explore import animation as explore_animation  # noqa: E402
from orchestrate.course.explore import command  # noqa: E402


@pytest.fixture(autouse=True)
def _built(fmu_paths):
    """Every test here needs the built FMUs."""


def run(argv, capsys):
    """Run the command line; return (status, stdout, stderr)."""
    try:
        status = command.main(argv)
    except SystemExit as stop:  # argparse usage errors
        status = stop.code
    out, err = capsys.readouterr()
    return status, out, err


def assert_one_line_error(err: str, cmd: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"orchestrate {cmd}: error: "), err
    assert "Traceback" not in err
    return lines[0]


def test_register_adds_both_subcommands():
    parser = argparse.ArgumentParser(prog="orchestrate")
    explore, animate = command.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["explore", "quarter_car"])
    assert args.func is command.run_explore
    args = parser.parse_args(["animate", "quarter_car_step", "-o", "a.gif"])
    assert args.func is command.run_animate


def test_explore_without_display_points_to_animate(monkeypatch, capsys):
    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    status, out, err = run(["explore", "quarter_car"], capsys)
    assert status == 2
    line = assert_one_line_error(err, "explore")
    assert line == ("orchestrate explore: error: no display available (DISPLAY is not set); use "
                    "`orchestrate animate quarter_car_step -o anim.gif` to render to a file")


def test_explore_with_a_non_interactive_backend(monkeypatch, capsys):
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    status, out, err = run(["explore", "predator_prey"], capsys)
    assert status == 2
    line = assert_one_line_error(err, "explore")
    assert "no interactive matplotlib backend" in line and "orchestrate animate" in line


def test_explore_benchmark_reports_the_time_per_update(capsys):
    status, out, err = run(["explore", "quarter_car", "--benchmark", "2"], capsys)
    assert status == 0, err
    assert "2 slider moves: re-simulation through the FMUs median" in out
    assert "with redrawing the window" in out


@pytest.mark.parametrize("argv, words", [
    (["explore", "bicycle", "--benchmark", "1"], "unknown scenario 'bicycle'"),
    (["explore", "quarter_car", "--param", "d=1e9", "--benchmark", "1"], "outside its range"),
    (["explore", "quarter_car", "--param", "d", "--benchmark", "1"], "is not NAME=VALUE"),
    (["explore", "quarter_car", "--input", "table", "--benchmark", "1"], "unknown input kind"),
    (["explore", "quarter_car", "--benchmark", "x"], "invalid int value"),
    (["animate", "quarter_car_step"], "give the output file"),
    (["animate", "nope", "-o", "x.gif"], "unknown scenario 'nope'"),
    (["animate", "quarter_car_step", "-o", "x.avi"], ".gif or .mp4"),
    (["animate", "quarter_car_step", "-o", "x.gif", "--fps", "abc"], "invalid float value"),
    (["animate", "quarter_car_step", "-o", "x.gif", "--size", "big"], "WIDTHxHEIGHT"),
    (["animate", "quarter_car_step", "-o", "x.gif", "--fps", "0"], "fps"),
    (["animate", "fishing_window", "--case", "nope", "-o", "x.gif"], "has no case 'nope'"),
    (["animate", "quarter_car", "--case", "report", "-o", "x.gif"], "--case applies to scenarios"),
    (["animate", "quarter_car_step", "--set", "tractor", "-o", "x.gif"], "no parameter set"),
])
def test_bad_input_is_one_line_and_status_2(argv, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, out, err = run(argv, capsys)
    assert status == 2
    assert words in assert_one_line_error(err, argv[0])
    assert not list(tmp_path.iterdir())  # nothing half-written


def test_animate_mp4_without_ffmpeg(monkeypatch, capsys, tmp_path):
    monkeypatch.setattr(explore_animation, "ffmpeg_available", lambda: False)
    status, out, err = run(["animate", "quarter_car_step", "-o", str(tmp_path / "a.mp4")], capsys)
    assert status == 2
    line = assert_one_line_error(err, "animate")
    assert "ffmpeg" in line and "a.gif" in line


def test_animate_a_scenario_to_gif(capsys, tmp_path):
    path = tmp_path / "out" / "step.gif"
    status, out, err = run(["animate", "quarter_car_step", "-o", str(path), "--frames", "3",
                            "--size", "240x135", "--dpi", "30", "--step-size", "0.01"], capsys)
    assert status == 0, err
    assert f"{path}: 3 frames, 240x135 px" in out
    with Image.open(path) as image:
        assert image.n_frames == 3 and image.size == (240, 135)


def test_the_live_explorer_runs_a_fine_scenario_case_at_its_own_coarser_step():
    parser = argparse.ArgumentParser()
    explore, _ = command.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["explore", "quarter_car_step"])
    live = command.build_model(args, simulate_now=False, live=True)
    kept = command.build_model(args, simulate_now=False, live=False)
    assert kept.experiment.step_size == 1e-3  # the scenario's own, for animations
    assert live.experiment.step_size == command.SETUPS["quarter_car"].step_size > 1e-3
    assert live.experiment.stop_time == kept.experiment.stop_time
