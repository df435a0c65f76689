"""Quarter-car suspension: equations, parameter sets and the exactly discretized model.

Equations (gravity neglected, displacements from the static equilibrium)::

    m_A y_A'' = -c_A (y_A - y_R) - d (y_A' - y_R')
    m_R y_R'' =  c_A (y_A - y_R) + d (y_A' - y_R') - c_R (y_R - y_S)

With ``fixed_body`` the body is held still (y_A = 0) and the wheel obeys
``m_R y_R'' + d y_R' + (c_A + c_R) y_R = c_R y_S``.

The system is linear, so each communication step is integrated exactly: the
road height is taken as ``y_S + dy_S (t - t_n)`` over the step (a first-order hold
when the road's slope ``dy_S`` is connected, a zero-order hold otherwise) and the
state is advanced with the exponential of the augmented system matrix.  The
result does not depend on the communication step size, except through how the
host samples the road.
"""

from __future__ import annotations

import math

from .linalg import expm, matvec
from .linear_step import Form, LinearStep, Term
from .model import Affine, UnitModel
from .spec import BOOLEAN, UnitSpec, Variable, independent_time

#: Body mass used for the report's parameter set in the two-mass case [kg]: a
#: quarter of a 1000 kg compact-car body (the report analyses a fixed body only).
REPORT_BODY_MASS = 250.0

_REPORT = {
    "m_A": REPORT_BODY_MASS, "m_R": 60.0, "c_A": 2000.0, "c_R": 20000.0, "d": 2000.0,
    "fixed_body": True,
}
PARAMETER_SETS: dict[str, dict[str, object]] = {
    "report": _REPORT,
    "report_two_mass": {**_REPORT, "fixed_body": False},
    "osp_quarter_truck": {
        "m_A": 400.0, "m_R": 40.0, "c_A": 15000.0, "c_R": 150000.0, "d": 1000.0,
        "fixed_body": False,
    },
    "passenger_car": {
        "m_A": 300.0, "m_R": 60.0, "c_A": 16000.0, "c_R": 190000.0, "d": 1000.0,
        "fixed_body": False,
    },
}

#: Declared parameter ranges: within them the exact step agrees with an independent
#: matrix exponential to 1e-6 of the response for communication steps up to 1 s (tests/
#: test_units_quarter_car_limits.py).  Beyond them the system gets so stiff (time
#: constants m/d down to 1e-12 s) that the step loses accuracy: they are refused.
MASS_RANGE = (1.0, 1.0e4)       # kg
STIFFNESS_MAX = 1.0e7           # N/m
DAMPING_MAX = 1.0e5             # N s/m
DISPLACEMENT_MAX = 1.0e3        # m, initial displacements
VELOCITY_MAX = 1.0e4            # m/s, initial velocities

STATE_NAMES_TWO_MASS = ("y_A", "v_A", "y_R", "v_R")
STATE_NAMES_FIXED_BODY = ("y_R", "v_R")
OUTPUT_NAMES = ("y_A", "y_R", "v_A", "v_R", "a_A", "deflection", "F_tyre")

