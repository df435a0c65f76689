"""Predator-prey scenarios: the report's Figures 2-4 to 2-11."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fmus import fmu_path
from fmus.runtime import predator_prey as pp

from ...results import Result
from ..studies.colors import COLORS
from ...structure import System
from ...case import Case
from . import Scenario, start_value, study_case
from .drawing import legend_outside, new_figure, save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: The report's four fishing cases (v1, v2) [thousand/month].
FISHING_RATES = ((0.01, 0.01), (0.1, 0.1), (0.1, 0.0), (0.0, 0.1))
LONG_RUN = 600.0  # months
LONG_STEP = 0.1  # month
WINDOW = (100.0, 150.0)  # the report's fishing window [month]
#: Lowest population [thousand] shown on the fishing grids' log axes (10 animals): a
#: curve that leaves the bottom is dying out.
LOG_FLOOR = 1e-2


def fishing_system(fishing: dict[str, object], model: dict[str, object] | None = None,
                   parameter_set: str = "report_text") -> System:
    """fishing_input -> predator_prey (the fishing effort u)."""
    system = System()
    system.add("fishing_input", fmu_path("fishing_input"), parameters=fishing)
    system.add("predator_prey", fmu_path("predator_prey"), parameters=model or {},
               parameter_set=parameter_set)
    system.connect("fishing_input.u", "predator_prey.u")
    return system


def equilibrium_start(parameter_set: str = "report_text") -> dict[str, float]:
    """Initial populations at the coexistence point of the unforced model."""
    x1, x2 = pp.coexistence_equilibrium(pp.SPEC.parameter_set(parameter_set))
    return {"x1_0": x1, "x2_0": x2}


def _case_name(v1: float, v2: float) -> str:
    return f"v1_{v1:g}_v2_{v2:g}"


def _fishing_cases(fishing: dict[str, object]) -> list[Case]:
    return [study_case(_case_name(v1, v2),
                 fishing_system(fishing, {**equilibrium_start(), "v1": v1, "v2": v2}),
                 0.0, LONG_RUN, LONG_STEP, label=f"v1 = {v1:g}, v2 = {v2:g}")
            for v1, v2 in FISHING_RATES]


def _report_cases() -> list[Case]:
    return [study_case("report", fishing_system({"kind": "constant", "value": 1.0}), 0.0, 12.0, 0.01,
                 label="report_text, x0 = (6, 2), u = 1")]


def _steady_cases() -> list[Case]:
    return [study_case("equilibrium", fishing_system({"kind": "constant", "value": 0.0}, equilibrium_start()),
                 0.0, LONG_RUN, LONG_STEP, label="start at (3, 1.4), no fishing")]


def _continuous_cases() -> list[Case]:
    return _fishing_cases({"kind": "constant", "value": 1.0})


def _window_cases() -> list[Case]:
    return _fishing_cases({"kind": "window", "value": 1.0, "t_start": WINDOW[0], "t_end": WINDOW[1]})


def _populations(ax, result: Result, title: str) -> None:
    t = result.time
    ax.plot(t, result["predator_prey.x1"], color=COLORS["x1"], label="prey x1")
    ax.plot(t, result["predator_prey.x2"], color=COLORS["x2"], label="predators x2")
    for var, color, who in (("t_prey_extinct", COLORS["x1"], "prey"),
                            ("t_predator_extinct", COLORS["x2"], "predators")):
        t_ext = result[f"predator_prey.{var}"][-1]
        if t_ext >= 0:
            ax.axvline(t_ext, color=color, ls=":", lw=1.2, label=f"{who} extinct at {t_ext:.2f} months")
    if result.status == "terminated":
        peak = max(result["predator_prey.x1"].max(), result["predator_prey.x2"].max())
        ax.axvline(t[-1], color="k", ls="--", lw=1.0,
                   label=f"run ends at {t[-1]:.1f} months\n(population limit; last peak "
                         f"{peak:.3g} thousand)")
    ax.set_xlabel("time [month]")
    ax.set_ylabel("population [thousand]")
    ax.set_title(title, fontsize=10)
    legend_outside(ax, fontsize=7)


def draw_report(results: dict[str, Result], directory: Path, stem: str) -> list[Path]:
    """Figures 2-4 (populations), 2-5 (growth rates) and 2-6 (phase plane)."""
    result = results["report"]
    fig, axes = new_figure()
    _populations(axes[0, 0], result, "Prey and predators, report_text, x0 = (6, 2), u = 1")
    files = [save_figure(fig, directory / f"{stem}_populations.png")]
    fig, axes = new_figure()
    ax = axes[0, 0]
    ax.plot(result.time, result["predator_prey.dx1"], color=COLORS["x1"], label="prey rate dx1/dt")
    ax.plot(result.time, result["predator_prey.dx2"], color=COLORS["x2"], label="predator rate dx2/dt")
    ax.set_xlabel("time [month]")
    ax.set_ylabel("rate [thousand/month]")
    ax.set_title("Population growth rates")
    ax.legend()
    files.append(save_figure(fig, directory / f"{stem}_rates.png"))
    files.append(draw_phase_plane(result, directory / f"{stem}_phase_plane.png", u=1.0))
    return files


def model_parameters(result: Result, parameter_set: str = "report_text") -> dict[str, float]:
    """The predator-prey parameters of the run: the set's values and the case's start values."""
    p = dict(pp.SPEC.parameter_set(parameter_set))
    p.update({name: start_value(result, f"predator_prey.{name}", value) for name, value in p.items()})
    return p


def draw_phase_plane(result: Result, path: Path, u: float, parameter_set: str = "report_text") -> Path:
    """Simulated orbit with the vector field, nullclines and equilibria (Figure 2-6)."""
    return save_figure(phase_plane_figure(result, u, parameter_set), path)


def phase_plane_figure(result: Result, u: float, parameter_set: str = "report_text") -> Figure:
    """The figure of :func:`draw_phase_plane`."""
    from ..analysis.predator_prey import equilibria

    p = model_parameters(result, parameter_set)
    x1, x2 = result["predator_prey.x1"], result["predator_prey.x2"]
    x1_max, x2_max = 1.15 * x1.max(), 1.15 * x2.max()
    fig, axes = new_figure(1, 1, (8.0, 6.5))
    ax = axes[0, 0]
    g1, g2 = np.meshgrid(np.linspace(x1_max / 40, x1_max, 22), np.linspace(x2_max / 40, x2_max, 22))
    field = np.array([[pp.derivatives([a, b], u, p) for a, b in zip(r1, r2)] for r1, r2 in zip(g1, g2)])
    speed = np.hypot(field[..., 0], field[..., 1]) + 1e-300
    ax.quiver(g1, g2, field[..., 0] / speed, field[..., 1] / speed, color="0.6", angles="xy",
              pivot="mid", width=0.0025)
    h1 = np.linspace(x1_max / 400, x1_max, 400)
    h2 = np.linspace(x2_max / 400, x2_max, 400)
    m1, m2 = np.meshgrid(h1, h2)
    rates = np.array(pp.derivatives([m1, m2], u, p))
    ax.contour(m1, m2, rates[0], levels=[0.0], colors=[COLORS["x1"]], linestyles="--")
    ax.contour(m1, m2, rates[1], levels=[0.0], colors=[COLORS["x2"]], linestyles="--")
    ax.plot([], [], "--", color=COLORS["x1"], label="prey nullcline dx1/dt = 0")
    ax.plot([], [], "--", color=COLORS["x2"], label="predator nullcline dx2/dt = 0")
    ax.plot(x1, x2, color="tab:blue", lw=1.5, label="simulated orbit (FMUs)")
    ax.plot(x1[:1], x2[:1], "o", color="tab:blue", label=f"start x0 = ({x1[0]:.3g}, {x2[0]:.3g})")
    for e in equilibria(p, u):
        if np.all(e.point >= 0):
            ax.plot(*e.point, "k*", ms=12)
            ax.annotate(f"{e.name} ({e.point[0]:.3g}, {e.point[1]:.3g})\n{e.classification}",
                        e.point, xytext=(8, 8), textcoords="offset points", fontsize=8)
    ax.set_xlim(0, x1_max)
    ax.set_ylim(0, x2_max)
    ax.set_xlabel("prey x1 [thousand]")
    ax.set_ylabel("predators x2 [thousand]")
    rates = f", v1 = {p['v1']:g}, v2 = {p['v2']:g} thousand/month" if u > 0 else ""
    ax.set_title(f"Phase plane, fishing effort u = {u:g}{rates}")
    legend_outside(ax)
    return fig


def draw_steady(results: dict[str, Result], directory: Path, stem: str) -> list[Path]:
    """Figure 2-8: the populations stay at the equilibrium."""
    fig, axes = new_figure()
    _populations(axes[0, 0], results["equilibrium"], "Start at the equilibrium (3, 1.4), no fishing")
    axes[0, 0].set_ylim(0, 4)
    return [save_figure(fig, directory / f"{stem}_populations.png")]


def grid_figure(results: dict[str, Result], title: str,
                window: tuple[float, float] | None = None) -> Figure:
    """The four fishing cases on one time axis [0, 600] months and log population axes.

    A log axis shows the blow-ups (up to the population limit) and the small
    oscillations alike; a curve that leaves the bottom (10 animals) is dying out.
    """
    fig, axes = new_figure(2, 2, (14.0, 8.0), sharex=True)
    for ax, (v1, v2) in zip(axes.flat, FISHING_RATES):
        if window is not None:
            ax.axvspan(*window, color=COLORS["u"], alpha=0.15, label="fishing window")
        result = results[_case_name(v1, v2)]
        _populations(ax, result, f"v1 = {v1:g}, v2 = {v2:g} thousand/month")
        x = np.stack([result["predator_prey.x1"], result["predator_prey.x2"]])
        ax.set_yscale("log")
        from matplotlib.ticker import LogFormatter

        ax.yaxis.set_major_formatter(LogFormatter())
        ax.yaxis.set_minor_formatter(LogFormatter(labelOnlyBase=False, minor_thresholds=(2, 0.5)))
        ax.set_ylim(max(LOG_FLOOR, 0.5 * float(x.min())), 2.0 * float(x.max()))
        ax.set_ylabel("population [thousand], log scale")
    axes[0, 0].set_xlim(0.0, LONG_RUN)
    fig.suptitle(f"{title}; time 0 to {LONG_RUN:g} months in every panel")
    return fig


def _grid(results: dict[str, Result], path: Path, title: str,
          window: tuple[float, float] | None = None) -> Path:
    return save_figure(grid_figure(results, title, window), path)


def draw_continuous(results: dict[str, Result], directory: Path, stem: str) -> list[Path]:
    """Figure 2-9: the 2x2 grid of continuous fishing."""
    return [_grid(results, directory / f"{stem}_grid.png",
                  "Continuous fishing u = 1 from the equilibrium (3, 1.4)")]


def draw_window(results: dict[str, Result], directory: Path, stem: str) -> list[Path]:
    """Figures 2-10 (the fishing input) and 2-11 (the 2x2 grid)."""
    first = next(iter(results.values()))
    fig, axes = new_figure(1, 1, (8.0, 3.5))
    ax = axes[0, 0]
    ax.plot(first.time, first["fishing_input.u"], color=COLORS["u"], lw=1.5, label="fishing effort u")
    ax.set_xlabel("time [month]")
    ax.set_ylabel("u [1]")
    ax.set_title("Fishing only on [100, 150) months")
    ax.legend()
    files = [save_figure(fig, directory / f"{stem}_input.png")]
    files.append(_grid(results, directory / f"{stem}_grid.png",
                       "Fishing u = 1 on [100, 150) months, from the equilibrium (3, 1.4)",
                       window=WINDOW))
    return files


SCENARIOS = (
    Scenario("predator_prey", "Predator-prey, report_text, x0 = (6, 2), u = 1, 12 months",
             _report_cases, draw_report, "2-4, 2-5, 2-6"),
    Scenario("fishing_steady", "Start at the equilibrium (3, 1.4), no fishing, 600 months",
             _steady_cases, draw_steady, "2-8"),
    Scenario("fishing_continuous", "Continuous fishing u = 1 from the equilibrium, 4 (v1, v2) cases",
             _continuous_cases, draw_continuous, "2-9"),
    Scenario("fishing_window", "Fishing u = 1 on [100, 150) months from the equilibrium, 4 cases",
             _window_cases, draw_window, "2-10, 2-11"),
)
