"""The fishing map: extinction times of predator-prey over the fishing rates (v1, v2).

    study = fishing_map_study()
    outcome = run_sweep(study.sweep(), "out/fishing_map")
    study.report(outcome.table, "out/fishing_map")

or ``orchestrate sweep fishing_map -o DIR`` (see :mod:`.sweeps`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from ...case import Case
from ...experiment import Experiment
from ...files import atomic_path
from ..scenarios.predator_prey import fishing_system
from ...sweep.study import Study

#: The report's four continuous-fishing cases (v1, v2) [thousand/month].
REPORT_CASES = ((0.01, 0.01), (0.1, 0.1), (0.1, 0.0), (0.0, 0.1))
#: Below one animal (populations are in thousands).
ONE_ANIMAL = 0.001


def fishing_map_case(step_size: float = 0.5) -> Case:
    """Predator-prey from the equilibrium (3, 1.4) under constant fishing u = 1, 600 months.

    The predator_prey unit integrates internally with error control and locates
    extinctions inside the step, so the communication step (0.5 month) only sets the
    resolution of the recorded trajectory, not the extinction times.
    """
    system = fishing_system({"kind": "constant", "value": 1.0}, {"x1_0": 3.0, "x2_0": 1.4})
    return Case(system, Experiment(start_time=0.0, stop_time=600.0, step_size=step_size,
                                   algorithm="jacobi"), name="fishing_map")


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
                 list(FISHING_METRICS), report=fishing_map_report,
                 examples=("fishing_map --param predator_prey.v1=0:0.1:11 "
                           "--param predator_prey.v2=0:0.1:11 -o out/fish",))


def fishing_map_report(table, out_dir: str | Path) -> list[Path]:
    """Heat maps of the extinction times with the report's four cases; summary JSON."""
    from .sweep_figures import fishing_map_figure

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