SPEC = UnitSpec(
    name="quarter_car",
    description="Quarter-car suspension (body and wheel masses, spring, damper, tyre spring)",
    variables=(
        Variable("m_A", "parameter", start=_REPORT["m_A"], unit="kg", minimum=MASS_RANGE[0],
                 maximum=MASS_RANGE[1], description="Quarter body mass (unused with fixed_body)"),
        Variable("m_R", "parameter", start=_REPORT["m_R"], unit="kg", minimum=MASS_RANGE[0],
                 maximum=MASS_RANGE[1], description="Wheel, axle and suspension mass"),
        Variable("c_A", "parameter", start=_REPORT["c_A"], unit="N/m", minimum=0.0,
                 exclusive_minimum=True, maximum=STIFFNESS_MAX,
                 description="Suspension spring stiffness"),
        Variable("c_R", "parameter", start=_REPORT["c_R"], unit="N/m", minimum=0.0,
                 exclusive_minimum=True, maximum=STIFFNESS_MAX, description="Tyre stiffness"),
        Variable("d", "parameter", start=_REPORT["d"], unit="N.s/m", minimum=0.0,
                 maximum=DAMPING_MAX, description="Suspension damping coefficient"),
        Variable("fixed_body", "parameter", type=BOOLEAN, start=True,
                 description="Hold the body still (y_A = 0), as the report's analysis does"),
        Variable("y_A0", "parameter", start=0.0, unit="m", minimum=-DISPLACEMENT_MAX,
                 maximum=DISPLACEMENT_MAX, description="Initial body displacement"),
        Variable("y_R0", "parameter", start=0.0, unit="m", minimum=-DISPLACEMENT_MAX,
                 maximum=DISPLACEMENT_MAX, description="Initial wheel displacement"),
        Variable("v_A0", "parameter", start=0.0, unit="m/s", minimum=-VELOCITY_MAX,
                 maximum=VELOCITY_MAX, description="Initial body velocity"),
        Variable("v_R0", "parameter", start=0.0, unit="m/s", minimum=-VELOCITY_MAX,
                 maximum=VELOCITY_MAX, description="Initial wheel velocity"),
        Variable("y_S", "input", start=0.1, unit="m",
                 description="Road height under the tyre (start 0.1 m: unconnected, a step at t = 0)"),
        Variable("dy_S", "input", start=0.0, unit="m/s",
                 description="Rate of change of the road height (optional; 0 gives a zero-order hold)"),
        Variable("y_A", "output", unit="m", description="Body displacement"),
        Variable("y_R", "output", unit="m", description="Wheel (tyre path) displacement"),
        Variable("v_A", "output", unit="m/s", description="Body velocity"),
        Variable("v_R", "output", unit="m/s", description="Wheel velocity"),
        Variable("a_A", "output", unit="m/s2", description="Body acceleration"),
        Variable("deflection", "output", unit="m", description="Suspension deflection y_A - y_R"),
        Variable("F_tyre", "output", unit="N", depends_on=("y_S",),
                 description="Dynamic tyre force c_R (y_S - y_R)"),
        independent_time("s"),
    ),
    parameter_sets=PARAMETER_SETS,
    start_time=0.0,
    stop_time=8.0,
    step_size=0.001,
)


def derivatives(x: list[float], y_S: float, p: dict[str, object]) -> list[float]:
    """Time derivative of the state.

    Parameters
    ----------
    x : list of float
        State: ``[y_A, v_A, y_R, v_R]`` [m, m/s, m, m/s], or ``[y_R, v_R]`` with
        ``p["fixed_body"]``.
    y_S : float
        Road height [m].
    p : dict
        Parameters ``m_A`` [kg], ``m_R`` [kg], ``c_A`` [N/m], ``c_R`` [N/m],
        ``d`` [N s/m], ``fixed_body``.

    Returns
    -------
    list of float
        ``dx/dt`` in the units of x per second.
    """
    m_A, m_R, c_A, c_R, d = (p[k] for k in ("m_A", "m_R", "c_A", "c_R", "d"))
    if p["fixed_body"]:
        y_A = v_A = 0.0
        y_R, v_R = x
    else:
        y_A, v_A, y_R, v_R = x
    suspension_force = c_A * (y_A - y_R) + d * (v_A - v_R)
    tyre_force = c_R * (y_S - y_R)
    a_R = (suspension_force + tyre_force) / m_R
    if p["fixed_body"]:
        return [v_R, a_R]
    return [v_A, -suspension_force / m_A, v_R, a_R]


def outputs(x: list[float], y_S: float, p: dict[str, object]) -> dict[str, float]:
    """Outputs of the unit for state ``x`` and road height ``y_S`` [m] (see :data:`SPEC`)."""
    if p["fixed_body"]:
        y_A = v_A = a_A = 0.0
        y_R, v_R = x
    else:
        y_A, v_A, y_R, v_R = x
        a_A = derivatives(x, y_S, p)[1]
    return {
        "y_A": y_A, "y_R": y_R, "v_A": v_A, "v_R": v_R, "a_A": a_A,
        "deflection": y_A - y_R, "F_tyre": p["c_R"] * (y_S - y_R),
    }


