"""Report of the predator-prey analysis: JSON-able data and Markdown text."""

from __future__ import annotations

import math

import control
import numpy as np

from . import errata as errata_module
from . import formatting as fmt
from .errors import AnalysisError
from .orbits import (REPORT_WINDOW, orbit_period, orbit_ranges, report_fishing_runs,
                     small_orbit_periods)
from .polynomials import siso_transfer_function
from .predator_prey import PredatorPreyAnalysis, fishing_trace, linearization

#: Offsets of the small orbits, started at x1* (1 + offset), x2*.
SMALL_ORBIT_OFFSETS = (0.3, 0.1, 0.01, 0.001)
V_FORMULA = "V = b2 x1 - c2 ln x1 + b1 x2 - (a1 - c1) ln x2"


def operating_point(a: PredatorPreyAnalysis, text: str) -> np.ndarray:
    """Parse ``--operating-point``: an equilibrium's name or ``X1,X2`` [thousand]."""
    names = {e.name: e.point for e in a.equilibria}
    if text in names:
        return names[text]
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 2:
        raise AnalysisError(f"--operating-point expects an equilibrium name "
                            f"({', '.join(names)}) or X1,X2 in thousands, got {text!r}")
    return np.array(values)


def _equilibrium_data(e) -> dict:
    return {"name": e.name, "point": e.point, "physical": e.physical,
            "jacobian": e.jacobian, "analytic_jacobian": e.analytic_jacobian,
            "jacobian_max_difference": float(np.max(np.abs(e.jacobian - e.analytic_jacobian))),
            "eigenvalues": e.eigenvalues, "classification": e.classification,
            "trace": e.trace, "determinant": e.determinant,
            "small_oscillation_period": e.small_oscillation_period}


def _fishing_data(a: PredatorPreyAnalysis) -> dict:
    u = a.fishing
    co = a.equilibrium("coexistence")
    runs = []
    for (rates, schedule), run in report_fishing_runs(a.parameters).items():
        late = run.t >= run.t[-1] - 50.0
        window = "window [{:g}, {:g}) months".format(*REPORT_WINDOW)
        runs.append({"v1": rates[0], "v2": rates[1],
                     "schedule": schedule if schedule == "continuous" else window,
                     "extinct": run.extinct, "t_extinct": run.t_extinct,
                     "prey_range_last_50_months": [float(run.x[0, late].min()),
                                                   float(run.x[0, late].max())],
                     "predator_range_last_50_months": [float(run.x[1, late].min()),
                                                       float(run.x[1, late].max())]})
    growth = co.growth_rate
    return {"effort": u, "coexistence": co.point, "classification": co.classification,
            "trace": co.trace, "determinant": co.determinant,
            "trace_formula": fishing_trace(co.point, a.parameters, u),
            "growth_rate": growth,
            "e_folding_time": (1.0 / growth) if growth > 0 else None,
            "report_experiments": runs}


