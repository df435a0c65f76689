"""Small systems of the project's units that several test modules run."""

from __future__ import annotations

from fmus import fmu_path
from orchestrate import System


def car_system(road: dict, car: dict | None = None, road_first: bool = True) -> System:
    """road_profile -> quarter_car (y_S and dy_S), report set unless ``car`` says otherwise."""
    system = System()
    add_road = lambda: system.add("road_profile", fmu_path("road_profile"), parameters=road)  # noqa: E731
    add_car = lambda: system.add("quarter_car", fmu_path("quarter_car"), parameters=car or {},  # noqa: E731
                                 parameter_set="report")
    for add in ((add_road, add_car) if road_first else (add_car, add_road)):
        add()
    system.connect("road_profile.y_S", "quarter_car.y_S")
    system.connect("road_profile.dy_S", "quarter_car.dy_S")
    return system


def step_road(t_on: float, t_off: float, amplitude: float = 0.1) -> dict:
    """Parameters of a road_profile step of ``amplitude`` [m] from ``t_on`` to ``t_off`` [s]."""
    return {"kind": "step", "amplitude": amplitude, "t_start": t_on, "t_end": t_off}
