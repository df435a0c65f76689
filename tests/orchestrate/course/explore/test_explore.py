"""The explorer: its model, its widgets (driven headless) and its animations.

Every check of plotted data compares the line's data with a direct simulation
of a System built here by hand through ``orchestrate.simulate``: deterministic
FMUs, so the arrays must be equal, not merely close.
"""

from __future__ import annotations

import math
from dataclasses import replace

import matplotlib

matplotlib.use("Agg", force=True)

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from PIL import Image, ImageChops  # noqa: E402

from fmus import fmu_path  # noqa: E402
from orchestrate import System, simulate  # noqa: E402
from orchestrate.experiment import Experiment  # noqa: E402
from orchestrate.course.explore import ExploreError, ExplorerModel, render  # noqa: E402
from orchestrate.course.explore import animation as explore_animation  # noqa: E402
from orchestrate.course.explore.setups import SETUPS  # noqa: E402
from orchestrate.course.explore.view import ExplorerView  # noqa: E402
from orchestrate.course.scenarios import get_scenario  # noqa: E402
from orchestrate.course.scenarios.quarter_car import road_and_car  # noqa: E402


@pytest.fixture(autouse=True)
def _built(fmu_paths):
    """Every test here needs the built FMUs."""


def car_system(road: dict, car: dict | None = None, parameter_set: str = "report") -> System:
    return road_and_car(road, parameter_set, car)


def fishing_system(fishing: dict, model: dict | None = None) -> System:
    system = System()
    system.add("fishing_input", fmu_path("fishing_input"), parameters=fishing)
    system.add("predator_prey", fmu_path("predator_prey"), parameters=model or {},
               parameter_set="report_text")
    system.connect("fishing_input.u", "predator_prey.u")
    return system


def car_run(road: dict, car: dict | None = None):
    return simulate(car_system(road, car), stop_time=8.0, step_size=0.005, algorithm="breakpoints", progress=False)


def fishing_run(fishing: dict, model: dict | None = None):
    return simulate(fishing_system(fishing, model), stop_time=60.0, step_size=0.1, algorithm="breakpoints",
                    progress=False)


def make_view(model: ExplorerModel, draw: bool = False) -> ExplorerView:
    """A headless explorer; with ``draw`` every change is rendered (Agg) as on screen."""
    figure = Figure(figsize=(13.0, 7.5), dpi=50)
    if draw:
        FigureCanvasAgg(figure)
    return ExplorerView(model, figure=figure)


@pytest.fixture(scope="module")
def car_view():
    return make_view(ExplorerModel("quarter_car"), draw=True)


# -- the widgets drive re-simulations --------------------------------------------------------------
def test_car_view_starts_with_the_report_step(car_view):
    expected = car_run({"kind": "step"})
    for column in ("road_profile.y_S", "quarter_car.y_R", "quarter_car.v_R"):
        np.testing.assert_array_equal(car_view.lines[column].get_ydata(), expected[column])
    np.testing.assert_array_equal(car_view.lines["quarter_car.y_R"].get_xdata(), expected.time)
    assert car_view.model.kind == "step" and car_view.model.fixed_body


def test_slider_move_resimulates_through_the_fmus(car_view):
    before = np.array(car_view.lines["quarter_car.y_R"].get_ydata())
    car_view.sliders["d"].set_val(800.0)
    expected = car_run({"kind": "step"}, {"d": 800.0})
    after = car_view.lines["quarter_car.y_R"].get_ydata()
    np.testing.assert_array_equal(after, expected["quarter_car.y_R"])
    np.testing.assert_array_equal(car_view.lines["quarter_car.v_R"].get_ydata(),
                                  expected["quarter_car.v_R"])
    assert np.max(np.abs(after - before)) > 1e-3  # less damping: a visible overshoot
    assert car_view.model.value("d") == 800.0
    assert "re-simulated through the FMUs in" in car_view.status.get_text()
    simulated, total = car_view.timings[-1]
    assert 0 < simulated <= total


