"""The engines run without the course: colours by cycle or mapping, studies outside the engines.

The sweep and SSP engines import and run with the ``fmus`` package blocked; the
course's colours come from :mod:`orchestrate.course.studies.colors` only when given; the
cross-check runs from its documented path.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

from orchestrate.plotting import signal_colors
from orchestrate.results import Result
from orchestrate.course.studies.colors import COLORS

REPO = Path(__file__).resolve().parents[4]


def test_signal_colors_take_the_mapping_first_and_the_cycle_for_the_rest():
    names = ["road_profile.y_S", "other.p", "predator_prey.x1", "other.q", "road_profile.y_S2"]
    colors = signal_colors(names, COLORS)
    assert colors == {"road_profile.y_S": "black", "other.p": "C0", "predator_prey.x1": "tab:green",
                      "other.q": "C1", "road_profile.y_S2": "C2"}
    assert signal_colors(["a.x", "b.x"], {"b.x": "red", "x": "blue"}) == {"a.x": "blue", "b.x": "red"}
    assert list(signal_colors([f"m.v{i}" for i in range(12)]).values()) == \
        [f"C{i % 10}" for i in range(12)]


def test_result_plot_colours_lines_from_a_mapping_or_matplotlibs_cycle():
    import matplotlib
    from matplotlib.colors import to_hex

    result = Result(np.array([0.0, 1.0]), ["quarter_car.y_R", "quarter_car.z"],
                    np.array([[0.0, 1.0], [1.0, 0.0]]))
    cycle = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    plain = result.plot().axes[0].get_lines()
    assert [to_hex(line.get_color()) for line in plain] == [to_hex(c) for c in cycle[:2]]
    mapped = result.plot(colors=COLORS).axes[0].get_lines()
    assert [to_hex(line.get_color()) for line in mapped] == [to_hex("tab:green"), to_hex(cycle[0])]


ENGINE_WITHOUT_THE_COURSE = """
import sys
sys.modules["fmus"] = None          # any import of the course's package fails
import orchestrate.sweep.engine, orchestrate.sweep.metrics, orchestrate.sweep.params
import orchestrate.sweep.store, orchestrate.sweep.pool, orchestrate.sweep.cluster
import orchestrate.sweep.study, orchestrate.plotting
import orchestrate.ssp.exporter, orchestrate.ssp.importer
from orchestrate.sweep.metrics import parse_metric, reducer_names
assert "rms_wk" not in reducer_names(), reducer_names()
try:
    parse_metric("rms_wk:car.a")
except ValueError as error:
    print(error)
"""


def test_the_sweep_and_ssp_engines_import_without_the_course():
    done = subprocess.run([sys.executable, "-c", ENGINE_WITHOUT_THE_COURSE], cwd=REPO,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "unknown reducer 'rms_wk'" in done.stdout


def test_the_crosscheck_runs_from_its_documented_path():
    done = subprocess.run([sys.executable, "-m", "orchestrate.course.studies.crosscheck", "--stop", "0.05",
                           "--tools", "roundtrip"], cwd=REPO, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.count("orchestrate (SSP import)") == 2
    assert done.stdout.count("bit-identical") == 2 and "not bit-identical" not in done.stdout
