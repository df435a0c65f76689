"""The explorer's model: parameter values, input kind, last result; no matplotlib.

* :class:`Control`: one slider, a parameter and its allowed range;
* :class:`ExplorerParameters`: the values of the unit and its generator that the
  sliders and radio buttons edit, checked as the units check them;
* :class:`ExplorerModel`: what the view and the animation writer read: the
  parameters, the experiment (:func:`.simulation.explorer_experiment`) and the
  last result, re-simulated through the FMUs (:class:`.simulation.Simulator`)
  whenever a value changes.  The view (:mod:`.view`) and the animation writer
  (:mod:`.animation`) only read it, so it can be tested headless.

>>> model = ExplorerModel("quarter_car")            # doctest: +SKIP
>>> model.update("d", 1500.0)                       # doctest: +SKIP
>>> model.result["quarter_car.y_R"]                 # doctest: +SKIP
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from fmus import fmu_path
from fmus.runtime.slaves import SLAVES
from fmus.runtime.spec import BOOLEAN, INTEGER, REAL, STRING, Variable

from ...errors import OrchestrateError
from ...case import Case
from ...experiment import Experiment
from ...results import Result
from ...references import is_reference, split_reference, unknown_instance
from ...structure import System
from ...values import to_fmi
from .errors import ExploreError
from .setups import Setup, get_setup
from .simulation import Simulator, explorer_experiment


#: Runtime model classes, to check a parameter combination before simulating
#: (the very code the FMU runs at initialization).
_MODEL_CLASSES = {name: slave.MODEL for name, slave in SLAVES.items()}

#: Generator parameters that are times: their slider range is [start, stop].
TIME_PARAMETERS = ("t_start", "t_end")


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


class ExplorerParameters:
    """The parameter values of a unit and its generator: what the sliders and buttons edit.

    Starts from the FMUs' start values and the unit's named parameter set; the
    values set on top of them (:meth:`store`) are the ones :meth:`system` passes
    on.

    Parameters
    ----------
    setup : Setup
        The unit and its generator.
    parameter_set : str, optional
        Named parameter set of the unit (default: the setup's, ``report`` or
        ``report_text``).
    stop_time : float, optional
        End of the simulated time [time unit]: the range of the generator's
        time parameters (``t_start``, ``t_end``).

    Attributes
    ----------
    values : dict
        Instance -> parameter name -> current value.
    """

    def __init__(self, setup: Setup, parameter_set: str | None = None,
                 stop_time: float | None = None) -> None:
        self.setup = setup
        self.parameter_set = parameter_set or setup.parameter_set
        self.stop_time = stop_time
        try:
            base = setup.unit_spec.parameter_set(self.parameter_set)
        except KeyError as error:
            raise ExploreError(error.args[0]) from None
        self.values: dict[str, dict[str, object]] = {
            setup.unit: {v.name: v.start for v in setup.unit_spec.by_causality("parameter")},
            setup.generator: {v.name: v.start
                              for v in setup.generator_spec.by_causality("parameter")},
        }
        self.values[setup.unit].update(base)
        #: Values set explicitly: they go into the System (the rest are the FMUs'
        #: defaults or the named parameter set).
        self._explicit: dict[str, dict[str, object]] = {setup.unit: {}, setup.generator: {}}

    def take_explorer_defaults(self) -> None:
        """Start the generator from the explorer's defaults rather than the FMU's own.

        For predator-prey, a fishing window at 20 months that fits the short run.
        """
        for name, value in self.setup.generator_defaults.items():
            self._put(self.setup.generator, name, value)
        self._put(self.setup.generator, "kind", self.setup.default_kind)

    def apply(self, values: Mapping[str, object], strict: bool) -> None:
        """Check and store values ``name`` or ``instance.name`` -> value (see :meth:`store`)."""
        for reference, value in values.items():
            instance, name = self.locate(reference)
            self.store(instance, name, value, strict=strict)

    def copy(self) -> "ExplorerParameters":
        """An independent copy (to return to if a change is refused)."""
        twin = copy.copy(self)
        twin.values = {k: dict(v) for k, v in self.values.items()}
        twin._explicit = {k: dict(v) for k, v in self._explicit.items()}
        return twin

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
    def fixed_body(self) -> bool:
        """quarter_car: is the body held still (the report's case)?"""
        return bool(self.values[self.unit].get("fixed_body", False))

    def value(self, name: str) -> object:
        """Current value of a parameter (``name`` or ``instance.name``)."""
        instance, name = self.locate(name)
        return self.values[instance][name]

    def controls(self) -> list[Control]:
        """Sliders for the current kind: the unit's parameters, then the generator's."""
        result = [self.control(n) for n in self.setup.unit_controls]
        if self.kind in self.setup.kinds:
            result += [self.control(n) for n in self.setup.kinds[self.kind]]
        return result

    def control(self, name: str) -> Control:
        """The control of one parameter (``name`` or ``instance.name``)."""
        instance, name = self.locate(name)
        return make_control(self.setup, instance, name, self.values[instance][name],
                            self.stop_time)

    def locate(self, reference: str) -> tuple[str, str]:
        """(instance, name) of a parameter given as ``name`` or ``instance.name``."""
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

    def store(self, instance: str, name: str, value: object, strict: bool) -> None:
        """Check and store one value: in the slider range if ``strict``, else the declared one."""
        if name == "kind" and instance == self.generator:
            if strict:
                self.set_kind(value)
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

    def set_kind(self, kind: object) -> None:
        """Switch the generator's input kind to one the explorer offers."""
        if kind not in self.setup.kinds:
            raise ExploreError(f"unknown input kind {kind!r} for {self.generator}: choose one of "
                               f"{', '.join(self.setup.kinds)}")
        self._put(self.generator, "kind", kind)

    def check_combination(self) -> None:
        """Check every parameter with the units' own initialization code (no FMU needed)."""
        for instance in (self.unit, self.generator):
            model = _MODEL_CLASSES[instance]()
            for name, value in self.values[instance].items():
                setattr(model, name, value)
            problems = model.initialize()
            if problems:
                raise ExploreError(f"{instance}: {problems[0]}")

    def system(self) -> System:
        """A new :class:`System` of the generator driving the unit, with these values."""
        setup = self.setup
        system = System()
        system.add(setup.generator, fmu_path(setup.generator),
                   parameters=dict(self._explicit[setup.generator]))
        system.add(setup.unit, fmu_path(setup.unit), parameters=dict(self._explicit[setup.unit]),
                   parameter_set=self.parameter_set)
        for source, sink in setup.connections:
            system.connect(source, sink)
        return system


class _ParameterViews:
    """Read-only views of a ``parameters`` and a ``simulator`` attribute, for the view and drawing."""

    parameters: ExplorerParameters
    simulator: Simulator
    unit = property(lambda self: self.parameters.unit, doc="The unit's instance name.")
    generator = property(lambda self: self.parameters.generator, doc="The generator's instance name.")
    parameter_set = property(lambda self: self.parameters.parameter_set,
                             doc="The unit's named parameter set.")
    values = property(lambda self: self.parameters.values,
                      doc="Instance -> parameter name -> current value.")
    kind = property(lambda self: self.parameters.kind, doc="The current input kind.")
    fixed_body = property(lambda self: self.parameters.fixed_body,
                          doc="quarter_car: is the body held still (the report's case)?")
    result = property(lambda self: self.simulator.result, doc="The last simulation (or None).")
    update_seconds = property(lambda self: self.simulator.update_seconds,
                              doc="Wall time of the last simulation [s].")
    simulations = property(lambda self: self.simulator.simulations,
                           doc="How many simulations have run.")


class ExplorerModel(_ParameterViews):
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
    experiment : Experiment, optional
        What every simulation runs (default: the setup's short run, 8 s at 5 ms
        for the car, 60 months at 0.1 month for predator-prey, with
        ``breakpoints``); unset times come from the setup (see
        :func:`~.simulation.explorer_experiment`).
    case_values : dict, optional
        Start values of a scenario case, applied before ``values`` and instead
        of the explorer's defaults for the generator (a fishing window at 20
        months that fits the short run): checked only against the units'
        declared ranges (a slider widens to show such a value).
    simulate_now : bool
        Run the first simulation at once (default true).

    Attributes
    ----------
    parameters : ExplorerParameters
        The values the sliders and buttons edit.
    simulator : Simulator
        The simulations run, the last result and its wall time.
    case_name : str or None
        Name of the scenario case this model reproduces (see :meth:`from_case`).
    """

    def __init__(self, unit: str, parameter_set: str | None = None, kind: str | None = None,
                 values: Mapping[str, object] | None = None, experiment: Experiment | None = None,
                 case_values: Mapping[str, object] | None = None,
                 simulate_now: bool = True) -> None:
        self.setup = get_setup(unit)
        #: What every simulation of the model runs.
        self.experiment = explorer_experiment(self.setup, experiment)
        self.parameters = ExplorerParameters(self.setup, parameter_set, self.experiment.stop_time)
        if case_values is None:
            self.parameters.take_explorer_defaults()
        else:
            self.parameters.apply(case_values, strict=False)
        self.parameters.apply(values or {}, strict=True)
        if kind is not None:
            self.parameters.set_kind(kind)
        self.parameters.check_combination()
        self.simulator = Simulator()
        self.case_name: str | None = None
        if simulate_now:
            self.simulate()

    @classmethod
    def from_case(cls, case: Case, parameter_set: str | None = None, kind: str | None = None,
                  values: Mapping[str, object] | None = None, experiment: Experiment | None = None,
                  simulate_now: bool = True) -> "ExplorerModel":
        """A model reproducing a scenario Case: its system's values and its experiment.

        The case's system must be one of the explorer's pairs (road_profile ->
        quarter_car or fishing_input -> predator_prey) with instances named after
        their FMUs, as the scenarios name them.  The other arguments override the
        case (as in the constructor; ``experiment`` defaults to the case's).
        """
        setup = _setup_of(case)
        unit_instance = case.system.instances[setup.unit]
        model = cls(setup.unit, parameter_set or unit_instance.parameter_set or setup.parameter_set,
                    kind=kind, values=values, case_values=_case_values(setup, case.system),
                    experiment=case.experiment if experiment is None else experiment,
                    simulate_now=False)
        model.case_name = case.name
        if simulate_now:
            model.simulate()
        return model

    # -- what there is ------------------------------------------------------------
    @property
    def kinds(self) -> tuple[str, ...]:
        """The input kinds the explorer offers."""
        return tuple(self.setup.kinds)

    def value(self, name: str) -> object:
        """Current value of a parameter (``name`` or ``instance.name``)."""
        return self.parameters.value(name)

    def controls(self) -> list[Control]:
        """Sliders for the current kind: the unit's parameters, then the generator's."""
        return self.parameters.controls()

    def control(self, name: str) -> Control:
        """The control of one parameter (``name`` or ``instance.name``)."""
        return self.parameters.control(name)

    # -- changing values ------------------------------------------------------------
    def _change(self, apply: Callable[[ExplorerParameters], None]) -> Result:
        saved = self.parameters.copy()
        try:
            apply(self.parameters)
            self.parameters.check_combination()
            return self.simulate()
        except (ExploreError, OrchestrateError) as error:
            self.parameters = saved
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
        instance, name = self.parameters.locate(name)
        return self._change(lambda parameters: parameters.store(instance, name, value, strict=True))

    def set_kind(self, kind: str) -> Result:
        """Switch the generator's input kind and re-simulate."""
        return self._change(lambda parameters: parameters.set_kind(kind))

    # -- simulating -------------------------------------------------------------------
    def system(self) -> System:
        """A new :class:`System` with the current values (what :meth:`simulate` runs)."""
        return self.parameters.system()

    def case(self) -> Case:
        """The current values and the experiment as a :class:`~orchestrate.case.Case`."""
        return Case(self.system(), self.experiment, name=self.case_name or self.unit)

    def simulate(self) -> Result:
        """Simulate the current values through the FMUs; store and return the result."""
        return self.simulator.run(self.case())

    def describe(self) -> str:
        """One line: unit, set, input kind and experiment."""
        return (f"{self.unit} ({self.parameter_set}) driven by {self.generator} ({self.kind}), "
                f"{self.experiment_in_words()}")

    def experiment_in_words(self) -> str:
        """The experiment in words: ``8 s at steps of 0.005 s``, ``60 months at ...``."""
        unit = self.setup.time_unit

        def amount(x: float) -> str:
            return f"{x:g} {unit}" + ("s" if unit == "month" and x != 1 else "")

        experiment = self.experiment
        return (f"{amount(experiment.stop_time - experiment.start_time)} at steps of "
                f"{amount(experiment.step_size)}")


def _setup_of(case: Case) -> Setup:
    """The setup whose unit and generator the case's system holds, by instance name."""
    names = set(case.system.instances)
    for unit in ("quarter_car", "predator_prey"):
        setup = get_setup(unit)
        if {setup.unit, setup.generator} <= names:
            return setup
    raise ExploreError(f"case {case.name!r} has instances {', '.join(sorted(names))}: "
                       "the explorer draws road_profile -> quarter_car or "
                       "fishing_input -> predator_prey")


def _case_values(setup: Setup, system: System) -> dict[str, object]:
    """``instance.name`` -> value of the case's generator (its set expanded) and unit."""
    unit_instance = system.instances[setup.unit]
    generator_instance = system.instances[setup.generator]
    generator_values = dict(generator_instance.parameters)
    if generator_instance.parameter_set:
        generator_values = {
            **setup.generator_spec.parameter_set(generator_instance.parameter_set),
            **generator_values}
    merged = {f"{setup.generator}.{k}": v for k, v in generator_values.items()}
    merged.update({f"{setup.unit}.{k}": v for k, v in unit_instance.parameters.items()})
    return merged
