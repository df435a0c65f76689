"""The explorer's model: parameter values, input kind, last result; no matplotlib.

:class:`ExplorerModel` holds the state the sliders and radio buttons edit and
re-simulates the coupled system through the FMUs (:func:`orchestrate.simulate`)
whenever a value changes.  The view (:mod:`.view`) and the animation writer
(:mod:`.animation`) only read it, so it can be tested headless.

>>> model = ExplorerModel("quarter_car")            # doctest: +SKIP
>>> model.update("d", 1500.0)                       # doctest: +SKIP
>>> model.result["quarter_car.y_R"]                 # doctest: +SKIP
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from fmus import fmu_path
from fmus.runtime import fishing_input, predator_prey, quarter_car, road_profile
from fmus.runtime.spec import BOOLEAN, INTEGER, REAL, STRING, Variable

from ..errors import OrchestrateError
from ..experiment import Experiment, HoldsExperiment
from ..execution import simulate
from ..results import Result
from ..references import is_reference, split_reference, unknown_instance
from ..structure import System
from ..values import to_fmi
from .setups import Setup, get_setup

#: Runtime model classes, to check a parameter combination before simulating
#: (the very code the FMU runs at initialization).
_MODEL_CLASSES = {
    "quarter_car": quarter_car.QuarterCarModel,
    "predator_prey": predator_prey.PredatorPreyModel,
    "road_profile": road_profile.RoadProfileModel,
    "fishing_input": fishing_input.FishingInputModel,
}

#: Generator parameters that are times: their slider range is [start, stop].
TIME_PARAMETERS = ("t_start", "t_end")


class ExploreError(ValueError):
    """A value the explorer cannot take (out of range, unknown name, refused by a unit)."""


@dataclass(frozen=True)
class Control:
    """One slider: a parameter of an instance and its allowed (finite) range.

    ``choices`` is set for a String parameter shown as a slider over its choices
    (the ISO 8608 class); the slider then moves over the indices ``0 .. n-1``.
    """

    name: str
    instance: str
    variable: Variable
    minimum: float
    maximum: float
    integer: bool = False
    choices: tuple[str, ...] | None = None

    @property
    def unit(self) -> str:
        unit = self.variable.unit or ""
        return "" if unit == "1" else unit

    @property
    def label(self) -> str:
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    @property
    def reference(self) -> str:
        return f"{self.instance}.{self.name}"

    def to_slider(self, value: object) -> float:
        """The slider position of a parameter value."""
        if self.choices is not None:
            return float(self.choices.index(value))
        return float(value)

    def from_slider(self, position: float) -> object:
        """The parameter value of a slider position."""
        if self.choices is not None:
            return self.choices[int(round(position))]
        if self.integer:
            return int(round(position))
        return float(position)

    def check(self, value: object) -> object:
        """Return ``value`` as the parameter's type; raise ExploreError if not allowed."""
        unit = f" {self.unit}" if self.unit else ""
        if self.choices is not None:
            if isinstance(value, str):
                if value not in self.choices:
                    raise ExploreError(f"{self.name} = {value!r} is not one of "
                                       f"{', '.join(self.choices)}")
                return value
        position = _typed(self.name, REAL, value)
        if not self.minimum <= position <= self.maximum:
            raise ExploreError(
                f"{self.name} = {position:g}{unit} is outside its range "
                f"[{self.minimum:g}, {self.maximum:g}]{unit}")
        if self.integer or self.choices is not None:
            _typed(self.name, INTEGER, position)
        return self.from_slider(position)


def _typed(name: str, type_name: str, value: object) -> object:
    """``value`` as FMI type ``type_name`` (:func:`~orchestrate.values.to_fmi`); ExploreError naming ``name``."""
    try:
        return to_fmi(type_name, value)
    except ValueError as error:
        raise ExploreError(f"{name} {error}") from None


def _declared_low(variable: Variable, low: float, high: float) -> float:
    """The lowest allowed slider value: sensible ``low`` clipped to the declared range."""
    if variable.minimum is None:
        return low
    if variable.exclusive_minimum and low <= variable.minimum:
        # the first value above the declared minimum that is still a round number
        return min(high, variable.minimum + max(1e-3 * (high - variable.minimum), 1e-12))
    return max(low, variable.minimum)


