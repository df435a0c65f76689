"""The ``orchestrate analyze`` command: outputs, JSON, figures, errors, the docs page."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from orchestrate.course.analysis.docs import DOC, render
from tests.helpers.cli import run_analyze

ROOT = Path(__file__).resolve().parents[4]


def test_quarter_car_json_and_files(tmp_path, capsys):
    status, out, err = run_analyze(["quarter_car", "--set", "passenger_car", "--format", "json",
                            "-o", str(tmp_path)], capsys)
    assert status == 0 and err == ""
    data = json.loads(out)
    assert data["case"].startswith("two-mass") and len(data["A"]) == 4
    assert data["controllability"]["rank"] == 4
    assert json.loads((tmp_path / "quarter_car_analysis.json").read_text())["modes"] == data["modes"]
    text = (tmp_path / "quarter_car_analysis.md").read_text()
    assert "## Transfer functions" in text and "## Errata" in text
    for name in data["figures"]:
        assert (tmp_path / name).stat().st_size > 10_000  # a real PNG, not an empty canvas


def test_fixed_body_says_body_outputs_are_zero(capsys):
    status, out, _ = run_analyze(["quarter_car", "--set", "passenger_car", "--fixed-body"], capsys)
    assert status == 0
    assert "y_A/y_S | identically zero" in out
    assert "333.3/(s^2 + 33.33 s + 366.7)" in out  # the errata table is part of the report


def test_param_override_changes_the_result(capsys):
    _, out, _ = run_analyze(["quarter_car", "--param", "d=0", "--format", "json"], capsys)
    data = json.loads(out)
    assert all(abs(m["pole"]["re"]) < 1e-12 for m in data["modes"])  # undamped: on the axis
    assert data["parameters"]["d"] == 0.0


def test_predator_prey_with_fishing_and_operating_point(capsys):
    status, out, _ = run_analyze(["predator_prey", "--fishing", "--operating-point", "coexistence",
                          "--format", "json", "--no-figures"], capsys)
    assert status == 0
    data = json.loads(out)
    co = next(e for e in data["equilibria"] if e["name"] == "coexistence")
    assert co["classification"] == "unstable focus"
    assert data["fishing"]["trace_formula"] > 0
    assert set(data["linearization"]["transfer_functions"]) == {"x1", "x2"}
    assert {e["section"] for e in data["errata"]} >= {"2.3", "2.5.2"}


@pytest.mark.parametrize("argv, message", [
    (["quarter_car", "--set", "nope"], "no parameter set 'nope'"),
    (["quarter_car", "--param", "m_R=-5"], "m_R"),
    (["quarter_car", "--param", "m_R"], "NAME=VALUE"),
    (["quarter_car", "--fishing"], "--fishing applies to predator_prey"),
    (["quarter_car", "--operating-point", "coexistence"], "quarter car is linear"),
    (["predator_prey", "--transfer-function"], "nonlinear"),
    (["predator_prey", "--two-mass"], "apply to quarter_car"),
    (["predator_prey", "--operating-point", "6,2"], "not an equilibrium"),
    (["predator_prey", "--operating-point", "somewhere"], "--operating-point expects"),
    (["predator_prey", "--fishing", "-1"], "fishing effort"),
    (["bicycle"], "unknown unit 'bicycle'"),
])
def test_bad_input_exits_2_with_a_message(argv, message, capsys):
    status, out, err = run_analyze(argv, capsys)
    assert status == 2 and out == ""
    assert err.startswith("orchestrate analyze: error: ") and message in err
    assert "Traceback" not in err


def test_docs_page_is_generated_and_up_to_date():
    assert (ROOT / DOC).read_text() == render(None), \
        "docs/analysis.md is stale: run python -m orchestrate.course.analysis.docs"