def build(a: PredatorPreyAnalysis, point: str | None = None) -> dict:
    """Every result as JSON-able data (months, thousands).

    Parameters
    ----------
    a : PredatorPreyAnalysis
        The analysis.
    point : str, optional
        Operating point (``--operating-point``) of a linearization with transfer functions
        from u to x1, x2.
    """
    p = a.parameters
    data = {
        "unit": "predator_prey", "set": a.set_name, "fishing_effort": a.fishing,
        "parameters": {k: p[k] for k in ("a1", "b1", "c1", "b2", "c2", "v1", "v2", "x1_0", "x2_0", "K")},
        "equations": ["x1' = a1 x1 - b1 x1 x2 - c1 x1 - v1 u", "x2' = b2 x1 x2 - c2 x2 - v2 u"],
        "equilibria": [_equilibrium_data(e) for e in a.equilibria],
    }
    if a.fishing > 0.0:
        data["unforced_equilibria"] = [_equilibrium_data(e) for e in a.unforced]
    x0 = a.initial_state
    integral = {"formula": V_FORMULA, "conserved": a.has_first_integral}
    try:
        co = a.equilibrium("coexistence", forced=False)
        if min(x0) > 0 and min(co.point) > 0:
            integral.update(V_x0=a.first_integral(*x0), V_coexistence=a.first_integral(*co.point))
    except AnalysisError:
        pass
    data["first_integral"] = integral
    periods = {"small_oscillation": a.small_oscillation_period}
    if a.fishing > 0.0 and a.small_oscillation_period is not None:
        periods["with_fishing"] = a.equilibrium("coexistence").small_oscillation_period
    if a.small_oscillation_period is not None and not p.get("K", 0.0) > 0.0:
        periods["formula"] = "2 pi / sqrt((a1 - c1) c2)"
        periods["formula_value"] = 2 * math.pi / math.sqrt((p["a1"] - p["c1"]) * p["c2"])
    if a.has_first_integral and a.small_oscillation_period is not None and min(x0) > 0:
        periods["orbit_from_x0"] = orbit_period(p, x0)
        periods["small_orbits"] = [{"offset": e, "period": T}
                                   for e, T in small_orbit_periods(p, SMALL_ORBIT_OFFSETS)]
        prey, predators = orbit_ranges(p, x0)
        data["orbit_ranges"] = {"x1": list(prey), "x2": list(predators)}
    data["periods"] = periods
    if a.fishing > 0.0:
        data["fishing"] = _fishing_data(a)
    if point is not None:
        x = operating_point(a, point)
        lin = linearization(p, x, a.fishing)
        data["linearization"] = {
            "operating_point": x, "input": "u", "outputs": ["x1", "x2"],
            "A": lin.A, "B": lin.B, "C": lin.C, "D": lin.D,
            "transfer_functions": {out: siso_transfer_function(lin, i, "u", out)
                                   for i, out in enumerate(("x1", "x2"))},
            "poles": control.poles(lin)}
    data["errata"] = errata_module.data(errata_module.report_errata()[1])
    return fmt.jsonable(data)


def _point(x) -> str:
    return f"({fmt.number(x[0])}, {fmt.number(x[1])})"


def _eig(values) -> str:
    return ", ".join(fmt.complex_number(complex(v["re"], v["im"])) for v in values)


def _with_article(kind: str) -> str:
    """``a saddle``, ``an unstable focus``."""
    return f"{'an' if kind[0] in 'aeiou' else 'a'} {kind}"


def _shift_lines(a: PredatorPreyAnalysis, f: dict) -> list[str]:
    """Where fishing moves the coexistence point and what it becomes there."""
    p, u = a.parameters, a.fishing
    moved = f"With u = {fmt.number(u)} the coexistence point moves to {_point(f['coexistence'])}."
    kind = _with_article(f["classification"])
    if p.get("K", 0.0) > 0.0:
        before = _with_article(a.equilibrium("coexistence", forced=False).classification)
        return [f"{moved} Its Jacobian has trace {fmt.number(f['trace'])} 1/month and "
                f"determinant {fmt.number(f['determinant'])} 1/month^2: {kind}.  With "
                f"the carrying capacity K = {fmt.number(p['K'])} the unforced point is already "
                f"{before}, not a center, and the trace is not v1 u/x1* + v2 u/x2*.", ""]
    return [f"{moved} There f = 0 gives J11 = v1 u/x1* and J22 = v2 u/x2*, so the trace is "
            f"v1 u/x1* + v2 u/x2* = {fmt.number(f['trace_formula'])} 1/month "
            f"(finite differences: {fmt.number(f['trace'])}) while the determinant stays "
            f"positive: the center becomes {kind}.", ""]