def test_radio_switches_the_road_and_its_sliders(car_view):
    labels = [t.get_text() for t in car_view.radio.labels]
    car_view.radio.set_active(labels.index("sine"))
    assert car_view.model.kind == "sine"
    assert {"amplitude", "frequency", "t_start"} <= set(car_view.sliders)
    assert "t_end" not in car_view.sliders
    car_view.sliders["frequency"].set_val(2.0)
    car_view.sliders["amplitude"].set_val(0.05)
    expected = car_run({"kind": "sine", "frequency": 2.0, "amplitude": 0.05}, {"d": 800.0})
    for column in ("road_profile.y_S", "quarter_car.y_R"):
        np.testing.assert_array_equal(car_view.lines[column].get_ydata(), expected[column])
    car_view.radio.set_active(labels.index("ISO 8608 road"))
    car_view.sliders["iso_class"].set_val(4)  # class E
    assert car_view.sliders["iso_class"].valtext.get_text() == "E"
    expected = car_run({"kind": "iso8608", "frequency": 2.0, "amplitude": 0.05, "iso_class": "E"},
                       {"d": 800.0})
    np.testing.assert_array_equal(car_view.lines["road_profile.y_S"].get_ydata(),
                                  expected["road_profile.y_S"])


def test_fixed_body_switch_shows_the_body():
    view = make_view(ExplorerModel("quarter_car", parameter_set="passenger_car"))
    assert not view.model.fixed_body and view.lines["quarter_car.y_A"].get_visible()
    view.check.set_active(0)  # hold the body
    assert view.model.fixed_body and not view.lines["quarter_car.y_A"].get_visible()
    expected = simulate(car_system({"kind": "step"}, {"fixed_body": True}, "passenger_car"), stop_time=8.0,
                        step_size=0.005, algorithm="breakpoints", progress=False)
    np.testing.assert_array_equal(view.lines["quarter_car.y_R"].get_ydata(),
                                  expected["quarter_car.y_R"])


def test_predator_prey_sliders_and_fishing_kinds():
    view = make_view(ExplorerModel("predator_prey"))
    window = {"kind": "window", "t_start": 20.0, "t_end": 30.0}
    expected = fishing_run(window)
    np.testing.assert_array_equal(view.lines["predator_prey.x1"].get_ydata(),
                                  expected["predator_prey.x1"])
    view.sliders["v1"].set_val(0.05)
    view.sliders["t_end"].set_val(40.0)
    expected = fishing_run({**window, "t_end": 40.0}, {"v1": 0.05})
    for column in ("predator_prey.x1", "predator_prey.x2", "fishing_input.u"):
        np.testing.assert_array_equal(view.lines[column].get_ydata(), expected[column])
    labels = [t.get_text() for t in view.radio.labels]
    view.radio.set_active(labels.index("periodic"))
    view.sliders["period"].set_val(6.0)
    expected = fishing_run({**window, "t_end": 40.0, "kind": "periodic", "period": 6.0},
                           {"v1": 0.05})
    np.testing.assert_array_equal(view.lines["predator_prey.x2"].get_ydata(),
                                  expected["predator_prey.x2"])
    # the phase point sits on the simulated orbit
    view.show_time(12.34)
    x, y = view.scene.drawing.point.get_data()
    assert x[0] == pytest.approx(np.interp(12.34, expected.time, expected["predator_prey.x1"]),
                                 abs=1e-12)
    assert y[0] == pytest.approx(np.interp(12.34, expected.time, expected["predator_prey.x2"]),
                                 abs=1e-12)


def test_drawing_follows_the_result(car_view):
    result = car_view.model.result
    car_view.show_time(1.5)
    wheel_bottom = car_view.scene.drawing.wheel.get_y()
    from orchestrate.course.explore.drawing import WHEEL_BOTTOM
    assert wheel_bottom - WHEEL_BOTTOM == pytest.approx(
        np.interp(1.5, result.time, result["quarter_car.y_R"]), abs=1e-12)
    spring_x, spring_y = car_view.scene.drawing.tyre_spring.get_data()
    assert spring_y[-1] == pytest.approx(wheel_bottom, abs=1e-12)  # the spring reaches the wheel
    assert len(set(np.round(spring_x, 6))) >= 3  # zig-zag, not a straight line


