"""Equilibria, Jacobians and stability of the predator-prey model, with and without fishing.

Everything is computed from :func:`fmus.runtime.predator_prey.derivatives`, the
right-hand side the FMU integrates: equilibria are its roots (``scipy.optimize.fsolve``
started from the unforced points), Jacobians are its central finite differences,
checked against the analytic Jacobian.

Units: time in months, populations in thousands, eigenvalues in 1/month.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import fsolve

from fmus.runtime import predator_prey as pp

from .errors import AnalysisError
from .jacobian import central_jacobian
from .parameters import default_set, resolve_parameters
from .stability import classify

#: Relative step of the Jacobian's central differences.  The right-hand side is a
#: quadratic polynomial of the state, so central differences have no truncation error
#: and a large step keeps the rounding error small (about 1e-14 instead of 1e-11).
JACOBIAN_STEP = 1e-2
#: Relative agreement required between the finite-difference and analytic Jacobians.
JACOBIAN_TOLERANCE = 1e-6
#: Largest |f| [thousand/month] at which a point still counts as an equilibrium.
EQUILIBRIUM_TOLERANCE = 1e-9
STATE_NAMES = ("x1", "x2")


def rhs(parameters: dict, u: float = 0.0):
    """The model's right-hand side as a function of the state vector (numpy in and out)."""
    return lambda x: np.array(pp.derivatives([float(x[0]), float(x[1])], u, parameters))


def analytic_jacobian(x: np.ndarray, parameters: dict) -> np.ndarray:
    """Jacobian of the right-hand side written out from the equations [1/month].

    ``[[a1 (1 - 2 x1/K) - c1 - b1 x2, -b1 x1], [b2 x2, b2 x1 - c2]]`` (no ``K`` term
    without a carrying capacity); it does not depend on the fishing effort.
    """
    p = parameters
    x1, x2 = float(x[0]), float(x[1])
    growth = p["a1"] * (1.0 - 2.0 * x1 / p["K"]) if p.get("K", 0.0) > 0.0 else p["a1"]
    return np.array([[growth - p["c1"] - p["b1"] * x2, -p["b1"] * x1],
                     [p["b2"] * x2, p["b2"] * x1 - p["c2"]]])


def jacobian(x: np.ndarray, parameters: dict, u: float = 0.0) -> np.ndarray:
    """Jacobian [1/month] by central finite differences of the FMU's ``derivatives()``.

    Raises
    ------
    AnalysisError
        If it disagrees with :func:`analytic_jacobian` (a bug in one of them).
    """
    numerical = central_jacobian(rhs(parameters, u), np.asarray(x, dtype=float), JACOBIAN_STEP)
    exact = analytic_jacobian(x, parameters)
    scale = max(float(np.max(np.abs(exact))), 1.0)
    if float(np.max(np.abs(numerical - exact))) > JACOBIAN_TOLERANCE * scale:
        raise AnalysisError(f"finite-difference Jacobian {numerical.tolist()} disagrees with "
                            f"the analytic one {exact.tolist()}")
    return numerical


@dataclass(frozen=True)
class Equilibrium:
    """An equilibrium with its linearization.

    Attributes
    ----------
    name : str
        ``extinction``, ``coexistence`` or ``prey only`` (with a carrying capacity);
        with fishing, the point the unforced one moves to.
    point : ndarray
        ``(x1, x2)`` [thousand].
    jacobian : ndarray
        Finite-difference Jacobian [1/month].
    analytic_jacobian : ndarray
        The same, written out from the equations.
    eigenvalues : ndarray of complex
        [1/month], sorted by imaginary part (descending), then real part.
    classification : str
        See :func:`orchestrate.course.analysis.stability.classify`.
    """

    name: str
    point: np.ndarray
    jacobian: np.ndarray
    analytic_jacobian: np.ndarray
    eigenvalues: np.ndarray
    classification: str

    @property
    def physical(self) -> bool:
        """True if no population is negative."""
        return bool(np.all(self.point >= -EQUILIBRIUM_TOLERANCE))

    @property
    def trace(self) -> float:
        """Trace of the Jacobian [1/month]: sum of the eigenvalues."""
        return float(np.trace(self.jacobian))

    @property
    def determinant(self) -> float:
        """Determinant of the Jacobian [1/month^2]: product of the eigenvalues."""
        return float(np.linalg.det(self.jacobian))

    @property
    def small_oscillation_period(self) -> float | None:
        """``2 pi / |Im lambda|`` [month] for complex eigenvalues, else None."""
        omega = float(np.max(np.abs(self.eigenvalues.imag)))
        return 2.0 * math.pi / omega if omega > 0.0 else None

    @property
    def growth_rate(self) -> float:
        """Largest real part of the eigenvalues [1/month] (> 0: small deviations grow)."""
        return float(np.max(self.eigenvalues.real))