def make_control(setup: Setup, instance: str, name: str, value: object,
                 stop_time: float | None = None) -> Control:
    """The control of parameter ``name`` of ``instance``, its range widened to hold ``value``.

    The range is the declared range of the unit's variable intersected with the
    setup's finite bounds; a starting value outside the sensible bounds (but
    inside the declared range) widens them so that it can be shown.
    """
    spec = setup.unit_spec if instance == setup.unit else setup.generator_spec
    variable = spec.variable(name)
    if variable.type == STRING:
        if not variable.choices:
            raise ExploreError(f"{instance}.{name} is a free-text parameter: it has no slider")
        return Control(name, instance, variable, 0.0, float(len(variable.choices) - 1),
                       integer=True, choices=tuple(variable.choices))
    if variable.type == BOOLEAN:
        raise ExploreError(f"{instance}.{name} is a Boolean: it has a switch, not a slider")
    low, high = setup.bounds.get(name, (None, None))
    if name in TIME_PARAMETERS and instance == setup.generator and stop_time is not None:
        low, high = 0.0, float(stop_time)
    if low is None:
        raise ExploreError(f"{instance}.{name} has no slider in the explorer")
    low = _declared_low(variable, float(low), float(high))
    if variable.maximum is not None:
        high = min(float(high), variable.maximum)
    if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
        if variable.check(value) is None:
            low, high = min(low, float(value)), max(high, float(value))
    return Control(name, instance, variable, float(low), float(high),
                   integer=variable.type == INTEGER)