def _period_lines(a: PredatorPreyAnalysis, per: dict) -> list[str]:
    """The small-oscillation period: about the shifted point with fishing, else the centre's."""
    unforced = (f"2π/sqrt((a1 - c1) c2) = {fmt.number(per['formula_value'], 6)} months"
                if "formula_value" in per else  # the formula holds without a carrying capacity
                f"2π/|Im λ| = {fmt.number(per['small_oscillation'], 6)} months")
    if per.get("with_fishing") is None:
        formula = f" ({unforced})" if "formula_value" in per else ""
        return [f"Small oscillations about the coexistence point: 2π/|Im λ| = "
                f"{fmt.number(per['small_oscillation'], 6)} months{formula}.", ""]
    shifted = a.equilibrium("coexistence")
    omega = abs(shifted.eigenvalues[0].imag)
    trend = ("grows (see below)" if shifted.growth_rate > 0.0 else
             "decays" if shifted.growth_rate < 0.0 else "stays")
    return [f"Small oscillations about the shifted coexistence point (u = {fmt.number(a.fishing)}): "
            f"2π/|Im λ| = {fmt.number(per['with_fishing'], 6)} months (|Im λ| = "
            f"{fmt.number(omega, 5)} 1/month); their amplitude {trend}.  Without "
            f"fishing: {unforced}.", ""]


def _parameters_section(a: PredatorPreyAnalysis, data: dict) -> list[str]:
    """Title, parameter table and equations."""
    p = a.parameters
    u = a.fishing
    title = f"fishing effort u = {fmt.number(u)}" if u > 0 else "no fishing"
    lines = [f"# Predator-prey: equilibrium and stability analysis (set `{a.set_name}`, {title})", ""]
    lines += [fmt.markdown_table(("a1", "b1", "c1", "b2", "c2", "v1", "v2", "x0"),
                                 [[fmt.number(p[k]) for k in ("a1", "b1", "c1", "b2", "c2", "v1", "v2")]
                                  + [_point(a.initial_state)]]), "",
              "Equations (time in months, populations in thousands): `"
              + "`, `".join(data["equations"]) + "`" + (f", K = {fmt.number(p['K'])}" if p["K"] > 0 else "")
              + ".", ""]
    return lines


def _equilibria_section(a: PredatorPreyAnalysis, data: dict) -> list[str]:
    """The equilibria, their Jacobians and the first integral."""
    lines = ["## Equilibria", "",
             "Roots of the FMU's `derivatives()` (scipy fsolve from the unforced points); "
             "Jacobians by central finite differences, checked against the analytic "
             "Jacobian [[a1 - c1 - b1 x2, -b1 x1], [b2 x2, b2 x1 - c2]].", ""]
    rows = []
    for e in data["equilibria"]:
        rows.append((e["name"], _point(e["point"]) + ("" if e["physical"] else " (negative: not physical)"),
                     _eig(e["eigenvalues"]), e["classification"], fmt.number(e["trace"]),
                     fmt.number(e["determinant"]), fmt.number(e["jacobian_max_difference"], 2)))
    lines += [fmt.markdown_table(("Equilibrium", "(x1, x2) [thousand]", "Eigenvalues [1/month]",
                                  "Type", "Trace", "Det", "|J_fd - J|"), rows), ""]
    for e in a.equilibria:
        lines += [fmt.matrix(e.jacobian, f"J({e.name})"), ""]
    if a.has_first_integral:
        lines += ["The coexistence point is a center of the nonlinear model too, not only of its "
                  f"linearization: `{V_FORMULA}` is constant along every orbit (u = 0, no K), "
                  "so orbits are closed level curves of V around its minimum.", ""]
    fi = data["first_integral"]
    if "V_x0" in fi:
        lines += [f"V(x0) = {fmt.number(fi['V_x0'], 6)}, V at the coexistence point (its minimum) = "
                  f"{fmt.number(fi['V_coexistence'], 6)} [1/month].", ""]
    return lines