def state_names(p: dict[str, object]) -> tuple[str, ...]:
    """Names of the state variables for parameters ``p``."""
    return STATE_NAMES_FIXED_BODY if p["fixed_body"] else STATE_NAMES_TWO_MASS


def state_space(p: dict[str, object]) -> tuple[list[list[float]], ...]:
    """Matrices A, B, C, D of the linear model, read off the equations.

    The equations are linear, so evaluating :func:`derivatives` and :func:`outputs`
    on unit vectors gives the matrices exactly (no finite differences).

    Returns
    -------
    A : n x n, B : n x 1, C : 7 x n, D : 7 x 1
        Lists of rows; the outputs are ordered as :data:`OUTPUT_NAMES`.
    """
    n = len(state_names(p))
    unit = [[1.0 if i == j else 0.0 for i in range(n)] for j in range(n)]
    zero = [0.0] * n
    columns_a = [derivatives(e, 0.0, p) for e in unit]
    column_b = derivatives(zero, 1.0, p)
    columns_c = [[outputs(e, 0.0, p)[k] for k in OUTPUT_NAMES] for e in unit]
    column_d = [outputs(zero, 1.0, p)[k] for k in OUTPUT_NAMES]
    a = [[columns_a[j][i] for j in range(n)] for i in range(n)]
    b = [[v] for v in column_b]
    c = [[columns_c[j][i] for j in range(n)] for i in range(len(OUTPUT_NAMES))]
    d = [[v] for v in column_d]
    return a, b, c, d


def hold_matrices(p: dict[str, object], h: float) -> tuple[list[list[float]], list[float], list[float]]:
    """Exact discretization over a step h [s] with a first-order-hold input.

    Returns ``(Phi, gamma0, gamma1)`` such that
    ``x(t + h) = Phi x(t) + gamma0 y_S + gamma1 dy_S`` when the road height is
    ``y_S + dy_S (tau - t)`` on the step.
    """
    a, b, _, _ = state_space(p)
    n = len(a)
    # Augmented state [x, u, du]: x' = A x + B u, u' = du, du' = 0.
    m = [row + [b[i][0], 0.0] for i, row in enumerate(a)]
    m.append([0.0] * n + [0.0, 1.0])
    m.append([0.0] * (n + 2))
    try:
        phi_aug = expm([[v * h for v in row] for row in m])
    except FloatingPointError:
        phi_aug = [[math.inf]]
    if not math.isfinite(sum(abs(v) for row in phi_aug for v in row)):
        raise StepTooLong(h)
    phi = [row[:n] for row in phi_aug[:n]]
    gamma0 = [row[n] for row in phi_aug[:n]]
    gamma1 = [row[n + 1] for row in phi_aug[:n]]
    return phi, gamma0, gamma1


class StepTooLong(FloatingPointError):
    """A step whose exact discretization exp(M h) is not finite (M h overflows)."""

    def __init__(self, h: float) -> None:
        super().__init__(
            f"the step of h = {h!r} s is too long: its discretization exp(A h) is not finite; "
            "take shorter communication steps")


