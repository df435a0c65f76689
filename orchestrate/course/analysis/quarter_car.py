"""Linear-system analysis of the quarter car, built on the equations the FMU runs.

The matrices A, B, C, D come from :func:`fmus.runtime.quarter_car.state_space` (the
code the FMU integrates) and are checked against a central finite-difference
linearization of :func:`~fmus.runtime.quarter_car.derivatives` and
:func:`~fmus.runtime.quarter_car.outputs`.  Everything else -- transfer functions,
poles, natural frequencies, damping ratios, DC gains, Kalman matrices, step and
frequency responses -- is computed by python-control from that one state-space model.

Units: time in s, road height ``y_S`` in m; outputs as in the FMU (m, m/s, m/s2, N).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import control
import numpy as np

from fmus.runtime import quarter_car as qc

from .errors import AnalysisError
from .jacobian import central_jacobian
from .parameters import default_set, resolve_parameters
from .polynomials import siso_transfer_function

#: Outputs whose transfer function from the road height y_S is analysed.
TRANSFER_OUTPUTS = ("y_R", "y_A", "a_A")
#: Unit of every output of the unit, from its declaration.
OUTPUT_UNITS = {name: qc.SPEC.variable(name).unit for name in qc.OUTPUT_NAMES}
#: Largest relative difference allowed between state_space() and the numerical linearization.
LINEARIZATION_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Mode:
    """One pole of the linear model.

    Attributes
    ----------
    pole : complex
        Eigenvalue of A [1/s].
    natural_frequency : float
        ``|pole|`` [rad/s].
    damping_ratio : float
        ``-Re(pole) / |pole|`` [1].
    """

    pole: complex
    natural_frequency: float
    damping_ratio: float

    @property
    def natural_frequency_hz(self) -> float:
        """Natural frequency [Hz]."""
        return self.natural_frequency / (2.0 * np.pi)


@dataclass(frozen=True)
class TransferResult:
    """Transfer function from the road height y_S to one output.

    Attributes
    ----------
    output : str
        Output name (``y_R``, ``y_A``, ``a_A``, ...).
    transfer_function : control.TransferFunction or None
        None when the output is identically zero (the body outputs with a fixed body).
    dc_gain : float
        Static gain [output unit per m].
    """

    output: str
    transfer_function: control.TransferFunction | None
    dc_gain: float

    @property
    def identically_zero(self) -> bool:
        """True if the output does not depend on the road at all."""
        return self.transfer_function is None

    @property
    def unit(self) -> str:
        """Unit of the gain: output unit per metre of road height."""
        return f"{OUTPUT_UNITS[self.output]}/m" if OUTPUT_UNITS[self.output] != "m" else "m/m"


@dataclass(frozen=True)
class QuarterCarAnalysis:
    """Everything the linear analysis finds for one parameter set of the quarter car.

    Attributes
    ----------
    set_name : str
        Named parameter set the parameters started from.
    parameters : dict
        All parameter values used (set plus overrides).
    system : control.StateSpace
        The model: states as :func:`fmus.runtime.quarter_car.state_names`, input
        ``y_S`` [m], outputs :data:`fmus.runtime.quarter_car.OUTPUT_NAMES`.
    linearization_error : float
        Largest difference between ``state_space()`` and the finite-difference
        linearization, relative to the largest matrix entry.
    transfers : dict
        Output name -> :class:`TransferResult`, for :data:`TRANSFER_OUTPUTS`.
    modes : tuple of Mode
        Poles with natural frequency and damping ratio (python-control ``damp``).
    controllability : ndarray
        Kalman controllability matrix ``[B, AB, ..., A^(n-1) B]``.
    observability : dict
        Output name -> Kalman observability matrix ``[C; CA; ...; CA^(n-1)]`` of that
        single output.
    """

    set_name: str
    parameters: dict
    system: control.StateSpace
    linearization_error: float
    transfers: dict[str, TransferResult]
    modes: tuple[Mode, ...]
    controllability: np.ndarray
    observability: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def fixed_body(self) -> bool:
        """True for the report's case: body held still, two states."""
        return bool(self.parameters["fixed_body"])

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the states, in the order of A's rows."""
        return tuple(self.system.state_labels)

    @property
    def poles(self) -> np.ndarray:
        """Poles [1/s]."""
        return np.array([m.pole for m in self.modes])

    @property
    def controllability_rank(self) -> int:
        """Rank of the controllability matrix (n: controllable from the road)."""
        return int(np.linalg.matrix_rank(self.controllability))

    def observability_rank(self, output: str) -> int:
        """Rank of the observability matrix of one output (n: observable from it)."""
        return int(np.linalg.matrix_rank(self.observability[output]))

    @property
    def asymptotically_stable(self) -> bool:
        """True if every pole has a negative real part."""
        return bool(np.all(self.poles.real < 0.0))


