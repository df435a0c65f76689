"""The explorer's notebook front end (ExplorerWidget over ExplorerModel), without a
browser: sliders re-simulate through the FMUs, the input buttons bring the
generator's sliders of that kind, refused values put the slider back and say why,
the play frames move the drawing, and the page's readout gives the model's numbers.
The notebook that shows it runs from a clean kernel."""

from __future__ import annotations

import re

import numpy as np
import pytest

from orchestrate.course.explore import ExplorerModel
from orchestrate.course.explore.readout import signal_ranges
from orchestrate.course.explore.widgets import FRAMES, ExplorerWidget, slider_step
from tests.notebooks.kernel import NOTEBOOKS, execute


@pytest.fixture
def car(fmu_paths) -> ExplorerWidget:
    return ExplorerWidget(ExplorerModel("quarter_car"))


def readout(widget: ExplorerWidget) -> dict[str, dict[str, float]]:
    """column -> {min, max, final} as the page's data- attributes give them."""
    rows = re.findall(r'<tr data-column="([^"]+)" data-min="([^"]+)" data-max="([^"]+)" '
                      r'data-final="([^"]+)">', widget.readout.value)
    return {c: {"min": float(a), "max": float(b), "final": float(f)} for c, a, b, f in rows}


def test_a_slider_let_go_re_simulates_and_the_readout_is_the_new_result(car):
    assert car.model.simulations == 1
    car.sliders["d"].value = 600.0
    assert car.model.value("d") == 600.0 and car.model.simulations == 2
    shown = readout(car)
    y_R = car.model.result["quarter_car.y_R"]
    assert shown["quarter_car.y_R"] == {"min": float(y_R.min()), "max": float(y_R.max()),
                                       "final": float(y_R[-1])}
    assert set(shown) == {r.column for r in signal_ranges(car.model)}
    assert 'data-simulations="2"' in car.readout.value
    assert np.array_equal(car.scene.lines["quarter_car.y_R"].get_ydata(), y_R)
    assert 'data-refused="false"' in car.status.value and "re-simulated" in car.status.value
    assert len(car.timings) == 1 and car.timings[0][1] >= car.timings[0][0] > 0


def test_a_larger_damping_lowers_the_tyres_overshoot(car):
    car.sliders["d"].value = 300.0
    soft = readout(car)["quarter_car.y_R"]["max"]
    car.sliders["d"].value = 5000.0
    stiff = readout(car)["quarter_car.y_R"]["max"]
    steady = 0.1 * car.model.value("c_R") / (car.model.value("c_A") + car.model.value("c_R"))
    # lightly damped, the tyre overshoots its steady offset by far; heavily damped, it creeps up
    print(f"peak of y_R: {soft:.5f} m at d = 300, {stiff:.5f} m at d = 5000, steady {steady:.5f} m")
    assert soft > 1.3 * steady
    assert abs(stiff - steady) < 1e-6


def test_the_input_buttons_bring_the_sliders_of_that_kind(car):
    car.kind.value = "sine"
    assert car.model.kind == "sine"
    assert [w.description for w in car.generator_box.children] == \
        [car.model.control(n).label for n in ("amplitude", "frequency", "t_start")]
    assert set(car.sliders) == {"m_A", "m_R", "c_A", "c_R", "d", "amplitude", "frequency", "t_start"}
    car.sliders["frequency"].value = 2.0
    assert car.model.value("frequency") == 2.0
    car.kind.value = "iso8608"
    assert type(car.sliders["iso_class"]).__name__ == "SelectionSlider"
    car.sliders["iso_class"].value = "D"
    assert car.model.value("iso_class") == "D"


def test_a_refused_value_returns_the_slider_and_says_why(car):
    before = car.model.simulations
    car.sliders["t_end"].value = 0.5          # before t_start = 1 s
    assert car.sliders["t_end"].value == car.model.value("t_end") == 4.0
    assert car.model.simulations == before
    assert 'data-refused="true"' in car.status.value
    assert "t_end = 0.5 s must be greater than t_start = 1.0 s" in car.status.value


def test_the_fixed_body_switch_frees_the_body(car):
    assert car.model.fixed_body and np.all(car.model.result["quarter_car.y_A"] == 0)
    car.fixed_body.value = False
    assert not car.model.fixed_body
    assert readout(car)["quarter_car.y_A"]["max"] > 0.05


def test_the_play_frames_move_the_drawing_through_the_run(car):
    car.frame.value = FRAMES // 2
    assert car.scene.t == pytest.approx(4.0)
    assert car.scene.cursors[0].get_xdata()[0] == pytest.approx(4.0)
    car.frame.value = FRAMES
    assert car.scene.t == pytest.approx(8.0)


def test_a_real_slider_steps_a_thousandth_of_its_range_in_a_power_of_ten(car):
    assert slider_step(car.model.control("d")) == 10.0
    assert slider_step(car.model.control("c_R")) == 100.0
    assert car.sliders["d"].continuous_update is False


def test_predator_prey_has_its_own_sliders_and_no_body_switch(fmu_paths):
    fishing = ExplorerWidget(ExplorerModel("predator_prey"))
    assert fishing.fixed_body is None
    assert [o[1] for o in fishing.kind.options] == ["constant", "window", "periodic"]
    fishing.sliders["v2"].value = 0.2
    assert fishing.model.value("v2") == 0.2
    assert 'data-simulations="2"' in fishing.readout.value


def test_the_explorer_notebook_runs_and_shows_the_explorer(fmu_paths):
    notebook, seconds = execute(NOTEBOOKS / "explore_quarter_car.ipynb")
    print(f"explore_quarter_car.ipynb ran in {seconds:.1f} s")
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    views = [o for o in outputs if "application/vnd.jupyter.widget-view+json" in o.get("data", {})]
    assert len(views) == 1
