"""Report of the quarter-car analysis: JSON-able data and Markdown text."""

from __future__ import annotations

import numpy as np

from fmus.runtime import quarter_car as qc

from . import errata as errata_module
from . import formatting as fmt
from .quarter_car import (OUTPUT_UNITS, TRANSFER_OUTPUTS, QuarterCarAnalysis, frequency_response,
                          road_step_response)

#: The report's road: 0.1 m from t = 1 s to t = 4 s, simulated for 8 s.
REPORT_ROAD = {"amplitude": 0.1, "t_on": 1.0, "t_off": 4.0, "duration": 8.0}
#: Frequency grid of the Bode plot and the resonance search [rad/s].
OMEGA = np.logspace(-1, 3, 4001)


def road_response(a: QuarterCarAnalysis, samples: int = 8001) -> tuple[np.ndarray, dict]:
    """Outputs for the report's road (time grid [s], output name -> values)."""
    t = np.linspace(0.0, REPORT_ROAD["duration"], samples)
    return t, road_step_response(a.system, t, REPORT_ROAD["amplitude"], REPORT_ROAD["t_on"],
                                 REPORT_ROAD["t_off"])


def resonances(a: QuarterCarAnalysis) -> dict[str, dict[str, float]]:
    """Largest gain of each non-zero transfer function and where it occurs."""
    peaks = {}
    for out, tr in a.transfers.items():
        if tr.identically_zero:
            continue
        gain = np.abs(frequency_response(a.system, out, OMEGA))
        i = int(np.argmax(gain))
        peaks[out] = {"peak_gain": float(gain[i]), "omega": float(OMEGA[i]),
                      "frequency_hz": float(OMEGA[i] / (2 * np.pi)), "unit": tr.unit}
    return peaks


def build(a: QuarterCarAnalysis) -> dict:
    """Every result of the analysis as JSON-able data (SI units, stated per field)."""
    n = a.system.nstates
    t, y = road_response(a)
    step = {}
    for out in ("y_R", "v_R", "y_A", "a_A"):
        i = int(np.argmax(np.abs(y[out])))
        step[out] = {"peak": float(y[out][i]), "t_peak": float(t[i]), "unit": OUTPUT_UNITS[out],
                     "before_drop": float(y[out][np.searchsorted(t, REPORT_ROAD["t_off"]) - 1])}
    return fmt.jsonable({
        "unit": "quarter_car",
        "set": a.set_name,
        "case": "fixed body (2 states)" if a.fixed_body else "two-mass (4 states)",
        "parameters": {k: a.parameters[k] for k in ("m_A", "m_R", "c_A", "c_R", "d", "fixed_body")},
        "parameter_units": {k: qc.SPEC.variable(k).unit for k in ("m_A", "m_R", "c_A", "c_R", "d")},
        "states": list(a.state_names), "inputs": ["y_S"], "outputs": list(qc.OUTPUT_NAMES),
        "A": a.system.A, "B": a.system.B, "C": a.system.C, "D": a.system.D,
        "linearization_check": {
            "method": "central finite differences of derivatives() and outputs() at rest",
            "max_relative_difference": a.linearization_error},
        "transfer_functions": {
            out: {"identically_zero": tr.identically_zero, "dc_gain": tr.dc_gain, "unit": tr.unit,
                  **({"num": None, "den": None, "text": "0"} if tr.identically_zero
                     else fmt.jsonable(tr.transfer_function))}
            for out, tr in a.transfers.items()},
        "modes": [{"pole": m.pole, "natural_frequency": m.natural_frequency,
                   "natural_frequency_hz": m.natural_frequency_hz, "damping_ratio": m.damping_ratio}
                  for m in a.modes],
        "asymptotically_stable": a.asymptotically_stable,
        "controllability": {"matrix": a.controllability, "rank": a.controllability_rank,
                            "states": n, "controllable": a.controllability_rank == n},
        "observability": {out: {"matrix": a.observability[out], "rank": a.observability_rank(out),
                                "observable": a.observability_rank(out) == n}
                          for out in TRANSFER_OUTPUTS},
        "road_step_response": {"road": REPORT_ROAD, "outputs": step},
        "resonances": resonances(a),
        "errata": errata_module.data(errata_module.report_errata()[0]),
    })