def linear_model(parameters: dict) -> control.StateSpace:
    """State-space model of the quarter car from the FMU's own equation code.

    Parameters
    ----------
    parameters : dict
        Quarter-car parameters (``m_A, m_R`` [kg], ``c_A, c_R`` [N/m], ``d`` [N s/m],
        ``fixed_body``).

    Returns
    -------
    control.StateSpace
        Input ``y_S`` [m]; outputs and states named as in the FMU.
    """
    a, b, c, d = (np.array(m, dtype=float) for m in qc.state_space(parameters))
    return control.ss(a, b, c, d, states=list(qc.state_names(parameters)), inputs=["y_S"],
                      outputs=list(qc.OUTPUT_NAMES), name="quarter_car")


def numerical_linearization(parameters: dict) -> control.StateSpace:
    """Central finite-difference linearization of ``derivatives()``/``outputs()`` at rest.

    Independent of :func:`fmus.runtime.quarter_car.state_space`: it perturbs the state
    and the road height around zero and differentiates the nonlinear-form functions.
    """
    n = len(qc.state_names(parameters))

    def rhs(z: np.ndarray) -> np.ndarray:
        return np.array(qc.derivatives(list(z[:n]), z[n], parameters))

    def out(z: np.ndarray) -> np.ndarray:
        values = qc.outputs(list(z[:n]), z[n], parameters)
        return np.array([values[k] for k in qc.OUTPUT_NAMES])

    rest = np.zeros(n + 1)
    jf, jg = central_jacobian(rhs, rest), central_jacobian(out, rest)
    return control.ss(jf[:, :n], jf[:, n:], jg[:, :n], jg[:, n:],
                      states=list(qc.state_names(parameters)), inputs=["y_S"],
                      outputs=list(qc.OUTPUT_NAMES), name="quarter_car_fd")


def linearization_difference(exact: control.StateSpace, numerical: control.StateSpace) -> float:
    """Largest entry difference of A, B, C, D relative to the largest entry of each matrix."""
    worst = 0.0
    for name in "ABCD":
        m1, m2 = getattr(exact, name), getattr(numerical, name)
        scale = max(float(np.max(np.abs(m1))), 1.0) if m1.size else 1.0
        if m1.size:
            worst = max(worst, float(np.max(np.abs(m1 - m2))) / scale)
    return worst


def transfer_function(system: control.StateSpace, output: str) -> control.TransferFunction | None:
    """Transfer function from ``y_S`` to ``output``, or None if the output is identically zero.

    Computed with ``control.ss2tf``; coefficients that are pure rounding noise
    are removed (:func:`orchestrate.course.analysis.polynomials.trim`).
    """
    index = _output_index(system, output)
    if not np.any(system.C[index]) and not np.any(system.D[index]):
        return None
    return siso_transfer_function(system, index, "y_S", output)


def _output_index(system: control.StateSpace, output: str) -> int:
    try:
        return list(system.output_labels).index(output)
    except ValueError:
        known = ", ".join(system.output_labels)
        raise AnalysisError(f"the quarter car has no output {output!r}; known: {known}") from None


def modes(system: control.StateSpace) -> tuple[Mode, ...]:
    """Poles with natural frequency [rad/s] and damping ratio, by ``control.damp``.

    Sorted by natural frequency, the pole with positive imaginary part first.
    """
    wn, zeta, poles = control.damp(system, doprint=False)
    found = [Mode(complex(p), float(w), float(z)) for w, z, p in zip(wn, zeta, poles)]
    return tuple(sorted(found, key=lambda m: (round(m.natural_frequency, 9), -m.pole.imag)))


