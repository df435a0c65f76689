"""The errata table against the report's algebra redone here by hand.

The report's values (Table 1-1: m = 60 kg, c_A = 2000 N/m, c_R = 20000 N/m, d = 2000 N s/m;
the text's predator-prey values a1 = 1.5, b1 = 1, c1 = 0.1, b2 = 1, c2 = 3) are typed in
here, and every expected number is derived from them with closed-form formulas.
"""

from __future__ import annotations

import math

import numpy as np
from orchestrate.course.analysis import formatting as fmt
from orchestrate.course.analysis.derivation_errata import adjugate
from orchestrate.course.analysis.errata import all_errata

M, C_A, C_R, D = 60.0, 2000.0, 20000.0, 2000.0
C = C_A + C_R
A1, B1, C1, B2, C2 = 1.5, 1.0, 0.1, 1.0, 3.0


def erratum(section: str, item: str):
    found = [e for e in all_errata() if e.section == section and e.item == item]
    assert len(found) == 1, f"no single erratum {section} {item!r}"
    return found[0]


def hand_A() -> np.ndarray:
    return np.array([[0.0, 1.0], [-C / M, -D / M]])


def test_inverse_of_sI_minus_A_has_minus_c_over_m():
    e = erratum("1.6.1", "entry (2, 1) of (sI - A)^-1 det(sI - A)")
    assert e.printed == "c/m"
    assert e.correct.startswith(f"-c/m = {fmt.number(-C / M)} 1/s^2")
    for s in (0.3, 1.0 + 4.0j, -2.0j):
        expected = np.array([[s + D / M, 1.0], [-C / M, s]])
        assert np.allclose(adjugate(hand_A(), s), expected, rtol=1e-12)


def test_printed_transfer_function_is_first_entry_times_one_over_m():
    e = erratum("1.6.3", "where the printed transfer function comes from")
    numerator = (1.0 / M, D / M ** 2)  # (s + d/m)/m
    denominator = f"s^2 + {fmt.number(D / M)} s + {fmt.number(C / M)}"
    assert f"({fmt.number(numerator[0])} s + {fmt.number(numerator[1])})/({denominator})" in e.correct
    # the report's 0.016 and 0.555 are these coefficients cut after three decimals
    assert [math.floor(1000 * v) / 1000 for v in numerator] == [0.016, 0.555]
    assert "0.016 s + 0.555" in e.printed


def test_kalman_criterion_is_rank_n():
    e = erratum("1.6.4-1.6.5", "Kalman criterion")
    A, B = hand_A(), np.array([[0.0], [C_R / M]])
    assert np.linalg.matrix_rank(np.hstack([B, A @ B])) == 2
    # two wheels on one road: a non-zero rank below n, not controllable
    A2 = np.block([[A, np.zeros((2, 2))], [np.zeros((2, 2)), A]])
    B2 = np.vstack([B, B])
    Q = np.hstack([np.linalg.matrix_power(A2, k) @ B2 for k in range(4)])
    rank = np.linalg.matrix_rank(Q)
    assert 0 < rank < 4
    assert f"rank {rank} of 4" in e.correct and "rank = n" in e.correct
    assert fmt.number(-(C_R / M) ** 2) in e.correct  # det [B, AB]


def test_coexistence_point_typo():
    e = erratum("2.5.1", "coexistence point")
    assert e.printed == "(c2/b2, a1 c1/b1)"
    assert f"= ({fmt.number(C2 / B2)}, {fmt.number((A1 - C1) / B1)})" in e.correct
    assert f"x2* = {fmt.number(A1 * C1 / B1)}" in e.correct


def test_a1_below_c1_makes_the_origin_stable_not_the_coexistence_point():
    e = erratum("2.5.2", "stability of the coexistence point if a1 < c1")
    a1, c1 = 0.5, 1.0
    x1, x2 = C2 / B2, (a1 - c1) / B1
    assert f"({fmt.number(x1)}, {fmt.number(x2)}), a saddle" in e.correct
    # J = [[0, -b1 x1*], [b2 x2*, 0]]: lambda^2 = -b1 b2 x1* x2* > 0 for x2* < 0
    lam = math.sqrt(-B1 * B2 * x1 * x2)
    assert f"eigenvalues {fmt.number(lam)}, {fmt.number(-lam)}" in e.correct
    assert (f"a stable node (eigenvalues {fmt.number(a1 - c1)}, {fmt.number(-C2)})"
            in e.correct)


def test_coexistence_eigenvalues_are_imaginary_a_center():
    e = erratum("2.5.2", "coexistence eigenvalue and its verdict")
    omega = math.sqrt((A1 - C1) * C2)
    assert f"lambda = 0 ± {fmt.number(omega)}i" in e.correct
    assert "a center, not unstable" in e.correct