def _equilibrium(name: str, point: np.ndarray, p: dict, u: float) -> Equilibrium:
    j = jacobian(point, p, u)
    lam = np.linalg.eigvals(j)
    lam = np.array(sorted(lam, key=lambda z: (-z.imag, -z.real)), dtype=complex)
    return Equilibrium(name, np.asarray(point, dtype=float), j, analytic_jacobian(point, p),
                       lam, classify(lam))


def unforced_points(p: dict) -> dict[str, tuple[float, float]]:
    """Equilibria of the model without fishing, written out (start points for the solver)."""
    points = {"extinction": (0.0, 0.0)}
    if p["b1"] > 0.0 and p["b2"] > 0.0:
        x1 = p["c2"] / p["b2"]
        if p.get("K", 0.0) > 0.0:
            points["coexistence"] = (x1, (p["a1"] * (1.0 - x1 / p["K"]) - p["c1"]) / p["b1"])
        else:
            points["coexistence"] = pp.coexistence_equilibrium(p)
    if p.get("K", 0.0) > 0.0 and p["a1"] > 0.0:
        points["prey only"] = (p["K"] * (p["a1"] - p["c1"]) / p["a1"], 0.0)
    return points


def equilibria(p: dict, u: float = 0.0) -> tuple[Equilibrium, ...]:
    """Equilibria of the model for a constant fishing effort ``u`` [1].

    Each unforced equilibrium (:func:`unforced_points`) is followed to the fishing
    case by ``scipy.optimize.fsolve`` started from it; for u = 0 this just confirms it.

    Raises
    ------
    AnalysisError
        If the solver does not converge from a start point.
    """
    f = rhs(p, u)
    found = []
    for name, start in unforced_points(p).items():
        root, info, ier, message = fsolve(f, np.array(start, dtype=float), full_output=True,
                                          xtol=1e-14)
        residual = float(np.max(np.abs(f(root))))
        if ier != 1 and residual > EQUILIBRIUM_TOLERANCE:
            raise AnalysisError(f"no {name} equilibrium found near {start} with u = {u}: {message}")
        if not any(np.allclose(root, e.point, atol=1e-9) for e in found):
            found.append(_equilibrium(name, root, p, u))
    return tuple(found)


def fishing_trace(point: np.ndarray, p: dict, u: float) -> float:
    """``v1 u/x1* + v2 u/x2*`` [1/month]: the trace at a fishing-shifted coexistence point.

    On the coexistence point ``J11 = (a1 - c1) - b1 x2* = v1 u / x1*`` and
    ``J22 = b2 x1* - c2 = v2 u / x2*`` (from f = 0), so this is the Jacobian's trace
    when there is no carrying capacity.
    """
    return p["v1"] * u / point[0] + p["v2"] * u / point[1]