def analyze_quarter_car(set_name: str | None = None, overrides=(),
                        fixed_body: bool | None = None) -> QuarterCarAnalysis:
    """Analyse the quarter car for a named parameter set.

    Parameters
    ----------
    set_name : str, optional
        Parameter set of the unit (``report``, ``report_two_mass``,
        ``osp_quarter_truck``, ``passenger_car``); default ``report``.
    overrides : mapping or iterable of (name, value)
        Parameter overrides (``--param NAME=VALUE``).
    fixed_body : bool, optional
        Force the fixed-body (True) or two-mass (False) case.

    Raises
    ------
    AnalysisError
        Unknown set or parameter, or a value out of its range.
    """
    items = list(overrides.items() if isinstance(overrides, dict) else overrides)
    if fixed_body is not None:
        items.append(("fixed_body", bool(fixed_body)))
    name = set_name if set_name is not None else default_set(qc.SPEC)
    p = resolve_parameters(qc.SPEC, name, items)
    system = linear_model(p)
    error = linearization_difference(system, numerical_linearization(p))
    if error > LINEARIZATION_TOLERANCE:
        raise AnalysisError(  # would mean the equation code is not linear: a bug, not bad input
            f"state_space() and the numerical linearization differ by {error:.3g} (relative)")
    transfers = {}
    for out in TRANSFER_OUTPUTS:
        tf = transfer_function(system, out)
        gain = 0.0 if tf is None else float(np.real(control.dcgain(tf)))
        transfers[out] = TransferResult(out, tf, gain)
    observability = {out: control.obsv(system.A, system.C[_output_index(system, out)][None, :])
                     for out in TRANSFER_OUTPUTS}
    return QuarterCarAnalysis(
        set_name=name, parameters=p, system=system, linearization_error=error,
        transfers=transfers, modes=modes(system),
        controllability=control.ctrb(system.A, system.B), observability=observability)


def step_response(system: control.StateSpace, t: np.ndarray, amplitude: float = 1.0
                  ) -> dict[str, np.ndarray]:
    """Response of every output to a road step of ``amplitude`` [m] at t = 0, from rest.

    Parameters
    ----------
    system : control.StateSpace
        From :func:`linear_model`.
    t : array_like
        Times [s], starting at 0.
    amplitude : float
        Step height [m].

    Returns
    -------
    dict
        Output name -> values at ``t`` (``control.step_response``, exact at the samples).
    """
    t = np.asarray(t, dtype=float)
    response = control.step_response(system, timepts=t)
    outputs = np.asarray(response.outputs).reshape(len(system.output_labels), -1)
    return {name: amplitude * outputs[i] for i, name in enumerate(system.output_labels)}


def road_step_response(system: control.StateSpace, t: np.ndarray, amplitude: float,
                       t_on: float, t_off: float | None = None) -> dict[str, np.ndarray]:
    """Response to the road ``amplitude`` [m] on ``[t_on, t_off)`` [s], zero elsewhere.

    Superposition of two shifted step responses (the report's road: 0.1 m from 1 s
    to 4 s).  Each step response is evaluated on its own shifted grid, so the result is
    exact at every sample, with no interpolation of the jumps.
    """
    t = np.asarray(t, dtype=float)
    total = {name: np.zeros_like(t) for name in system.output_labels}
    for t_jump, sign in ((t_on, 1.0), (t_off, -1.0)):
        if t_jump is None:
            continue
        after = t >= t_jump
        if not np.any(after):
            continue
        tau = t[after] - t_jump
        grid = tau if tau[0] == 0.0 else np.concatenate(([0.0], tau))
        part = step_response(system, grid, sign * amplitude)
        for name in total:
            total[name][after] += part[name][-tau.size:]
    return total


def frequency_response(system: control.StateSpace, output: str, omega: np.ndarray) -> np.ndarray:
    """Complex gain G(j omega) from y_S to ``output`` [output unit per m] at omega [rad/s]."""
    sub = system[_output_index(system, output), 0]
    return np.array([complex(np.squeeze(sub(1j * w))) for w in np.atleast_1d(omega)])