def dc_gain_sentence(gain: float) -> str:
    """What the fixed-body DC gain ``c_R/(c_A + c_R)`` of y_R means for the tyre path.

    The tyre settles below the road only when the shown gain is below 1; a gain that
    shows as 1 means the offset is below the report's precision.
    """
    shown = fmt.number(gain)
    if shown == fmt.number(1.0):
        return (f"DC gain of y_R: c_R/(c_A + c_R) = {shown}: the tyre path settles on the road "
                f"(offset c_A/(c_A + c_R) = {fmt.number(1.0 - gain)} of the road step).")
    return (f"DC gain of y_R: c_R/(c_A + c_R) = {shown}: the tyre path settles "
            f"{fmt.number(1.0 - gain)} of the road step below the road because the suspension "
            "spring pulls the wheel towards the (fixed) body.")


def _parameters_section(a: QuarterCarAnalysis, data: dict) -> list[str]:
    """Title and parameter table."""
    p = a.parameters
    units = data["parameter_units"]
    lines = [f"# Quarter car: linear analysis (set `{a.set_name}`, {data['case']})", ""]
    shown = ["m_R", "c_A", "c_R", "d"] if a.fixed_body else ["m_A", "m_R", "c_A", "c_R", "d"]
    lines += [fmt.markdown_table(("Parameter", "Value", "Unit"),
                                 [(k, fmt.number(p[k], 6), units[k]) for k in shown]), ""]
    return lines


def _state_space_section(a: QuarterCarAnalysis) -> list[str]:
    """Equations and the matrices A, B, C, D."""
    eq = ("m_R y_R'' + d y_R' + (c_A + c_R) y_R = c_R y_S (body held still, y_A = 0)"
          if a.fixed_body else
          "m_A y_A'' = -c_A (y_A - y_R) - d (y_A' - y_R');  "
          "m_R y_R'' = c_A (y_A - y_R) + d (y_A' - y_R') - c_R (y_R - y_S)")
    lines = ["## State-space model", "", f"Equations: `{eq}`.", "",
             f"State x = ({', '.join(a.state_names)}) [m, m/s], input u = y_S [m], outputs "
             f"({', '.join(qc.OUTPUT_NAMES)}).  A, B, C, D come from the FMU's own "
             f"`state_space()`; a central finite-difference linearization of `derivatives()` "
             f"and `outputs()` agrees to {fmt.number(a.linearization_error, 2)} (relative).", "",
             fmt.matrix(a.system.A, "A"), "", fmt.matrix(a.system.B, "B"), "",
             fmt.matrix(a.system.C, "C", row_labels=qc.OUTPUT_NAMES), "",
             fmt.matrix(a.system.D, "D", row_labels=qc.OUTPUT_NAMES), ""]
    return lines


def _transfer_section(a: QuarterCarAnalysis) -> list[str]:
    """Transfer functions from the road height and their DC gains."""
    lines = ["## Transfer functions from the road height y_S", ""]
    rows = []
    for out, tr in a.transfers.items():
        if tr.identically_zero:
            rows.append((f"{out}/y_S", "identically zero: the body is held still "
                         "(fixed_body), so this output never responds to the road", "0", tr.unit))
        else:
            rows.append((f"{out}/y_S", f"`{fmt.transfer_function(tr.transfer_function)}`",
                         fmt.number(tr.dc_gain), tr.unit))
    lines += [fmt.markdown_table(("Transfer function", "G(s)", "DC gain", "Unit"), rows), ""]
    if a.fixed_body:
        lines += [dc_gain_sentence(a.transfers["y_R"].dc_gain), ""]
    return lines