class ExplorerModel(HoldsExperiment):
    """State of the explorer and the simulations behind it.

    Parameters
    ----------
    unit : str
        ``quarter_car`` or ``predator_prey``.
    parameter_set : str, optional
        Named parameter set of the unit (default: the setup's, ``report`` or
        ``report_text``).
    kind : str, optional
        Input kind of the generator (``step``, ``sine``, ``bump``, ``iso8608``;
        ``constant``, ``window``, ``periodic``).
    values : dict, optional
        Further start values: ``name`` or ``instance.name`` -> value, each within
        its slider range (as with :meth:`update`).
    stop_time, step_size, start_time : float, optional
        Experiment (default: the setup's short run, 8 s at 5 ms for the car,
        60 months at 0.1 month for predator-prey).
    algorithm : str, optional
        Master algorithm (default ``breakpoints``).
    output_interval : float, optional
        Recording interval (None: every communication point).
    explorer_defaults : bool
        Start the generator from the explorer's defaults (a fishing window at 20
        months that fits the short run) rather than the FMU's own defaults.
    case_values : dict, optional
        Start values of a scenario case, applied before ``values``: checked only
        against the units' declared ranges (a slider widens to show such a value).
    simulate_now : bool
        Run the first simulation at once (default true).

    Attributes
    ----------
    result : Result or None
        The last simulation.
    update_seconds : float
        Wall time of the last simulation [s].
    """

    def __init__(self, unit: str, parameter_set: str | None = None, kind: str | None = None,
                 values: dict[str, object] | None = None, stop_time: float | None = None,
                 step_size: float | None = None, start_time: float = 0.0,
                 algorithm: str | None = None, output_interval: float | None = None,
                 explorer_defaults: bool = True, case_values: dict[str, object] | None = None,
                 simulate_now: bool = True) -> None:
        self.setup = setup = get_setup(unit)
        self.parameter_set = parameter_set or setup.parameter_set
        try:
            base = setup.unit_spec.parameter_set(self.parameter_set)
        except KeyError as error:
            raise ExploreError(error.args[0]) from None
        experiment = Experiment(float(start_time),
                                float(stop_time if stop_time is not None else setup.stop_time),
                                float(step_size if step_size is not None else setup.step_size),
                                algorithm or setup.algorithm, output_interval=output_interval,
                                time_unit=setup.time_unit)
        try:
            experiment.validate()
        except OrchestrateError as error:
            raise ExploreError(str(error)) from None
        span = experiment.stop_time - experiment.start_time
        if not (math.isfinite(experiment.step_size) and 0 < experiment.step_size <= span):
            raise ExploreError(f"step size {experiment.step_size:g} must be positive and at most "
                               f"the simulated time {span:g}")
        #: What every simulation of the model runs.
        self.experiment = experiment
        self.values: dict[str, dict[str, object]] = {
            setup.unit: {v.name: v.start for v in setup.unit_spec.by_causality("parameter")},
            setup.generator: {v.name: v.start
                              for v in setup.generator_spec.by_causality("parameter")},
        }
        self.values[setup.unit].update(base)
        #: Values set explicitly: they go into the System (the rest are the FMUs'
        #: defaults or the named parameter set).
        self._explicit: dict[str, dict[str, object]] = {setup.unit: {}, setup.generator: {}}
        if explorer_defaults:
            for name, value in setup.generator_defaults.items():
                self._put(setup.generator, name, value)
            self._put(setup.generator, "kind", setup.default_kind)
        for reference, value in (case_values or {}).items():
            instance, name = self._locate(reference)
            self._store(instance, name, value, strict=False)
        for reference, value in (values or {}).items():
            instance, name = self._locate(reference)
            self._store(instance, name, value, strict=True)
        if kind is not None:
            self._set_kind_value(kind)
        self._check_combination()
        self.result: Result | None = None
        self.update_seconds = math.nan
        self.simulations = 0
        #: Name of the scenario case this model reproduces (see :meth:`from_case`).
        self.case_name: str | None = None
        if simulate_now:
            self.simulate()

    @classmethod
    def from_case(cls, case, parameter_set: str | None = None, kind: str | None = None,
                  values: dict[str, object] | None = None, stop_time: float | None = None,
                  step_size: float | None = None, simulate_now: bool = True) -> "ExplorerModel":
        """A model reproducing a scenario Case: its system's values and its experiment.

        The case's system must be one of the explorer's pairs (road_profile ->
        quarter_car or fishing_input -> predator_prey) with instances named after
        their FMUs, as the scenarios name them.  The other arguments override the
        case (as in the constructor).
        """
        system = case.system
        names = set(system.instances)
        for unit in ("quarter_car", "predator_prey"):
            setup = get_setup(unit)
            if {setup.unit, setup.generator} <= names:
                break
        else:
            raise ExploreError(f"case {case.name!r} has instances {', '.join(sorted(names))}: "
                               "the explorer draws road_profile -> quarter_car or "
                               "fishing_input -> predator_prey")
        unit_instance = system.instances[setup.unit]
        generator_instance = system.instances[setup.generator]
        generator_values = dict(generator_instance.parameters)
        if generator_instance.parameter_set:
            generator_values = {
                **setup.generator_spec.parameter_set(generator_instance.parameter_set),
                **generator_values}
        merged = {f"{setup.generator}.{k}": v for k, v in generator_values.items()}
        merged.update({f"{setup.unit}.{k}": v for k, v in unit_instance.parameters.items()})
        model = cls(setup.unit, parameter_set or unit_instance.parameter_set or setup.parameter_set,
                    kind=kind, values=values, case_values=merged,
                    stop_time=case.stop_time if stop_time is None else stop_time,
                    step_size=case.step_size if step_size is None else step_size,
                    start_time=case.start_time, algorithm=case.algorithm,
                    output_interval=case.output_interval, explorer_defaults=False,
                    simulate_now=False)
        model.case_name = case.name
        if simulate_now:
            model.simulate()
        return model

    # -- what there is ------------------------------------------------------------
    @property
    def unit(self) -> str:
        return self.setup.unit

    @property
    def generator(self) -> str:
        return self.setup.generator

    @property
    def kind(self) -> str:
        """The current input kind."""
        return str(self.values[self.generator]["kind"])

    @property
    def kinds(self) -> tuple[str, ...]:
        """The input kinds the explorer offers."""
        return tuple(self.setup.kinds)

    @property
    def fixed_body(self) -> bool:
        """quarter_car: is the body held still (the report's case)?"""
        return bool(self.values[self.unit].get("fixed_body", False))

    def value(self, name: str) -> object:
        """Current value of a parameter (``name`` or ``instance.name``)."""
        instance, name = self._locate(name)
        return self.values[instance][name]

    def controls(self) -> list[Control]:
        """Sliders for the current kind: the unit's parameters, then the generator's."""
        result = [self.control(n) for n in self.setup.unit_controls]
        if self.kind in self.setup.kinds:
            result += [self.control(n) for n in self.setup.kinds[self.kind]]
        return result

    def control(self, name: str) -> Control:
        """The control of one parameter (``name`` or ``instance.name``)."""
        instance, name = self._locate(name)
        return make_control(self.setup, instance, name, self.values[instance][name],
                            self.stop_time)

    def _locate(self, reference: str) -> tuple[str, str]:
        if not isinstance(reference, str):
            raise ExploreError(f"a parameter name is a text, got {reference!r}")
        if is_reference(reference):
            instance, name = split_reference(reference)
            if instance not in self.values:
                raise ExploreError(f"unknown parameter {reference!r}: "
                                   f"{unknown_instance(instance, self.values)}")
            if name not in self.values[instance]:
                raise ExploreError(f"unknown parameter {reference!r}: {instance} has no parameter "
                                   f"{name!r}; its parameters are {', '.join(self.values[instance])}")
            return instance, name
        for instance in (self.unit, self.generator):
            if reference in self.values[instance]:
                return instance, reference
        known = sorted(set(self.values[self.unit]) | set(self.values[self.generator]))
        raise ExploreError(f"unknown parameter {reference!r}; parameters are {', '.join(known)}")

    # -- changing values ------------------------------------------------------------
    def _put(self, instance: str, name: str, value: object) -> None:
        self.values[instance][name] = value
        self._explicit[instance][name] = value

    def _store(self, instance: str, name: str, value: object, strict: bool) -> None:
        """Check and store one value: in the slider range if ``strict``, else the declared one."""
        if name == "kind" and instance == self.generator:
            if strict:
                self._set_kind_value(value)
            else:  # a case may use a kind the explorer has no buttons for (table)
                problem = self.setup.generator_spec.variable("kind").check(value)
                if problem:
                    raise ExploreError(problem)
                self._put(instance, name, value)
            return
        spec = self.setup.unit_spec if instance == self.unit else self.setup.generator_spec
        variable = spec.variable(name)
        if variable.type == BOOLEAN:
            value = _typed(name, BOOLEAN, value)
        else:
            control = None
            if strict:
                try:
                    control = self.control(f"{instance}.{name}")
                except ExploreError:  # no slider (initial states, file names): declared range
                    pass
            if control is not None:
                value = control.check(value)
            else:
                if variable.type == INTEGER:
                    value = _typed(name, INTEGER, value)
                problem = variable.check(value)
                if problem:
                    raise ExploreError(problem)
        self._put(instance, name, value)

    def _set_kind_value(self, kind: object) -> None:
        if kind not in self.setup.kinds:
            raise ExploreError(f"unknown input kind {kind!r} for {self.generator}: choose one of "
                               f"{', '.join(self.setup.kinds)}")
        self._put(self.generator, "kind", kind)

    def _check_combination(self) -> None:
        """Check every parameter with the units' own initialization code (no FMU needed)."""
        for instance in (self.unit, self.generator):
            model = _MODEL_CLASSES[instance]()
            for name, value in self.values[instance].items():
                setattr(model, name, value)
            problems = model.initialize()
            if problems:
                raise ExploreError(f"{instance}: {problems[0]}")

    def _change(self, apply) -> Result:
        saved = {k: dict(v) for k, v in self.values.items()}
        saved_explicit = {k: dict(v) for k, v in self._explicit.items()}
        try:
            apply()
            self._check_combination()
            return self.simulate()
        except (ExploreError, OrchestrateError) as error:
            self.values, self._explicit = saved, saved_explicit
            if isinstance(error, ExploreError):
                raise
            raise ExploreError(str(error).splitlines()[0]) from None

    def update(self, name: str, value: object) -> Result:
        """Set one parameter and re-simulate; return the new result.

        Raises
        ------
        ExploreError (a ValueError)
            Unknown name, value outside the slider range, or a combination a unit
            refuses (``t_end`` before ``t_start``); the model keeps its previous
            values and result.
        """
        instance, name = self._locate(name)
        return self._change(lambda: self._store(instance, name, value, strict=True))

    def set_kind(self, kind: str) -> Result:
        """Switch the generator's input kind and re-simulate."""
        return self._change(lambda: self._set_kind_value(kind))

    # -- simulating -------------------------------------------------------------------
    def system(self) -> System:
        """A new :class:`System` with the current values (what :meth:`simulate` runs)."""
        setup = self.setup
        system = System()
        system.add(setup.generator, fmu_path(setup.generator),
                   parameters=dict(self._explicit[setup.generator]))
        system.add(setup.unit, fmu_path(setup.unit), parameters=dict(self._explicit[setup.unit]),
                   parameter_set=self.parameter_set)
        for source, sink in setup.connections:
            system.connect(source, sink)
        return system

    def simulate(self) -> Result:
        """Simulate the current values through the FMUs; store and return the result."""
        began = time.perf_counter()
        result = simulate(self.system(), progress=False, experiment=self.experiment)
        if len(result.time) < 2:
            raise ExploreError(f"the simulation ended at once: {result.message or result.status}")
        self.update_seconds = time.perf_counter() - began
        self.simulations += 1
        self.result = result
        return result

    def describe(self) -> str:
        """One line: unit, set, input kind and experiment."""
        return (f"{self.unit} ({self.parameter_set}) driven by {self.generator} ({self.kind}), "
                f"{self.experiment_in_words()}")

    def experiment_in_words(self) -> str:
        """The experiment in words: ``8 s at steps of 0.005 s``, ``60 months at ...``."""
        unit = self.setup.time_unit

        def amount(x: float) -> str:
            return f"{x:g} {unit}" + ("s" if unit == "month" and x != 1 else "")

        return (f"{amount(self.stop_time - self.start_time)} at steps of "
                f"{amount(self.step_size)}")