class QuarterCarModel(UnitModel):
    """The quarter car as a stepping model: FMI variables are its attributes.

    Parameters and inputs are plain attributes named as in :data:`SPEC`; outputs are
    read-only properties computed from the state and the current input.
    """

    SPEC = SPEC
    STATE = ("x",)
    _CACHE_LIMIT = 64
    _last_h = _last_key = None

    def reset_state(self) -> None:
        """Set the state from the initial-state parameters."""
        if self.fixed_body:
            self.x = [float(self.y_R0), float(self.v_R0)]
        else:
            self.x = [float(self.y_A0), float(self.v_A0), float(self.y_R0), float(self.v_R0)]
        self.after_restore()

    def after_restore(self) -> None:
        """Keep the discretization cache only while the parameters are unchanged."""
        parameters = self.parameters()
        if parameters != getattr(self, "_p", None):
            self._p = parameters
            self._hold_cache: dict[float, tuple] = {}

    def discretization(self, h: float) -> tuple[list[list[float]], list[float], list[float]]:
        """``(Phi, gamma0, gamma1)`` of :func:`hold_matrices` for a step of h [s], cached:
        step sizes that differ in the last bits only share one (the same object)."""
        # A master on the grid t0 + n h passes t_{n+1} - t_n, which differs from h
        # in the last bits from step to step: such steps share one discretization
        # (the difference changes the result far below rounding of the state).
        if h != self._last_h:  # the key of the last step size, without formatting it again
            self._last_h, self._last_key = h, float(f"{h:.12e}")
        key = self._last_key
        matrices = self._hold_cache.get(key)
        if matrices is None:
            if len(self._hold_cache) >= self._CACHE_LIMIT:
                self._hold_cache.clear()
            matrices = self._hold_cache[key] = hold_matrices(self._p, key)
        return matrices

    def step(self, t: float, h: float) -> bool:
        """Advance the state from t to t + h [s]; return False (with ``message``) on failure."""
        phi, gamma0, gamma1 = self.discretization(h)
        u, du = self.y_S, self.dy_S
        x = [xi + g0 * u + g1 * du for xi, g0, g1 in zip(matvec(phi, self.x), gamma0, gamma1)]
        if not math.isfinite(sum(x) + self.c_R * (u - x[-2])):
            self._non_finite(x, t + h)
        self.x = x
        return True

    def _non_finite(self, x: list[float], t: float) -> None:
        """Raise naming the state or output that is not finite at time t [s]."""
        names = state_names(self._p)
        values = dict(zip(names, x))
        values.update(outputs(x, self.y_S, self._p))
        bad = [f"{name} = {value}" for name, value in values.items() if not math.isfinite(value)]
        raise FloatingPointError(
            f"{', '.join(bad) or 'the state'} not finite at t = {t} s (inputs y_S = {self.y_S} m, "
            f"dy_S = {self.dy_S} m/s): keep the inputs within the range of road heights")

    # -- outputs --------------------------------------------------------------
    @property
    def y_A(self) -> float:
        return 0.0 if self.fixed_body else self.x[0]

    @property
    def v_A(self) -> float:
        return 0.0 if self.fixed_body else self.x[1]

    @property
    def y_R(self) -> float:
        return self.x[-2]

    @property
    def v_R(self) -> float:
        return self.x[-1]

    @property
    def a_A(self) -> float:
        return 0.0 if self.fixed_body else derivatives(self.x, self.y_S, self._p)[1]

    @property
    def deflection(self) -> float:
        return self.y_A - self.y_R

    @property
    def F_tyre(self) -> float:
        return self.affine_output("F_tyre")

    def affine_outputs(self) -> dict[str, Affine]:
        """F_tyre = c_R (y_S - y_R) [N]: linear in the road height y_S [m]."""
        return {"F_tyre": Affine("y_S", 0.0, self.c_R, self.x[-2])}

    def linear_step(self) -> LinearStep:
        """The step as the front end makes it in C: each output's form is its property's
        expression above, operation for operation (a_A: -(c_A (y_A - y_R) + d (v_A - v_R)) / m_A)."""
        n = len(self.x)
        zero = Form((Term(n),))  # the constant 0.0
        if self.fixed_body:
            outputs = {"y_A": zero, "v_A": zero, "a_A": zero, "y_R": Form((Term(0),)),
                       "v_R": Form((Term(1),)), "deflection": Form((Term(n, 0),))}
        else:
            a_A = Form((Term(0, 2, self._p["c_A"]), Term(1, 3, self._p["d"])), negate=True,
                       divisor=self._p["m_A"])
            outputs = {"y_A": Form((Term(0),)), "v_A": Form((Term(1),)), "y_R": Form((Term(2),)),
                       "v_R": Form((Term(3),)), "a_A": a_A, "deflection": Form((Term(0, 2),))}
        return LinearStep(self.x, "y_S", "dy_S", self.discretization, self._set_state, outputs,
                          {"F_tyre": Form((Term(n - 2),))})

    def _set_state(self, x: list[float]) -> None:
        self.x = x
