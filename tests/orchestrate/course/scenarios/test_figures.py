"""Figures through their matplotlib objects: shared axes, stated inputs, legends off the curves.

The scenario figures are drawn from the results of the session's scenario runs
(``exported``); the stated amplitude and frequency of the sine road are checked against
the recorded road signal, the fishing rates against the report's Table 2-1.
"""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from orchestrate.course.analysis import analyze_predator_prey, analyze_quarter_car
from orchestrate.course.analysis.predator_prey_figures import fishing_runs_figure, phase_portrait_figure
from orchestrate.course.analysis.quarter_car_figures import bode_plot
from orchestrate.course.scenarios import run_scenario
from orchestrate.course.scenarios.predator_prey import grid_figure, phase_plane_figure
from orchestrate.course.scenarios.quarter_car import sine_figure

V1, V2 = 0.01, 0.02  # the report's fishing rates (Table 2-1) [thousand/month]


def rendered(figure: Figure):
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    return canvas.get_renderer()


def covered_points(figure: Figure) -> list[str]:
    """Curve points (inside the plotting area) under a legend or a text of the same axes."""
    renderer = rendered(figure)
    found = []
    for ax in figure.axes:
        boxes = [t.get_window_extent(renderer) for t in ax.texts]
        if ax.get_legend() is not None:
            boxes.append(ax.get_legend().get_window_extent(renderer))
        area = ax.get_window_extent(renderer)
        for line in ax.get_lines():
            xy = np.asarray(line.get_xydata(), dtype=float)
            xy = xy[np.all(np.isfinite(xy), axis=1)]
            if len(xy) < 2:
                continue
            points = ax.transData.transform(xy)
            points = points[np.all(np.isfinite(points), axis=1)]
            inside = [area.contains(*p) for p in points]
            for box in boxes:
                hits = sum(1 for p, shown in zip(points, inside) if shown and box.contains(*p))
                if hits:
                    found.append(f"{ax.get_title()!r}: {hits} points of {line.get_label()!r}")
    return found


def population_curves(ax) -> list:
    return [line for line in ax.get_lines() if len(line.get_xdata()) > 100]


@pytest.mark.parametrize("scenario", ["fishing_continuous", "fishing_window"])
def test_fishing_grid_shares_one_stated_time_axis_and_cuts_nothing(exported, scenario):  # noqa: F811
    results = exported["runs"][scenario].results
    figure = grid_figure(results, "title")
    axes = [ax for ax in figure.axes if population_curves(ax)]
    assert len(axes) == 4
    for ax, result in zip(axes, results.values()):
        assert ax.get_xlim() == (0.0, 600.0)
        assert ax.get_shared_x_axes().joined(ax, axes[0])
        assert ax.get_yscale() == "log" and "log scale" in ax.get_ylabel()
        peak = max(result["predator_prey.x1"].max(), result["predator_prey.x2"].max())
        assert ax.get_ylim()[1] >= peak  # the blow-ups are shown to their end
    assert "600 months" in figure.get_suptitle()
    assert covered_points(figure) == []


def _sine_frequency(t: np.ndarray, y: np.ndarray) -> float:
    """Frequency [Hz] from the upward zero crossings of a sampled sine."""
    up = np.flatnonzero((y[:-1] < 0.0) & (y[1:] >= 0.0))
    crossings = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    return 1.0 / float(np.mean(np.diff(crossings)))


@pytest.mark.parametrize("overrides", [{}, {"road_profile.amplitude": 0.02, "road_profile.frequency": 3.0}])
def test_sine_figure_states_the_amplitude_and_frequency_it_shows(exported, overrides, tmp_path):  # noqa: F811
    if overrides:
        result = run_scenario("quarter_car_sine", tmp_path, start_values=overrides, progress=False,
                              figures=False).results["report"]
    else:
        result = exported["runs"]["quarter_car_sine"].results["report"]
    y_S = result["road_profile.y_S"]
    amplitude = float(np.max(np.abs(y_S)))
    frequency = _sine_frequency(result.time, y_S)
    figure = sine_figure(result)
    title = figure.axes[0].get_title()
    assert f"{amplitude:.3g} m" in title
    assert f"{frequency:.3g} Hz" in title
    assert covered_points(figure) == []


def test_phase_plane_legend_names_the_start_and_the_rates(exported):  # noqa: F811
    result = exported["runs"]["predator_prey"].results["report"]
    figure = phase_plane_figure(result, u=1.0)
    ax = figure.axes[0]
    x0 = (result["predator_prey.x1"][0], result["predator_prey.x2"][0])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert f"start x0 = ({x0[0]:.3g}, {x0[1]:.3g})" in labels
    start = next(line for line in ax.get_lines() if line.get_label().startswith("start"))
    assert np.allclose(start.get_xydata()[0], x0)
    assert f"v1 = {V1:g}, v2 = {V2:g}" in ax.get_title()
    assert covered_points(figure) == []


def test_fishing_phase_portrait_states_v1_and_v2():
    figure = phase_portrait_figure(analyze_predator_prey("report_text", fishing=1.0))
    title = figure.axes[0].get_title()
    assert f"v1 = {V1:g}, v2 = {V2:g}" in title and "u = 1" in title
    assert covered_points(figure) == []


def test_fishing_runs_give_each_schedule_its_own_panel():
    figure = fishing_runs_figure(analyze_predator_prey("report_text", fishing=1.0))
    axes = [ax for ax in figure.axes if population_curves(ax)]
    assert len(axes) == 8  # four rate pairs, continuous and window
    for ax in axes:
        assert len(population_curves(ax)) == 2  # prey and predator of one run, nothing beneath
    windows = [ax for ax in axes if "[100, 150)" in ax.get_title()]
    assert len(windows) == 4
    for ax in windows:  # the window run stays at the equilibrium until the window opens
        t, x1 = population_curves(ax)[0].get_data()
        before = np.asarray(t) < 100.0
        assert np.ptp(np.asarray(x1)[before]) < 1e-6
    assert covered_points(figure) == []


@pytest.mark.parametrize("set_name", ["report", "passenger_car"])
def test_bode_legends_cover_no_curve(set_name):
    assert covered_points(bode_plot(analyze_quarter_car(set_name))) == []


def test_covered_points_finds_a_legend_on_a_curve():
    figure = Figure()
    ax = figure.subplots()
    ax.plot(np.linspace(0, 1, 200), np.full(200, 0.5), label="a line through the middle")
    ax.legend(loc="center")
    assert covered_points(figure)
    ax.get_legend().remove()
    ax.annotate("a note on the line", (0.5, 0.5), ha="center", va="center")
    assert covered_points(figure)