def linearization(p: dict, point: np.ndarray, u: float = 0.0) -> control.StateSpace:
    """Linear model of the deviations from an equilibrium: input u [1], outputs x1, x2.

    Raises
    ------
    AnalysisError
        If ``point`` is not an equilibrium for effort ``u``: about any other point the
        nonlinear model has no transfer function (its linearization is affine, not linear).
    """
    point = np.asarray(point, dtype=float)
    residual = rhs(p, u)(point)
    if float(np.max(np.abs(residual))) > EQUILIBRIUM_TOLERANCE * max(1.0, float(np.max(np.abs(point)))):
        known = "; ".join(f"{e.name} ({e.point[0]:.6g}, {e.point[1]:.6g})" for e in equilibria(p, u))
        raise AnalysisError(
            f"({point[0]:g}, {point[1]:g}) is not an equilibrium with u = {u:g} (growth rates "
            f"{residual[0]:.4g}, {residual[1]:.4g} thousand/month): a transfer function of the "
            f"nonlinear model exists only about an equilibrium; equilibria: {known}")
    a = jacobian(point, p, u)
    b = central_jacobian(lambda v: rhs(p, float(v[0]))(point), np.array([u]))
    return control.ss(a, b, np.eye(2), np.zeros((2, 1)), states=list(STATE_NAMES),
                      inputs=["u"], outputs=list(STATE_NAMES), name="predator_prey_linearized")


@dataclass(frozen=True)
class PredatorPreyAnalysis:
    """Everything the analysis finds for one parameter set and fishing effort.

    Attributes
    ----------
    set_name : str
        Named parameter set the parameters started from.
    parameters : dict
        All parameter values used.
    fishing : float
        Constant fishing effort u [1] (0: none).
    equilibria : tuple of Equilibrium
        With fishing, where the unforced equilibria moved.
    unforced : tuple of Equilibrium
        The equilibria without fishing (same as ``equilibria`` when u = 0).
    """

    set_name: str
    parameters: dict
    fishing: float
    equilibria: tuple[Equilibrium, ...]
    unforced: tuple[Equilibrium, ...]

    def equilibrium(self, name: str, forced: bool = True) -> Equilibrium:
        """The equilibrium called ``name`` (with fishing if ``forced``)."""
        for e in self.equilibria if forced else self.unforced:
            if e.name == name:
                return e
        known = ", ".join(e.name for e in self.equilibria)
        raise AnalysisError(f"no equilibrium {name!r}; known: {known}")

    @property
    def has_first_integral(self) -> bool:
        """True if V is conserved: no fishing and no carrying capacity."""
        return self.fishing == 0.0 and not self.parameters.get("K", 0.0) > 0.0

    @property
    def initial_state(self) -> tuple[float, float]:
        """``(x1_0, x2_0)`` [thousand]."""
        return float(self.parameters["x1_0"]), float(self.parameters["x2_0"])

    def first_integral(self, x1: float, x2: float) -> float:
        """V at (x1, x2) [thousand] from the FMU's ``first_integral()`` (u = 0 invariant)."""
        if x1 <= 0.0 or x2 <= 0.0:
            raise AnalysisError(f"V is defined for positive populations only, not ({x1}, {x2})")
        return pp.first_integral(x1, x2, self.parameters)

    @property
    def small_oscillation_period(self) -> float | None:
        """Period [month] of small oscillations about the unforced coexistence point."""
        try:
            return self.equilibrium("coexistence", forced=False).small_oscillation_period
        except AnalysisError:
            return None


def analyze_predator_prey(set_name: str | None = None, overrides=(),
                          fishing: float = 0.0) -> PredatorPreyAnalysis:
    """Analyse the predator-prey model for a named parameter set and fishing effort.

    Parameters
    ----------
    set_name : str, optional
        ``report_text`` (default) or ``report_table``.
    overrides : mapping or iterable of (name, value)
        Parameter overrides (``--param NAME=VALUE``).
    fishing : float
        Constant fishing effort u [1], >= 0.

    Raises
    ------
    AnalysisError
        Unknown set or parameter, value out of range, negative or non-finite effort.
    """
    if not (math.isfinite(fishing) and fishing >= 0.0):
        raise AnalysisError(f"fishing effort u = {fishing} must be finite and >= 0")
    name = set_name if set_name is not None else default_set(pp.SPEC)
    p = resolve_parameters(pp.SPEC, name, overrides)
    unforced = equilibria(p, 0.0)
    forced = equilibria(p, fishing) if fishing > 0.0 else unforced
    return PredatorPreyAnalysis(name, p, float(fishing), forced, unforced)