def _periods_section(a: PredatorPreyAnalysis, data: dict) -> list[str]:
    """Small-oscillation and true periods, and the orbit's ranges (empty without a center)."""
    per = data["periods"]
    if per.get("small_oscillation") is None:
        return []
    lines = ["## Periods", ""] + _period_lines(a, per)
    if "orbit_from_x0" in per:
        lines += [f"The orbit through x0 = {_point(a.initial_state)} is far from small: its true "
                  f"period (solve_ivp, Poincaré section x2 = x2* located by an event) is "
                  f"{fmt.number(per['orbit_from_x0'], 6)} months, "
                  f"{fmt.number(100 * (per['orbit_from_x0'] / per['small_oscillation'] - 1), 3)} % "
                  f"longer.  Smaller orbits approach the linear period:", ""]
        rows = [(f"x1*(1 + {o['offset']:g}), x2*", fmt.number(o["period"], 7),
                 fmt.number(o["period"] / per["small_oscillation"] - 1, 3))
                for o in per["small_orbits"]]
        lines += [fmt.markdown_table(("Start", "Period [month]", "Relative excess"), rows), ""]
    if "orbit_ranges" in data:
        (x1_lo, x1_hi), (x2_lo, x2_hi) = data["orbit_ranges"]["x1"], data["orbit_ranges"]["x2"]
        lines += [f"On the orbit through x0 the prey x1 ranges from {fmt.number(x1_lo, 6)} to "
                  f"{fmt.number(x1_hi, 6)} thousand and the predators x2 from "
                  f"{fmt.number(x2_lo, 6)} to {fmt.number(x2_hi, 6)} thousand (roots of "
                  "V = V(x0) on the lines x2 = x2* and x1 = x1*, where x1 and x2 turn).", ""]
    return lines


def _fishing_section(a: PredatorPreyAnalysis, f: dict) -> list[str]:
    """Why fishing loses the balance, and the report's experiments."""
    lines = ["## Fishing: why the balance is lost", ""] + _shift_lines(a, f)
    if f["e_folding_time"] is not None:
        lines += [f"Small deviations grow like exp({fmt.number(f['growth_rate'])} t): they "
                  f"e-fold every {fmt.number(f['e_folding_time'])} months.  Equivalently V, "
                  "conserved without fishing, drifts upward on average (dV/dt = "
                  "u [v1 (c2/x1 - b2) + v2 ((a1 - c1)/x2 - b1)], whose orbit average is "
                  "positive because the average of 1/x exceeds 1/average of x), so the "
                  "orbits spiral out until one population touches zero, which is "
                  "absorbing.  A window of fishing moves the system to a larger closed "
                  "orbit and stops; it does not drive it to extinction.", ""]
    lines += ["The report's experiments (start at the unforced point, u = 1, 600 months, "
              "solve_ivp):", ""]
    rows = [(r["v1"], r["v2"], r["schedule"],
             f"{r['extinct']} at {fmt.number(r['t_extinct'])} months" if r["extinct"] else "none",
             "-" if r["extinct"] else "{} to {}".format(*(fmt.number(v) for v in r["prey_range_last_50_months"])))
            for r in f["report_experiments"]]
    lines += [fmt.markdown_table(("v1", "v2", "Fishing", "First extinction",
                                  "Prey range, last 50 months"), rows), ""]
    return lines


def _linearization_section(lin: dict) -> list[str]:
    """A, B and the transfer functions about the operating point."""
    lines = [f"## Linearization about {_point(lin['operating_point'])}", "",
             "Deviation variables; input u [1], outputs x1, x2 [thousand]:", "",
             fmt.matrix(np.array(lin["A"]), "A"), "", fmt.matrix(np.array(lin["B"]), "B"), ""]
    rows = [(f"{out}/u", f"`{fmt.rational(tf['num'], tf['den'])}`") for out, tf in lin["transfer_functions"].items()]
    return lines + [fmt.markdown_table(("Transfer function", "G(s)"), rows), ""]


def markdown(a: PredatorPreyAnalysis, data: dict, figures: list[str] = ()) -> str:
    """The analysis as a readable Markdown report (also what the terminal shows)."""
    lines = _parameters_section(a, data) + _equilibria_section(a, data) + _periods_section(a, data)
    if "fishing" in data:
        lines += _fishing_section(a, data["fishing"])
    if "linearization" in data:
        lines += _linearization_section(data["linearization"])
    lines += ["## Errata of the report (section 2)", "", errata_module.markdown(data["errata"]), ""]
    if figures:
        lines += ["## Figures", ""] + [f"![{f}]({f})" for f in figures] + [""]
    return "\n".join(lines)
