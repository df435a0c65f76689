"""Errata in the report's derivations (sections 1.6.1, 1.6.4-1.6.5, 2.5): each one recomputed.

The quarter-car errata use the FMU's ``state_space()`` (set ``report``, fixed body); the
predator-prey errata use the FMU's ``derivatives()`` through
:func:`orchestrate.course.analysis.predator_prey.analyze_predator_prey`.  Printed values are
quotations from the report; the correct values are computed here, never typed in.
"""

from __future__ import annotations

import control
import numpy as np

from . import formatting as fmt
from .erratum import Erratum
from .polynomials import siso_transfer_function
from .predator_prey import PredatorPreyAnalysis, analyze_predator_prey
from .quarter_car import QuarterCarAnalysis

#: The report's example of "a1 < c1" (section 2.5.2): a1 = 0.5, c1 = 1, the rest of report_text.
LOW_BIRTH_RATE = {"a1": 0.5, "c1": 1.0}
#: Laplace variables [1/s] at which the adjugate of (sI - A) is evaluated numerically.
PROBE_S = (1.0, 2.5j)


def adjugate(A: np.ndarray, s: complex) -> np.ndarray:
    """``adj(sI - A) = det(sI - A) (sI - A)^-1``, evaluated numerically at ``s``."""
    M = s * np.eye(A.shape[0]) - A
    return np.linalg.det(M) * np.linalg.inv(M)


def duplicated_wheels(system: control.StateSpace) -> control.StateSpace:
    """Two identical copies of ``system`` driven by the same road input.

    Its Kalman matrix has a rank of n/2: not zero, yet the difference of the two copies
    cannot be steered, so the system is not controllable.
    """
    A, B = system.A, system.B
    zero = np.zeros_like(A)
    return control.ss(np.block([[A, zero], [zero, A]]), np.vstack([B, B]),
                      np.hstack([system.C[:1], system.C[:1]]), np.zeros((1, 1)))


def _kalman_erratum(a: QuarterCarAnalysis) -> Erratum:
    n = a.system.nstates
    pair = duplicated_wheels(a.system)
    pair_rank = int(np.linalg.matrix_rank(control.ctrb(pair.A, pair.B)))
    return Erratum(
        "quarter_car", "1.6.4-1.6.5", "Kalman criterion",
        "controllable (as rank is != 0)",
        f"controllable iff rank = n: rank [B, AB] = {a.controllability_rank} = n = {n} "
        f"(det = {fmt.number(np.linalg.det(a.controllability))} 1/s^2 != 0 is the same test "
        f"for n = 2), likewise rank [C; CA] = {a.observability_rank('y_R')}; a rank != 0 is "
        f"not enough: two such wheels on one road have rank {pair_rank} of {pair.nstates}, "
        "and their difference cannot be steered",
        "numpy matrix_rank of control.ctrb / control.obsv of state_space(), also for the "
        "block-diagonal pair of wheels")


def _inverse_erratum(a: QuarterCarAnalysis) -> Erratum:
    entries = [adjugate(a.system.A, s)[1, 0] for s in PROBE_S]
    entry = entries[0].real
    same = max(abs(e - entries[0]) for e in entries) <= 1e-9 * abs(entries[0])
    return Erratum(
        "quarter_car", "1.6.1", "entry (2, 1) of (sI - A)^-1 det(sI - A)",
        "c/m",
        f"-c/m = {fmt.number(entry)} 1/s^2 (A21 = -c/m, so sI - A = [[s, -1], [c/m, s + d/m]] "
        f"and its adjugate is [[s + d/m, 1], [-c/m, s]])"
        + ("" if same else "; WARNING: the entry depends on s"),
        "det(sI - A) inv(sI - A) of state_space() at s = "
        + " and ".join(fmt.complex_number(s) for s in PROBE_S) + " 1/s")


def _printed_transfer_function_erratum(a: QuarterCarAnalysis) -> Erratum:
    m = a.parameters["m_R"]
    y_R = list(a.system.output_labels).index("y_R")
    wrong_input = np.zeros((a.system.nstates, 1))
    wrong_input[0, 0] = 1.0 / m
    printed = control.ss(a.system.A, wrong_input, a.system.C[y_R:y_R + 1], np.zeros((1, 1)))
    tf = siso_transfer_function(printed, 0, "y_S", "y_R")
    return Erratum(
        "quarter_car", "1.6.3", "where the printed transfer function comes from",
        "(0.016 s + 0.555)/(s^2 + 33.33 s + 366.6)",
        f"(s + d/m)/(m Delta) = {fmt.transfer_function(tf)}: the first entry of "
        "C (sI - A)^-1 times 1/m, i.e. the input vector [1/m, 0]^T instead of "
        "B = [0, c_R/m]^T (truncated, not rounded, to 0.016 and 0.555)",
        "control.ss2tf of state_space()'s A and C with the input vector [1/m, 0]^T")


def quarter_car_derivation_errata(a: QuarterCarAnalysis) -> list[Erratum]:
    """Errata of sections 1.6.1 and 1.6.3-1.6.5 for a fixed-body analysis ``a``."""
    return [_inverse_erratum(a), _printed_transfer_function_erratum(a), _kalman_erratum(a)]


def _point(x: np.ndarray) -> str:
    return f"({fmt.number(x[0])}, {fmt.number(x[1])})"


def _eigenvalues(values: np.ndarray) -> str:
    return ", ".join(fmt.complex_number(v) for v in values)


def predator_prey_derivation_errata(text: PredatorPreyAnalysis) -> list[Erratum]:
    """Errata of section 2.5 for the analysis ``text`` of the set ``report_text``."""
    p = text.parameters
    co = text.equilibrium("coexistence")
    low = analyze_predator_prey(text.set_name, LOW_BIRTH_RATE)
    low_co, low_ex = low.equilibrium("coexistence"), low.equilibrium("extinction")
    return [
        Erratum("predator_prey", "2.5.1", "coexistence point", "(c2/b2, a1 c1/b1)",
                f"(c2/b2, (a1 - c1)/b1) = {_point(co.point)}; the printed a1 c1/b1 would give "
                f"x2* = {fmt.number(p['a1'] * p['c1'] / p['b1'])}",
                "fsolve on derivatives() (report_text)"),
        Erratum("predator_prey", "2.5.2", "stability of the coexistence point if a1 < c1",
                "if a1 < c1 the system would be asymptotically-stable",
                f"with a1 = {fmt.number(LOW_BIRTH_RATE['a1'])}, c1 = {fmt.number(LOW_BIRTH_RATE['c1'])} "
                f"the coexistence point is {_point(low_co.point)}, a {low_co.classification} "
                f"(eigenvalues {_eigenvalues(low_co.eigenvalues)}) outside the physical quadrant; "
                f"only the origin becomes stable, a {low_ex.classification} "
                f"(eigenvalues {_eigenvalues(low_ex.eigenvalues)})",
                "fsolve and finite-difference Jacobian of derivatives() (report_text with "
                "a1 = 0.5, c1 = 1)"),
        Erratum("predator_prey", "2.5.2", "coexistence eigenvalue and its verdict",
                "lambda1 = 0 ... unstable in this state as lambda1 value is positive",
                f"lambda = {fmt.conjugate_pair(co.eigenvalues[0])}: no eigenvalue is 0 and no real "
                f"part is positive (all are 0); a {co.classification}, not unstable: V is "
                "conserved, so the nonlinear orbits are closed",
                "eigenvalues of the finite-difference Jacobian at the coexistence point"),
    ]
