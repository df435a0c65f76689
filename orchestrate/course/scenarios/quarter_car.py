"""Quarter-car scenarios: the report's step road (Figures 1-4, 1-5) and sine road (1-7)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING


from fmus import fmu_path
from fmus.runtime import road_profile

from ...results import Result
from ..studies.colors import COLORS
from ...structure import System
from ...case import Case
from . import Scenario, start_value, study_case
from .drawing import legend_outside, new_figure, save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

STEP_SIZE = 1e-3  # s
STOP_TIME = 8.0  # s


def road_and_car(road: dict[str, object], parameter_set: str = "report",
                 car: dict[str, object] | None = None) -> System:
    """road_profile -> quarter_car, connecting the road height and its rate.

    Parameters
    ----------
    road : dict
        Parameters of the road_profile instance (``kind``, ``amplitude``, ...).
    parameter_set : str
        Named parameter set of the quarter car.
    car : dict, optional
        Further quarter-car parameters.
    """
    system = System()
    system.add("road_profile", fmu_path("road_profile"), parameters=road)
    system.add("quarter_car", fmu_path("quarter_car"), parameters=car or {},
               parameter_set=parameter_set)
    system.connect("road_profile.y_S", "quarter_car.y_S")
    system.connect("road_profile.dy_S", "quarter_car.dy_S")
    return system


def _step_cases() -> list[Case]:
    road = {"kind": "step", "amplitude": 0.1, "t_start": 1.0, "t_end": 4.0}
    return [study_case("report", road_and_car(road), 0.0, STOP_TIME, STEP_SIZE,
                 label="report set, fixed body, 0.1 m step on [1, 4) s")]


def _sine_cases() -> list[Case]:
    road = {"kind": "sine", "amplitude": 0.05, "frequency": 1.0, "t_start": 0.0}
    return [study_case("report", road_and_car(road), 0.0, STOP_TIME, STEP_SIZE,
                 label="report set, fixed body, sine road")]


def _two_mass_cases() -> list[Case]:
    road = {"kind": "step", "amplitude": 0.1, "t_start": 1.0, "t_end": 4.0}
    return [study_case(name, road_and_car(road, name), 0.0, STOP_TIME, STEP_SIZE, label=f"{name}, two masses")
            for name in ("report_two_mass", "passenger_car")]


def _road_and_tyre(ax, result: Result, title: str) -> None:
    ax.plot(result.time, result["road_profile.y_S"], color=COLORS["y_S"], lw=1.4, label="road y_S")
    ax.plot(result.time, result["quarter_car.y_R"], color=COLORS["y_R"], lw=1.4, label="tyre path y_R")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("height [m]")
    ax.set_title(title)
    legend_outside(ax)


def draw_step(results: dict[str, Result], directory: Path, stem: str) -> list[Path]:
    """Figures 1-4 (road and tyre path) and 1-5 (tyre velocity)."""
    result = results["report"]
    fig, axes = new_figure()
    _road_and_tyre(axes[0, 0], result, "Quarter car on a 0.1 m step road (report set, fixed body)")
    steady = result["quarter_car.y_R"][(result.time > 3.0) & (result.time < 4.0)].mean()
    axes[0, 0].annotate(f"steady offset: y_R = {steady:.4f} m\n(c_R/(c_A+c_R) of the step)",
                        xy=(3.5, steady), xytext=(4.6, 0.06), arrowprops={"arrowstyle": "->"})
    files = [save_figure(fig, directory / f"{stem}_road_and_tyre.png")]
    fig, axes = new_figure()
    ax = axes[0, 0]
    ax.plot(result.time, result["quarter_car.v_R"], color=COLORS["v_R"], lw=1.4, label="tyre velocity v_R")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("velocity [m/s]")
    ax.set_title("Vertical velocity of the tyre on the step road")
    ax.legend()
    files.append(save_figure(fig, directory / f"{stem}_tyre_velocity.png"))
    return files


def sine_road(result: Result) -> tuple[float, float]:
    """Amplitude [m] and frequency [Hz] of the sine road that gave ``result``."""
    return tuple(float(start_value(result, f"road_profile.{name}",
                                   road_profile.SPEC.variable(name).start))
                 for name in ("amplitude", "frequency"))


def sine_figure(result: Result) -> Figure:
    """Road and tyre path on a sine road, its amplitude and frequency in the title."""
    amplitude, frequency = sine_road(result)
    fig, axes = new_figure(1, 1, (9.0, 5.0))
    _road_and_tyre(axes[0, 0], result,
                   f"Quarter car (report set) on a sine road y_S = {amplitude:g} m · "
                   f"sin(2π · {frequency:g} Hz · t)")
    return fig


def draw_sine(results: dict[str, Result], directory: Path, stem: str) -> list[Path]:
    """Figure 1-7: road and tyre path on a sine road."""
    return [save_figure(sine_figure(results["report"]), directory / f"{stem}_road_and_tyre.png")]


def draw_two_mass(results: dict[str, Result], directory: Path, stem: str) -> list[Path]:
    """Body and wheel travel and body acceleration of the two-mass sets on the step road."""
    fig, axes = new_figure(2, len(results), (11.0, 6.5), sharex=True)
    for column, (name, result) in enumerate(results.items()):
        top, bottom = axes[0, column], axes[1, column]
        for var, label in (("road_profile.y_S", "road y_S"), ("quarter_car.y_R", "wheel y_R"),
                           ("quarter_car.y_A", "body y_A")):
            top.plot(result.time, result[var], color=COLORS[var.split(".")[1]], label=label)
        top.set_title(f"{name}: travel")
        top.set_ylabel("height [m]")
        top.legend(fontsize=8)
        bottom.plot(result.time, result["quarter_car.a_A"], color=COLORS["a_A"], label="body a_A")
        bottom.set_title(f"{name}: body acceleration")
        bottom.set_ylabel("acceleration [m/s²]")
        bottom.set_xlabel("time [s]")
    return [save_figure(fig, directory / f"{stem}_travel_and_acceleration.png")]


SCENARIOS = (
    Scenario("quarter_car_step", "Quarter car, report set (fixed body), 0.1 m step road, 8 s",
             _step_cases, draw_step, "1-4, 1-5"),
    Scenario("quarter_car_sine", "Quarter car, report set, sine road (set road_profile.amplitude/frequency)",
             _sine_cases, draw_sine, "1-7"),
    Scenario("quarter_car_two_mass", "Quarter car with body mass (report_two_mass, passenger_car), step road",
             _two_mass_cases, draw_two_mass, "(beyond the report)"),
)
