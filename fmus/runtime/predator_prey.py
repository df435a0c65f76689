"""Predator-prey (Lotka-Volterra) model with fishing: equations, parameter sets, model.

Equations (time in months, populations in thousands)::

    x1' = a1 x1 (1 - x1/K) - b1 x1 x2 - c1 x1 - v1 u      (prey; the factor with K
    x2' = b2 x1 x2 - c2 x2 - v2 u                            only when K > 0)

Zero is absorbing: a species that reaches zero stays extinct and is no longer
harvested.  The crossing is located inside the step and its time is an output
(with FMI 3 early return the step ends there).
For u = 0 and no carrying capacity the first integral

    V = b2 x1 - c2 ln x1 + b1 x2 - (a1 - c1) ln x2

is constant along every orbit.  Past ``max_population`` the unit ends the
simulation (the prey grows without bound once the predators are gone).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from .model import Affine, UnitModel
from .ode import DormandPrince, StepFailure, TooManySteps
from .spec import BOOLEAN, UnitSpec, Variable, independent_time

_TEXT = {
    "a1": 1.5, "b1": 1.0, "c1": 0.1, "b2": 1.0, "c2": 3.0, "v1": 0.01, "v2": 0.02,
    "x1_0": 6.0, "x2_0": 2.0,
}
PARAMETER_SETS: dict[str, dict[str, object]] = {
    "report_text": _TEXT,
    "report_table": {**_TEXT, "b1": 0.1, "c1": 1.0},
}


def _rate(name: str, value: float, unit: str, description: str) -> Variable:
    return Variable(name, "parameter", start=value, unit=unit, minimum=0.0, description=description)


SPEC = UnitSpec(
    name="predator_prey",
    description="Lotka-Volterra predator-prey model with fishing",
    variables=(
        _rate("a1", _TEXT["a1"], "1/month", "Prey birth rate"),
        _rate("b1", _TEXT["b1"], "1/(thousand.month)", "Prey death rate by predators"),
        _rate("c1", _TEXT["c1"], "1/month", "Prey natural death rate"),
        _rate("b2", _TEXT["b2"], "1/(thousand.month)", "Predator birth rate per prey"),
        _rate("c2", _TEXT["c2"], "1/month", "Predator natural death rate"),
        _rate("v1", _TEXT["v1"], "thousand/month", "Prey fishing rate per unit effort"),
        _rate("v2", _TEXT["v2"], "thousand/month", "Predator fishing rate per unit effort"),
        _rate("x1_0", _TEXT["x1_0"], "thousand", "Initial prey population"),
        _rate("x2_0", _TEXT["x2_0"], "thousand", "Initial predator population"),
        _rate("K", 0.0, "thousand", "Prey carrying capacity (0: none)"),
        Variable("max_population", "parameter", start=1.0e6, unit="thousand", minimum=0.0,
                 exclusive_minimum=True,
                 description="Population above which the simulation ends"),
        Variable("rtol", "parameter", start=1e-11, unit="1", minimum=1e-14, maximum=1e-3,
                 description="Relative tolerance of the internal integrator"),
        Variable("atol", "parameter", start=1e-12, unit="thousand", minimum=0.0,
                 exclusive_minimum=True, description="Absolute tolerance of the internal integrator"),
        Variable("u", "input", start=0.0, unit="1", description="Fishing effort"),
        Variable("x1", "output", unit="thousand", description="Prey population"),
        Variable("x2", "output", unit="thousand", description="Predator population"),
        Variable("dx1", "output", unit="thousand/month", depends_on=("u",),
                 description="Prey growth rate"),
        Variable("dx2", "output", unit="thousand/month", depends_on=("u",),
                 description="Predator growth rate"),
        Variable("prey_extinct", "output", type=BOOLEAN, description="Prey population reached zero"),
        Variable("predator_extinct", "output", type=BOOLEAN,
                 description="Predator population reached zero"),
        Variable("t_prey_extinct", "output", unit="month",
                 description="Time the prey died out (-1 while it lives)"),
        Variable("t_predator_extinct", "output", unit="month",
                 description="Time the predators died out (-1 while they live)"),
        Variable("V", "output", unit="1/month",
                 description="First integral b2 x1 - c2 ln x1 + b1 x2 - (a1 - c1) ln x2 "
                             "(0 once a species is extinct)"),
        independent_time("month"),
    ),
    parameter_sets=PARAMETER_SETS,
    start_time=0.0,
    stop_time=12.0,
    step_size=0.01,
    returns_early=True,
)


def rates(u: float, p: dict[str, float],
          alive: tuple[bool, bool] | list[bool] = (True, True)) -> Callable[[float, list[float]], list[float]]:
    """The growth rates as a function of the populations, for fixed u, p and alive.

    The parameters are looked up once here, not at every evaluation: the
    integrator calls the returned function six times per internal step.

    Parameters
    ----------
    u : float
        Fishing effort [1].
    p : dict
        Rates ``a1, c1, c2`` [1/month], ``b1, b2`` [1/(thousand month)],
        ``v1, v2`` [thousand/month] and carrying capacity ``K`` [thousand] (0: none).
    alive : tuple of bool
        Which species still live; an extinct species does not change.

    Returns
    -------
    callable
        ``f(t, [x1, x2])`` -> ``[dx1, dx2]`` [thousand/month] of populations
        [thousand] (the model is autonomous: t [month] is not used).
    """
    a1, b1, c1, b2, c2 = p["a1"], p["b1"], p["c1"], p["b2"], p["c2"]
    harvest1, harvest2 = p["v1"] * u, p["v2"] * u
    K = p.get("K", 0.0)
    prey_alive, predator_alive = alive[0], alive[1]

    if K == 0.0 and prey_alive and predator_alive:  # the common case, in fewer operations
        def coexisting(_t: float, x: list[float]) -> list[float]:
            x1, x2 = x  # a1 x1 is a1 x1 * 1.0 exactly: the same bits as below
            return [a1 * x1 - b1 * x1 * x2 - c1 * x1 - harvest1, b2 * x1 * x2 - c2 * x2 - harvest2]

        return coexisting

    def f(_t: float, x: list[float]) -> list[float]:
        x1, x2 = x
        logistic = 1.0 - x1 / K if K > 0.0 else 1.0
        dx1 = a1 * x1 * logistic - b1 * x1 * x2 - c1 * x1 - harvest1
        dx2 = b2 * x1 * x2 - c2 * x2 - harvest2
        return [dx1 if prey_alive else 0.0, dx2 if predator_alive else 0.0]

    return f


def derivatives(x: list[float], u: float, p: dict[str, float],
                alive: tuple[bool, bool] | list[bool] = (True, True)) -> list[float]:
    """Growth rates [thousand/month] of prey and predator.

    Parameters
    ----------
    x : list of float
        ``[x1, x2]`` populations [thousand].
    u, p, alive
        Fishing effort [1], parameters and living species, as for :func:`rates`.
    """
    return rates(u, p, alive)(0.0, x)


def first_integral(x1: float, x2: float, p: dict[str, float]) -> float:
    """First integral V [1/month] of the unforced model (constant along orbits when u = 0)."""
    return (p["b2"] * x1 - p["c2"] * math.log(x1)
            + p["b1"] * x2 - (p["a1"] - p["c1"]) * math.log(x2))


def coexistence_equilibrium(p: dict[str, float]) -> tuple[float, float]:
    """Coexistence point (c2/b2, (a1 - c1)/b1) [thousand] of the unforced model without K."""
    return p["c2"] / p["b2"], (p["a1"] - p["c1"]) / p["b1"]


class PredatorPreyModel(UnitModel):
    """The predator-prey model as a stepping model: FMI variables are its attributes."""

    SPEC = SPEC
    STATE = ("x", "alive", "t_extinct", "h_next")

    def reset_state(self) -> None:
        """Set the state from the initial-population parameters."""
        self.x = [float(self.x1_0), float(self.x2_0)]
        self.alive = [self.x[0] > 0.0, self.x[1] > 0.0]
        self.t_extinct = [-1.0 if a else 0.0 for a in self.alive]
        self.h_next = 0.0  # internal step to try next; 0: let the integrator choose
        self.after_restore()

    def after_restore(self) -> None:
        self._p = self.parameters()
        self._solver = DormandPrince(self.rtol, self.atol)
        self._feedthrough: dict[tuple[bool, bool], tuple] = {}  # by alive
        self._rates_made_for: tuple | None = None  # (u, alive) of the cached :func:`rates`

    def _rates(self) -> Callable[[float, list[float]], list[float]]:
        """:func:`rates` at the current input and living species (made again only when
        either changed)."""
        u = self.u
        key = (u, math.copysign(1.0, u), self.alive)  # the sign too: -0.0 == 0.0
        if key != self._rates_made_for:
            self._rates_made_for, self._rates_now = key, rates(u, self._p, self.alive)
        return self._rates_now

    def _unfished(self) -> tuple[Callable[[float, list[float]], list[float]], float, float]:
        """:func:`rates` at u = 0 and the gains d(dx1)/du, d(dx2)/du [thousand/month] for the
        species alive now (made once per alive pair)."""
        alive = (self.alive[0], self.alive[1])
        found = self._feedthrough.get(alive)
        if found is None:
            p = self._p
            found = self._feedthrough[alive] = (rates(0.0, p, alive), -p["v1"] if alive[0] else 0.0,
                                                -p["v2"] if alive[1] else 0.0)
        return found

    def check(self) -> list[str]:
        largest = max(self.x1_0, self.x2_0)
        if largest > self.max_population:
            return [f"initial population max(x1_0, x2_0) = {largest} thousand exceeds "
                    f"max_population = {self.max_population} thousand: raise max_population"]
        return []

    def _extinction(self, x: list[float]) -> int | None:
        for i, value in enumerate(x):
            if self.alive[i] and value < 0.0:
                return i
        return None

    def step(self, t: float, h: float) -> bool:
        """Advance from t to t + h [month]; return False (with ``message``) to end the run."""
        # The state lists are replaced, never changed in place, so the state at the
        # start is kept by reference (no copies in a step).
        start = (self.x, self.alive, self.t_extinct, self.h_next)
        t_start, t_end = t, t + h
        self.stopped_at, self.located = None, False
        advance, extinction = self._solver.advance, self._extinction
        try:
            for _ in range(len(self.x) + 1):  # each pass ends the step or one species' life
                t, self.x, index, self.h_next = advance(
                    self._rates(), t, self.x, t_end, self.h_next, extinction)
                if index is None:
                    break
                self.x = [0.0 if i == index else v for i, v in enumerate(self.x)]
                self.alive = [False if i == index else a for i, a in enumerate(self.alive)]
                self.t_extinct = [t if i == index else v for i, v in enumerate(self.t_extinct)]
                self.located = True
                if self.return_early and t > t_start:  # the step ends at the extinction it located
                    self.stopped_at = t
                    break
            else:
                raise StepFailure(f"more extinctions than species before t = {t_end:.17g}")
        except TooManySteps as failure:
            self.message = (
                f"the step from t = {t_end - h:g} to {t_end:g} month is too long: {failure}, "
                f"set by the dynamics and rtol/atol; take communication steps of at most "
                f"{failure.steps * failure.h / 10:.3g} month (a run needs about "
                f"{1 / failure.h:.3g} internal steps per month)")
        except StepFailure as failure:
            self.message = f"integration failed: {failure}"
        else:
            if not max(self.x) > self.max_population:
                return True
            self.message = (
                f"population {max(self.x):.6g} thousand exceeds max_population = "
                f"{self.max_population:g} thousand in the step from t = {t_end - h:g} to "
                f"{t_end:g} month: the simulation ends at t = {t_end - h:g} month "
                f"(raise max_population or set a carrying capacity K)"
            )
        self.x, self.alive, self.t_extinct, self.h_next = start
        return False

    # -- outputs --------------------------------------------------------------
    @property
    def x1(self) -> float:
        return self.x[0]

    @property
    def x2(self) -> float:
        return self.x[1]

    @property
    def dx1(self) -> float:
        return self.affine_output("dx1")

    @property
    def dx2(self) -> float:
        return self.affine_output("dx2")

    def affine_outputs(self) -> dict[str, Affine]:
        """dx1, dx2 [thousand/month]: the unfished rates minus v1 u, v2 u (0 once extinct)."""
        f, gain1, gain2 = self._unfished()
        base1, base2 = f(0.0, self.x)
        return {"dx1": Affine("u", base1, gain1, 0.0), "dx2": Affine("u", base2, gain2, 0.0)}

    @property
    def prey_extinct(self) -> bool:
        return not self.alive[0]

    @property
    def predator_extinct(self) -> bool:
        return not self.alive[1]

    @property
    def t_prey_extinct(self) -> float:
        return self.t_extinct[0]

    @property
    def t_predator_extinct(self) -> float:
        return self.t_extinct[1]

    @property
    def V(self) -> float:
        if self.x[0] > 0.0 and self.x[1] > 0.0:
            return first_integral(self.x[0], self.x[1], self._p)
        return 0.0