def _poles_section(a: QuarterCarAnalysis) -> list[str]:
    """Poles, natural frequencies, damping ratios and stability."""
    lines = ["## Poles, natural frequencies, damping", ""]
    rows = [(fmt.complex_number(m.pole), fmt.number(m.natural_frequency),
             fmt.number(m.natural_frequency_hz), fmt.number(m.damping_ratio)) for m in a.modes]
    lines += [fmt.markdown_table(("Pole [1/s]", "ω_n [rad/s]", "f_n [Hz]", "ζ"), rows), ""]
    lines += [("Asymptotically stable: every pole has a negative real part." if a.asymptotically_stable
               else "NOT asymptotically stable."), ""]
    return lines


def _kalman_section(a: QuarterCarAnalysis) -> list[str]:
    """Kalman controllability and observability ranks."""
    n = a.system.nstates
    lines = ["## Kalman controllability and observability", "",
             f"Controllability matrix {'[B, AB]' if n == 2 else f'[B, AB, ..., A^{n - 1}B]'} from y_S: rank "
             f"{a.controllability_rank} of {n} "
             f"({'controllable' if a.controllability_rank == n else 'not controllable'}).", "",
             fmt.matrix(a.controllability, "Q_c"), ""]
    rows = [(out, a.observability_rank(out),
             "observable" if a.observability_rank(out) == n else
             ("not observable: the output is identically zero" if a.transfers[out].identically_zero
              else "not observable"))
            for out in TRANSFER_OUTPUTS]
    lines += ["Observability matrix [C; CA; ...; CA^(n-1)] for each single output:", "",
              fmt.markdown_table(("Measured output", f"Rank (of {n})", "Verdict"), rows), "",
              fmt.matrix(a.observability["y_R"], "Q_o(y_R)"), ""]
    return lines


def _road_section(a: QuarterCarAnalysis, data: dict) -> list[str]:
    """Peaks of the response to the report's road."""
    road = data["road_step_response"]
    lines = ["## Response to the report's road", "",
             f"Road y_S = {road['road']['amplitude']} m from t = {road['road']['t_on']} s to "
             f"{road['road']['t_off']} s (control.step_response, superposed):", ""]
    rows = [(out, fmt.number(v["peak"]), fmt.number(v["t_peak"]), fmt.number(v["before_drop"]),
             v["unit"]) for out, v in road["outputs"].items()
            if not (a.fixed_body and out in ("y_A", "a_A"))]
    lines += [fmt.markdown_table(("Output", "Largest |value|", "at t [s]", "at t = 4 s", "Unit"), rows), ""]
    return lines


def _frequency_section(data: dict) -> list[str]:
    """Resonance peaks of the frequency response (empty without resonances)."""
    if not data["resonances"]:
        return []
    lines = ["## Frequency response", ""]
    rows = [(f"{out}/y_S", fmt.number(v["peak_gain"]), v["unit"], fmt.number(v["omega"]),
             fmt.number(v["frequency_hz"])) for out, v in data["resonances"].items()]
    lines += [fmt.markdown_table(("Transfer function", "Peak |G|", "Unit", "at ω [rad/s]", "f [Hz]"),
                                 rows), ""]
    return lines


def markdown(a: QuarterCarAnalysis, data: dict, figures: list[str] = ()) -> str:
    """The analysis as a readable Markdown report (also what the terminal shows)."""
    lines = (_parameters_section(a, data) + _state_space_section(a) + _transfer_section(a)
             + _poles_section(a) + _kalman_section(a) + _road_section(a, data) + _frequency_section(data))
    lines += ["## Errata of the report (section 1.6)", "",
              errata_module.markdown(data["errata"]), ""]
    if figures:
        lines += ["## Figures", ""] + [f"![{f}]({f})" for f in figures] + [""]
    return "\n".join(lines)
