"""The two parameter studies: the fishing map and the suspension design.

Each study is a base case (System plus experiment), its default axes and metrics
and a ``report(table, out_dir)`` that writes its figures and a summary.  They run
from the command line (``orchestrate sweep fishing_map -o DIR``) or from Python::

    study = fishing_map_study()
    outcome = run_sweep(study.sweep(), "out/fishing_map")
    study.report(outcome.table, "out/fishing_map")

Functions for listing them with the scenarios: :func:`fishing_map_case`,
:func:`suspension_design_case` (scenario-case-like :class:`BaseCase` objects),
:func:`fishing_map_study`, :func:`suspension_design_study`, and :data:`STUDIES`.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from fmus import fmu_path

from ..files import atomic_path
from ..structure import System
from .engine import BaseCase, Sweep

#: The report's four continuous-fishing cases (v1, v2) [thousand/month].
REPORT_CASES = ((0.01, 0.01), (0.1, 0.1), (0.1, 0.0), (0.0, 0.1))
#: Below one animal (populations are in thousands).
ONE_ANIMAL = 0.001

#: Suspension study: start-up transient skipped, end of the averaging window [s].
SUSPENSION_T1, SUSPENSION_T2 = 6.0, 36.0
#: The suspension study's road (road_profile parameters).
SUSPENSION_ROAD = {"kind": "iso8608", "iso_class": "C", "speed": 20.0, "seed": 1}


@dataclass
class Study:
    """A named parameter study: base case, default axes and metrics, and its report."""

    name: str
    description: str
    base: BaseCase
    axes: list
    metrics: list
    report: Callable = field(repr=False, default=None)

    def sweep(self, axes: list | None = None, metrics: list | None = None, **options) -> Sweep:
        """The study's sweep (default axes and metrics unless given; ``points=`` for explicit runs)."""
        if options.get("points") is not None:
            axes = []
        else:
            axes = list(axes or self.axes)
        return Sweep(self.base, axes=axes, metrics=list(metrics or self.metrics), **options)


# -- fishing map -----------------------------------------------------------------------
def fishing_map_case(step_size: float = 0.5) -> BaseCase:
    """Predator-prey from the equilibrium (3, 1.4) under constant fishing u = 1, 600 months.

    The predator_prey unit integrates internally with error control and locates
    extinctions inside the step, so the communication step (0.5 month) only sets the
    resolution of the recorded trajectory, not the extinction times.
    """
    system = System()
    system.add("fishing_input", fmu_path("fishing_input"), {"kind": "constant", "value": 1.0})
    system.add("predator_prey", fmu_path("predator_prey"), {"x1_0": 3.0, "x2_0": 1.4},
               parameter_set="report_text")
    system.connect("fishing_input.u", "predator_prey.u")
    return BaseCase(system, start_time=0.0, stop_time=600.0, step_size=step_size,
                    algorithm="jacobi", name="fishing_map")


FISHING_METRICS = [
    "t_predator_extinct=final:predator_prey.t_predator_extinct",
    "t_prey_extinct=final:predator_prey.t_prey_extinct",
    f"t_predator_below_one=first_time:predator_prey.x2<{ONE_ANIMAL}",
    f"t_prey_below_one=first_time:predator_prey.x1<{ONE_ANIMAL}",
    "min_predator=min:predator_prey.x2",
    "max_prey=max:predator_prey.x1",
]


def fishing_map_study(points: int = 21) -> Study:
    """(v1, v2) over [0, 0.1]^2 on a points x points grid (21: steps of 0.005)."""
    return Study("fishing_map", "extinction times over the fishing rates (v1, v2), u = 1, "
                 "from the equilibrium (3, 1.4), 600 months", fishing_map_case(),
                 [f"predator_prey.v1=0:0.1:{points}", f"predator_prey.v2=0:0.1:{points}"],
                 list(FISHING_METRICS), report=fishing_map_report)


def fishing_map_report(table, out_dir: str | Path) -> list[Path]:
    """Heat maps of the extinction times with the report's four cases; summary JSON."""
    from .figures import fishing_map_figure

    out = Path(out_dir)
    needed = {"predator_prey.v1", "predator_prey.v2", "t_predator_extinct", "t_prey_extinct"}
    if not needed <= set(table.columns):
        return []
    paths = [fishing_map_figure(table, out / "figures" / "fishing_map.png", REPORT_CASES)]
    cases = []
    for v1, v2 in REPORT_CASES:
        hit = table[(abs(table["predator_prey.v1"] - v1) < 1e-12) & (abs(table["predator_prey.v2"] - v2) < 1e-12)]
        if len(hit):
            row = hit.iloc[0]
            cases.append({"v1": v1, "v2": v2, **{k: _json(row[k]) for k in table.columns
                                                  if k not in ("run", "predator_prey.v1", "predator_prey.v2")}})
    summary = out / "fishing_map_summary.json"
    with atomic_path(summary) as tmp:
        tmp.write_text(json.dumps({"report_cases": cases, "runs": len(table)}, indent=1))
    return paths + [summary]


def _json(value):
    if hasattr(value, "item"):
        value = value.item()
    return None if isinstance(value, float) and math.isnan(value) else value


# -- suspension design ------------------------------------------------------------------
def suspension_design_case(stop_time: float = SUSPENSION_T2, seed: int = 1) -> BaseCase:
    """Two-mass quarter car (passenger_car) on an ISO 8608 class-C road at 20 m/s.

    The road's height and slope are both connected, so the car sees the road as a
    first-order hold over each 1 ms step.
    """
    system = System()
    system.add("road_profile", fmu_path("road_profile"), {**SUSPENSION_ROAD, "seed": seed})
    system.add("quarter_car", fmu_path("quarter_car"), {"fixed_body": False},
               parameter_set="passenger_car")
    system.connect("road_profile.y_S", "quarter_car.y_S")
    system.connect("road_profile.dy_S", "quarter_car.dy_S")
    return BaseCase(system, start_time=0.0, stop_time=stop_time, step_size=0.001,
                    algorithm="jacobi", name="suspension_design")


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
                 suspension_metrics(), report=suspension_design_report)


#: Simulated column -> analytic output name (orchestrate.sweep.ride).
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
    from .figures import suspension_figure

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


#: Studies by name.
STUDIES: dict[str, Callable[[], Study]] = {
    "fishing_map": fishing_map_study,
    "suspension_design": suspension_design_study,
}


def get_study(name: str) -> Study | None:
    """The study called ``name``, or None."""
    factory = STUDIES.get(name)
    return factory() if factory is not None else None