# -- out-of-range and refused values --------------------------------------------------------------
def test_slider_ranges_lie_inside_the_declared_ranges():
    for unit in SETUPS:
        model = ExplorerModel(unit, simulate_now=False)
        for kind in model.kinds:
            model.parameters.set_kind(kind)
            for control in model.controls():
                assert math.isfinite(control.minimum) and math.isfinite(control.maximum)
                assert control.minimum < control.maximum
                if control.choices is None:
                    for end in (control.minimum, control.maximum):
                        value = int(end) if control.integer else end
                        assert control.variable.check(value) is None, (unit, control.name, end)


def test_out_of_range_values_cannot_be_set(car_view):
    slider = car_view.sliders["c_R"]
    before = slider.val
    lines_before = np.array(car_view.lines["quarter_car.y_R"].get_ydata())
    for bad in (slider.valmax * 1.5, slider.valmin - 1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="c_R"):
            slider.set_val(bad)
    with pytest.raises(ValueError, match="outside its range"):
        car_view.model.update("c_R", 1e9)
    with pytest.raises(ValueError, match="unknown parameter"):
        car_view.model.update("nonsense", 1.0)
    assert slider.val == before
    np.testing.assert_array_equal(car_view.lines["quarter_car.y_R"].get_ydata(), lines_before)
    with pytest.raises(ValueError, match="outside its range"):
        ExplorerModel("quarter_car", values={"d": 1e9}, simulate_now=False)
    with pytest.raises(ValueError, match="unknown input kind"):
        car_view.model.set_kind("table")


def test_refused_combination_reverts_the_slider():
    view = make_view(ExplorerModel("quarter_car"))
    lines_before = np.array(view.lines["road_profile.y_S"].get_ydata())
    view.sliders["t_end"].set_val(0.5)  # before t_start = 1 s: the road unit refuses it
    assert "not applied" in view.status.get_text() and "t_end" in view.status.get_text()
    assert view.sliders["t_end"].val == 4.0 and view.model.value("t_end") == 4.0
    np.testing.assert_array_equal(view.lines["road_profile.y_S"].get_ydata(), lines_before)
    view.sliders["t_end"].set_val(6.0)  # and a good value still works
    np.testing.assert_array_equal(view.lines["road_profile.y_S"].get_ydata(),
                                  car_run({"kind": "step", "t_end": 6.0})["road_profile.y_S"])


# -- scenarios and animations ---------------------------------------------------------------------
def test_model_from_a_scenario_case_reproduces_it():
    case = get_scenario("quarter_car_sine").cases()[0]
    model = ExplorerModel.from_case(case)
    direct = case.run(progress=False)
    assert model.kind == "sine"
    np.testing.assert_array_equal(model.result.values, direct.values)
    np.testing.assert_array_equal(model.result.time, direct.time)


def test_a_case_runs_with_the_experiment_given_instead_of_its_own():
    case = get_scenario("quarter_car_two_mass").cases()[1]
    shorter = replace(case.experiment, stop_time=3.0, step_size=0.004)
    model = ExplorerModel.from_case(case, experiment=shorter)
    direct = simulate(case.system, shorter, progress=False)
    assert model.result.time[-1] == pytest.approx(3.0, abs=1e-12)
    np.testing.assert_array_equal(model.result.values, direct.values)


def test_an_experiment_takes_its_unset_times_from_the_setup():
    model = ExplorerModel("predator_prey", experiment=Experiment(step_size=0.25,
                                                                 algorithm="gauss_seidel"))
    assert (model.experiment.start_time, model.experiment.stop_time, model.experiment.time_unit) == (
        0.0, 60.0, "month")
    direct = simulate(fishing_system({"kind": "window", "t_start": 20.0, "t_end": 30.0}), stop_time=60.0,
                      step_size=0.25, algorithm="gauss_seidel", progress=False)
    np.testing.assert_array_equal(model.result.values, direct.values)
    assert model.describe().endswith("60 months at steps of 0.25 months")


