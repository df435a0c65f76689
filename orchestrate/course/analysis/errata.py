"""Errata of the report (SPEC section 4), with the correct values computed here.

The printed values are quotations from the report (data); every correct value is
computed by the analysis code from the unit's parameter sets, never typed in.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from . import formatting as fmt
from .derivation_errata import predator_prey_derivation_errata, quarter_car_derivation_errata
from .erratum import Erratum
from .orbits import REPORT_FISHING_RATES, report_fishing_runs
from .predator_prey import PredatorPreyAnalysis, analyze_predator_prey, fishing_trace
from .quarter_car import QuarterCarAnalysis, analyze_quarter_car


def quarter_car_errata(report: QuarterCarAnalysis | None = None) -> list[Erratum]:
    """Errata of section 1.6, computed for the ``report`` parameter set (fixed body)."""
    a = report if report is not None else analyze_quarter_car("report")
    p = a.parameters
    tf = a.transfers["y_R"].transfer_function
    upper = next(m for m in a.modes if m.pole.imag >= 0.0)
    m_R, c, d = p["m_R"], p["c_A"] + p["c_R"], p["d"]
    A = a.system.A
    discriminant = float(np.trace(A) ** 2 - 4.0 * np.linalg.det(A))
    overdamped = analyze_quarter_car("report", {"d": 2.0 * math.sqrt(m_R * c) * 1.25})
    over_poles = ", ".join(fmt.number(m.pole.real) for m in overdamped.modes)
    inverse, printed_origin, kalman = quarter_car_derivation_errata(a)
    return [
        inverse,
        Erratum("quarter_car", "1.6.3", "transfer function y_S -> y_R",
                "(0.016 s + 0.555)/(s^2 + 33.33 s + 366.6)", fmt.transfer_function(tf),
                "control.ss2tf of the FMU's state_space() (set `report`); equals "
                "(c_R/m)/(s^2 + (d/m) s + c/m), c = c_A + c_R"),
        printed_origin,
        Erratum("quarter_car", "1.6.3", "poles", "-16.66 + 9.43",
                fmt.conjugate_pair(upper.pole),
                "control.damp of the state-space model: both poles of the pair"),
        Erratum("quarter_car", "1.6.2", "discriminant of the characteristic polynomial",
                "(d^2/m) - 4 c/m",
                f"(d/m)^2 - 4 c/m = {fmt.number(discriminant)} 1/s^2",
                "trace(A)^2 - 4 det(A) of the state-space model"),
        Erratum("quarter_car", "1.6.2", "stability condition",
                "stable if d^2/m - 4c/m < 0, i.e. c greater than d",
                f"stable for all m, c, d > 0 (Re = -d/(2m) = {fmt.number(upper.pole.real)} 1/s); "
                f"complex poles iff d^2 < 4 m c (d^2 = {fmt.number(d ** 2)}, "
                f"4 m c = {fmt.number(4 * m_R * c)}); with d = {fmt.number(overdamped.parameters['d'])}"
                f" N s/m the poles are real ({over_poles} 1/s) and still stable",
                "poles by control.damp, also for an overdamped override of d"),
        Erratum("quarter_car", "1.6.4-1.6.5", "entry A21 used in AB and CA", "366.6",
                fmt.number(A[1, 0]), "state_space() (A21 = -c/m)"),
        kalman,
    ]


def _point(x: np.ndarray) -> str:
    return f"({fmt.number(x[0])}, {fmt.number(x[1])})"


def predator_prey_errata(text: PredatorPreyAnalysis | None = None,
                         table: PredatorPreyAnalysis | None = None) -> list[Erratum]:
    """Errata of sections 2.3-2.6, computed for the sets ``report_text`` and ``report_table``."""
    text = text if text is not None else analyze_predator_prey("report_text")
    table = table if table is not None else analyze_predator_prey("report_table")
    co_text, co_table = text.equilibrium("coexistence"), table.equilibrium("coexistence")
    ex_text, ex_table = text.equilibrium("extinction"), table.equilibrium("extinction")
    pt = table.parameters
    lam = co_text.eigenvalues[0]
    j22_table = co_table.jacobian[1, 1]
    printed_j22 = pt["b1"] * co_table.point[0] - pt["c2"]
    fishing = analyze_predator_prey("report_text", fishing=1.0)
    co_fish = fishing.equilibrium("coexistence")
    all_runs = report_fishing_runs(text.parameters)
    runs = [all_runs[(rates, "continuous")] for rates in REPORT_FISHING_RATES]
    point_typo, low_birth_rate, centre_verdict = predator_prey_derivation_errata(text)
    outcomes = "; ".join(
        f"(v1, v2) = ({r.v1:g}, {r.v2:g}): "
        + (f"{r.extinct} extinct at {fmt.number(r.t_extinct)} months" if r.extinct
           else "no extinction in 600 months, but the prey now swings between "
                f"{fmt.number(r.x[0, r.t >= r.t[-1] - 50].min())} and "
                f"{fmt.number(r.x[0, r.t >= r.t[-1] - 50].max())}")
        for r in runs)
    return [
        Erratum("predator_prey", "2.3", "Table 2-1 values of b1 and c1", "b1 = 0.1, c1 = 1",
                f"b1 = {fmt.number(text.parameters['b1'])}, c1 = {fmt.number(text.parameters['c1'])}"
                f": coexistence point {_point(co_text.point)} as in the text; Table 2-1 gives "
                f"{_point(co_table.point)}",
                "fsolve on derivatives() for sets report_text and report_table"),
        point_typo,
        Erratum("predator_prey", "2.5.1", "predator equation", "[b1 x1 - c2] x2",
                f"[b2 x1 - c2] x2: d(x2')/dx2 at {_point(co_table.point)} (report_table) is "
                f"{fmt.number(j22_table)}, the printed form gives {fmt.number(printed_j22)}",
                "finite-difference Jacobian of derivatives()"),
        Erratum("predator_prey", "2.5.2", "extinction eigenvalue lambda1 = a1 - c1", "0.5",
                f"{fmt.number(ex_text.eigenvalues.real.max())} with the text's parameters "
                f"({fmt.number(ex_table.eigenvalues.real.max())} is Table 2-1's); a saddle",
                "eigenvalues of the finite-difference Jacobian at (0, 0)"),
        Erratum("predator_prey", "2.5.2", "Jacobian entry J12", "b1 x1",
                f"-b1 x1 = {fmt.number(co_text.jacobian[0, 1])} at {_point(co_text.point)}",
                "finite-difference Jacobian of derivatives() (report_text)"),
        low_birth_rate,
        Erratum("predator_prey", "2.5.2", "coexistence eigenvalues",
                "lambda^2 - (a1 - c1) c2; lambda3 = sqrt((a1 - c1) c2)",
                f"lambda^2 + (a1 - c1) c2 = 0: lambda = ±{fmt.number(abs(lam.imag))}i, "
                f"lambda^2 = {fmt.number((lam ** 2).real)} (a {co_text.classification})",
                "eigenvalues of the finite-difference Jacobian at the coexistence point"),
        centre_verdict,
        Erratum("predator_prey", "2.6", "centre of the phase-plane oscillation",
                "oscillating around the origin",
                f"around the coexistence point {_point(co_text.point)}; the origin is a "
                f"{ex_text.classification}", "equilibria and their classification"),
        Erratum("predator_prey", "2.6.1", "why continuous fishing unbalances the system",
                "even the smallest continuous fishing rates unbalance the system",
                f"u = 1 moves the centre to {_point(co_fish.point)} and makes it an "
                f"{co_fish.classification}: trace v1 u/x1* + v2 u/x2* = "
                f"{fmt.number(fishing_trace(co_fish.point, fishing.parameters, 1.0))} 1/month > 0",
                "fsolve from the unforced point, finite-difference Jacobian (report_text, u = 1)"),
        Erratum("predator_prey", "2.6.1", "outcome of the four continuous-fishing runs",
                "cause the predator to extinct and the prey to reproduce uncontrollably",
                outcomes, "solve_ivp (DOP853) from (3, 1.4) with u = 1, 600 months"),
    ]


@lru_cache(maxsize=1)
def report_errata() -> tuple[tuple[Erratum, ...], tuple[Erratum, ...]]:
    """The errata for the report's own sets, computed once: (quarter car, predator-prey)."""
    return tuple(quarter_car_errata()), tuple(predator_prey_errata())


def all_errata() -> list[Erratum]:
    """Every erratum of the report, quarter car first."""
    quarter_car, predator_prey = report_errata()
    return [*quarter_car, *predator_prey]


def markdown(errata: list[Erratum] | list[dict[str, str]]) -> str:
    """The errata (objects or their :func:`data` records) as a Markdown table."""
    records = [e if isinstance(e, dict) else e.__dict__ for e in errata]
    rows = [(e["section"], e["item"], f"`{e['printed']}`", e["correct"], e["how"]) for e in records]
    return fmt.markdown_table(("Section", "Item", "Printed", "Correct (computed)", "How"), rows)


def data(errata: list[Erratum]) -> list[dict[str, str]]:
    """The errata as JSON-able records."""
    return [dict(e.__dict__) for e in errata]
