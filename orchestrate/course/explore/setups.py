"""What the explorer shows of each unit: its generator, controls, input kinds and plots.

A :class:`Setup` pairs a unit with the generator that drives it (road_profile ->
quarter_car, fishing_input -> predator_prey) and lists:

* the controls (sliders) of the unit and, per input kind, of the generator;
* *sensible* slider bounds: the slider range is the unit's declared range
  (``Variable.minimum``/``maximum``, from the runtime SPEC the FMU is built from)
  intersected with these finite bounds, so a slider can never reach a value the
  FMU would refuse;
* the live plots (result columns per axes);
* the default experiment: short and coarse enough to re-simulate in well under a
  second per slider move.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from fmus.runtime import fishing_input, predator_prey, quarter_car, road_profile
from fmus.runtime.spec import UnitSpec

from ...experiment import Experiment


@dataclass(frozen=True)
class Plot:
    """One live plot: a title, a y label and the result columns it draws."""

    title: str
    ylabel: str
    columns: tuple[tuple[str, str], ...]  # (column, legend label)


@dataclass(frozen=True)
class Setup:
    """The explorer's view of one unit and its input generator.

    Attributes
    ----------
    unit, generator : str
        Instance (and FMU) names, e.g. ``quarter_car`` and ``road_profile``.
    unit_spec, generator_spec : UnitSpec
        The units' declarations (ranges, units, descriptions).
    connections : tuple of (source, sink)
        ``instance.variable`` pairs.
    parameter_set : str
        Default named parameter set of the unit.
    unit_controls : tuple of str
        Unit parameters shown as sliders.
    kinds : dict
        Input kind -> generator parameters shown as sliders for that kind.
    kind_labels : dict
        Input kind -> label of the radio button.
    bounds : dict
        Parameter name -> (low, high): finite slider bounds, intersected with the
        declared range.
    generator_defaults : dict
        Generator parameters the explorer starts from (besides the FMU's defaults).
    stop_time, step_size : float
        Default experiment (model time unit).
    algorithm : str
        Master algorithm.
    plots : tuple of Plot
        Live plots.
    """

    unit: str
    generator: str
    unit_spec: UnitSpec
    generator_spec: UnitSpec
    connections: tuple[tuple[str, str], ...]
    parameter_set: str
    unit_controls: tuple[str, ...]
    kinds: dict[str, tuple[str, ...]]
    kind_labels: dict[str, str]
    bounds: dict[str, tuple[float, float]]
    generator_defaults: dict[str, object] = field(default_factory=dict)
    default_kind: str = ""
    stop_time: float = 8.0
    step_size: float = 0.005
    algorithm: str = "breakpoints"
    plots: tuple[Plot, ...] = ()

    @property
    def time_unit(self) -> str:
        """The unit the unit's independent variable ``time`` counts in (its FMU declares it)."""
        return self.unit_spec.time_unit

    @property
    def experiment(self) -> Experiment:
        """The default experiment: from 0 to ``stop_time`` at ``step_size`` with ``algorithm``."""
        return Experiment(0.0, self.stop_time, self.step_size, self.algorithm,
                          time_unit=self.time_unit)


QUARTER_CAR = Setup(
    unit="quarter_car",
    generator="road_profile",
    unit_spec=quarter_car.SPEC,
    generator_spec=road_profile.SPEC,
    connections=(("road_profile.y_S", "quarter_car.y_S"),
                 ("road_profile.dy_S", "quarter_car.dy_S")),
    parameter_set="report",
    unit_controls=("m_A", "m_R", "c_A", "c_R", "d"),
    kinds={
        "step": ("amplitude", "t_start", "t_end"),
        "sine": ("amplitude", "frequency", "t_start"),
        "bump": ("amplitude", "bump_length", "speed", "t_start"),
        "iso8608": ("iso_class", "speed", "seed"),
    },
    kind_labels={"step": "step", "sine": "sine", "bump": "bump", "iso8608": "ISO 8608 road"},
    bounds={
        "m_A": (50.0, 1000.0), "m_R": (10.0, 200.0), "c_A": (500.0, 50000.0),
        "c_R": (5000.0, 400000.0), "d": (0.0, 10000.0),
        "amplitude": (-0.25, 0.25), "t_start": (0.0, 8.0), "t_end": (0.0, 8.0),
        "frequency": (0.1, 10.0), "bump_length": (0.2, 10.0), "speed": (1.0, 40.0),
        "seed": (0, 100),
    },
    default_kind="step",
    stop_time=8.0,
    step_size=0.005,
    algorithm="breakpoints",
    plots=(
        Plot("Road and tyre path (report Fig. 1-4)", "displacement [m]",
             (("road_profile.y_S", "road y_S"), ("quarter_car.y_R", "tyre path y_R"),
              ("quarter_car.y_A", "body y_A"))),
        Plot("Velocities (report Fig. 1-5)", "velocity [m/s]",
             (("quarter_car.v_R", "tyre v_R"), ("quarter_car.v_A", "body v_A"))),
    ),
)

PREDATOR_PREY = Setup(
    unit="predator_prey",
    generator="fishing_input",
    unit_spec=predator_prey.SPEC,
    generator_spec=fishing_input.SPEC,
    connections=(("fishing_input.u", "predator_prey.u"),),
    parameter_set="report_text",
    unit_controls=("a1", "b1", "c1", "b2", "c2", "v1", "v2", "x1_0", "x2_0"),
    kinds={
        "constant": ("value",),
        "window": ("value", "t_start", "t_end"),
        "periodic": ("value", "t_start", "period", "duty"),
    },
    kind_labels={"constant": "constant", "window": "window", "periodic": "periodic"},
    bounds={
        "a1": (0.0, 5.0), "b1": (0.0, 3.0), "c1": (0.0, 2.0), "b2": (0.0, 3.0), "c2": (0.0, 6.0),
        "v1": (0.0, 0.5), "v2": (0.0, 0.5), "x1_0": (0.0, 15.0), "x2_0": (0.0, 10.0),
        "value": (0.0, 5.0), "t_start": (0.0, 60.0), "t_end": (0.0, 60.0),
        "period": (1.0, 30.0), "duty": (0.05, 1.0),
    },
    # The report's window [100, 150) months lies beyond the explorer's short run:
    # the explorer starts its window and periodic schedules at 20 months instead.
    generator_defaults={"t_start": 20.0, "t_end": 30.0},
    default_kind="window",
    stop_time=60.0,
    step_size=0.1,
    algorithm="breakpoints",
    plots=(
        Plot("Populations (report Fig. 2-4)", "population [thousand]",
             (("predator_prey.x1", "prey x1"), ("predator_prey.x2", "predators x2"))),
        Plot("Fishing effort", "u [1]", (("fishing_input.u", "fishing u"),)),
    ),
)

SETUPS: dict[str, Setup] = {s.unit: s for s in (QUARTER_CAR, PREDATOR_PREY)}


def get_setup(unit: str) -> Setup:
    """The setup of ``quarter_car`` or ``predator_prey``; ValueError naming the known ones."""
    try:
        return SETUPS[unit]
    except KeyError:
        raise ValueError(f"unknown unit {unit!r}: explore one of {', '.join(SETUPS)}") from None