def test_a_step_longer_than_the_run_is_refused_with_both_numbers():
    with pytest.raises(ExploreError, match="step size 20 must be positive and at most the "
                                           "simulated time 8"):
        ExplorerModel("quarter_car", experiment=Experiment(step_size=20.0), simulate_now=False)


def _frames(path):
    with Image.open(path) as image:
        frames = []
        for index in range(image.n_frames):
            image.seek(index)
            frames.append(image.convert("RGB"))
        return image.format, frames


def test_animation_gif_frames(tmp_path):
    model = ExplorerModel("quarter_car")
    path = render(model, tmp_path / "car.gif", fps=10, frames=6, size=(320, 180), dpi=40)
    assert path.path.exists() and path.frames == 6 and path.bytes < 200_000
    fmt, frames = _frames(tmp_path / "car.gif")
    assert fmt == "GIF" and len(frames) == 6
    assert all(frame.size == (320, 180) for frame in frames)
    for a, b in zip(frames, frames[1:]):
        assert ImageChops.difference(a, b).getbbox() is not None  # every frame moves


def test_animation_of_predator_prey_scenario(tmp_path):
    model = ExplorerModel.from_case(get_scenario("predator_prey").cases()[0])
    render(model, tmp_path / "pp.gif", frames=4, size=(240, 160), dpi=40)
    fmt, frames = _frames(tmp_path / "pp.gif")
    assert len(frames) == 4 and frames[0].size == (240, 160)
    assert ImageChops.difference(frames[0], frames[-1]).getbbox() is not None


def test_mp4_without_ffmpeg_says_so(tmp_path, monkeypatch):
    monkeypatch.setattr(explore_animation, "ffmpeg_available", lambda: False)
    with pytest.raises(ValueError, match="ffmpeg.*not installed.*anim.gif"):
        render(ExplorerModel("quarter_car", simulate_now=False), tmp_path / "anim.mp4")
    with pytest.raises(ValueError, match=r"\.gif or \.mp4"):
        render(ExplorerModel("quarter_car", simulate_now=False), tmp_path / "anim.avi")
    assert not list(tmp_path.iterdir())


def test_mp4_with_ffmpeg(tmp_path):
    import imageio_ffmpeg

    assert explore_animation.ffmpeg_available()  # the ffmpeg bundled with imageio-ffmpeg
    rendered = render(ExplorerModel("quarter_car"), tmp_path / "car.mp4", frames=4,
                      size=(320, 180), dpi=40)
    assert rendered.bytes > 0
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "car.mp4"))
    assert frames == 4


def test_model_errors_are_value_errors():
    assert issubclass(ExploreError, ValueError)
    with pytest.raises(ValueError, match="unknown unit"):
        ExplorerModel("bicycle")
    with pytest.raises(ValueError, match="parameter set"):
        ExplorerModel("quarter_car", parameter_set="tractor")


def test_debounced_slider_resimulates_once_it_rests():
    view = make_view(ExplorerModel("quarter_car"), draw=False)
    view.debounce = 0.05  # as on screen: drag events only move the handle
    before = np.array(view.lines["quarter_car.y_R"].get_ydata())
    for value in (3000.0, 3500.0, 4000.0):
        view.sliders["c_A"].set_val(value)
    assert view.model.value("c_A") == 2000.0 and view.model.simulations == 1
    np.testing.assert_array_equal(view.lines["quarter_car.y_R"].get_ydata(), before)
    view._flush()  # what the single-shot timer calls
    assert view.model.simulations == 2
    np.testing.assert_array_equal(view.lines["quarter_car.y_R"].get_ydata(),
                                  car_run({"kind": "step"}, {"c_A": 4000.0})["quarter_car.y_R"])
