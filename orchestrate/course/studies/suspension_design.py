"""The suspension design: comfort versus road holding over spring rate and damping.

    study = suspension_design_study()
    outcome = run_sweep(study.sweep(), "out/suspension")
    study.report(outcome.table, "out/suspension")

or ``orchestrate sweep suspension_design -o DIR`` (see :mod:`.sweeps`).  The report
checks every design against the analytic RMS values of :mod:`.ride`.

Importing this module adds the reducer ``rms_wk`` of its comfort metric to the sweep
metrics (:func:`orchestrate.sweep.metrics.register_weighted_rms`): the RMS of the
ISO 2631-1 Wk-weighted signal (:func:`.comfort.wk_filter`), e.g. ``rms_wk:quarter_car.a_A@6``.
"""

from __future__ import annotations

import json
from pathlib import Path

from ...case import Case
from ...experiment import Experiment
from ...files import atomic_path
from ..scenarios.quarter_car import road_and_car
from ...sweep.metrics import register_weighted_rms
from ...sweep.study import Study
from .comfort import wk_filter

#: RMS of the Wk-weighted signal (vertical whole-body vibration), for the comfort metric.
register_weighted_rms("rms_wk", wk_filter)

#: Start-up transient skipped, end of the averaging window [s].
SUSPENSION_T1, SUSPENSION_T2 = 6.0, 36.0
#: The study's road (road_profile parameters).
SUSPENSION_ROAD = {"kind": "iso8608", "iso_class": "C", "speed": 20.0, "seed": 1}


def suspension_design_case(stop_time: float = SUSPENSION_T2, seed: int = 1) -> Case:
    """Two-mass quarter car (passenger_car) on an ISO 8608 class-C road at 20 m/s.

    The road's height and slope are both connected, so the car sees the road as a
    first-order hold over each 1 ms step.
    """
    system = road_and_car({**SUSPENSION_ROAD, "seed": seed}, "passenger_car", {"fixed_body": False})
    return Case(system, Experiment(start_time=0.0, stop_time=stop_time, step_size=0.001,
                                   algorithm="jacobi"), name="suspension_design")


def suspension_metrics(t1: float = SUSPENSION_T1) -> list[str]:
    """RMS over t >= t1: Wk-weighted and plain body acceleration, tyre load, travel."""
    return [f"a_w_rms=rms_wk:quarter_car.a_A@{t1:g}", f"a_A_rms=rms:quarter_car.a_A@{t1:g}",
            f"F_tyre_rms=rms:quarter_car.F_tyre@{t1:g}",
            f"deflection_rms=rms:quarter_car.deflection@{t1:g}"]


def suspension_design_study(points: int = 5) -> Study:
    """c_A over 8000..32000 N/m and d over 600..4800 N s/m, log-spaced, points x points."""
    return Study("suspension_design", "comfort (ISO 2631-1 Wk RMS body acceleration) versus "
                 "road holding (RMS dynamic tyre load) over spring rate c_A and damping d, "
                 "ISO 8608 class C at 20 m/s", suspension_design_case(),
                 [f"quarter_car.c_A=8000:32000:{points}:log", f"quarter_car.d=600:4800:{points}:log"],
                 suspension_metrics(), report=suspension_design_report,
                 examples=("suspension_design -o out/suspension",
                           "suspension_design --param quarter_car.d=500:5000 --random 20 "
                           "--seed 1 --metric rms:quarter_car.a_A@6 -o out/random"))


#: Simulated column -> analytic output name (:mod:`.ride`).
SUSPENSION_COLUMNS = {"a_w_rms": "a_A_wk", "a_A_rms": "a_A", "F_tyre_rms": "F_tyre",
                      "deflection_rms": "deflection"}


def suspension_comparison(table, t1: float = SUSPENSION_T1, t2: float = SUSPENSION_T2,
                          road: dict | None = None, spread_samples: int = 100) -> list[dict]:
    """Per design and output: simulated, Lyapunov, band-limited, exact-window RMS and spread."""
    from . import ride

    road = {**SUSPENSION_ROAD, **(road or {})}
    rows = []
    for _, run in table.iterrows():
        if run["status"] != "completed":
            continue
        p = {"c_A": float(run.get("quarter_car.c_A", 16000.0)), "d": float(run.get("quarter_car.d", 1000.0))}
        lyap = ride.lyapunov_rms(p, road["iso_class"], road["speed"])
        band = ride.band_rms(p, road)
        window = ride.window_rms(p, road, t1, t2)
        spread = ride.window_spread(p, road, t1, t2, samples=spread_samples)
        for column, output in SUSPENSION_COLUMNS.items():
            if column not in table.columns:
                continue
            sim = float(run[column])
            rows.append({"c_A": p["c_A"], "d": p["d"], "output": output, "simulated": sim,
                         "lyapunov": lyap[output], "band_limited": band[output],
                         "window_exact": window[output], "band_bias": band[output] / lyap[output] - 1,
                         "sampling_error": spread[output], "sim_vs_lyapunov": sim / lyap[output] - 1,
                         "sim_vs_window": sim / window[output] - 1})
    return rows


def suspension_design_report(table, out_dir: str | Path) -> list[Path]:
    """Carpet plot (comfort vs road holding) with Lyapunov cross-check; comparison JSON."""
    from .sweep_figures import suspension_figure

    out = Path(out_dir)
    needed = {"quarter_car.c_A", "quarter_car.d", "a_w_rms", "F_tyre_rms", "deflection_rms"}
    if not needed <= set(table.columns):
        return []
    comparison = suspension_comparison(table)
    path = suspension_figure(table, out / "figures" / "suspension_design.png")
    summary = out / "suspension_design_comparison.json"
    worst = {}
    for row in comparison:
        k = row["output"]
        ratio = abs(row["sim_vs_lyapunov"] - row["band_bias"]) / row["sampling_error"]
        worst[k] = {"max_abs_sim_vs_window": max(worst.get(k, {}).get("max_abs_sim_vs_window", 0.0),
                                                 abs(row["sim_vs_window"])),
                    "max_sigma_sim_vs_lyapunov": max(worst.get(k, {}).get("max_sigma_sim_vs_lyapunov", 0.0), ratio)}
    with atomic_path(summary) as tmp:
        tmp.write_text(json.dumps({"window_s": [SUSPENSION_T1, SUSPENSION_T2], "worst": worst,
                                   "designs": comparison}, indent=1))
    return [path, summary]
