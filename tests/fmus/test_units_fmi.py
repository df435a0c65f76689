"""FMI conformance of every unit: validation, model description, state, refusals, coexistence.

What a tool relies on: ``fmpy validate`` finds no problem; Reals carry units that
are defined; the declared output dependencies are the true ones (checked by
perturbing each input); FMU state restores the future bit for bit (directly and
through serialization, also into a fresh instance); bad parameters are refused
at initialization with an fmi2Error log message naming the parameter and its
allowed range, after which doStep returns fmi2Discard with terminated and the
instance can still be reset or freed.
"""

from __future__ import annotations

import ast
import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from fmus import UNITS
from fmus.build import build_unit

ROOT = Path(__file__).resolve().parents[2]
FMI_DISCARD = 2
FMI_ERROR = 3


# -- model description ------------------------------------------------------------------

@pytest.mark.parametrize("name", UNITS)
def test_fmpy_validate_command_finds_no_problem(fmu_paths, name):
    script = Path(sys.executable).with_name("fmpy")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "fmpy"]
    run = subprocess.run([*command, "validate", str(fmu_paths[name])], capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "No problems found" in run.stdout
    assert validate_fmu(str(fmu_paths[name])) == []


@pytest.mark.parametrize("name", UNITS)
def test_model_description_is_complete(fmu_paths, name):
    md = read_model_description(str(fmu_paths[name]))
    defined = {u.name for u in md.unitDefinitions}
    for v in md.modelVariables:
        assert v.description, f"{v.name} has no description"
        if v.type == "Real":
            assert v.unit, f"Real {v.name} has no unit"
            assert v.unit in defined, f"unit {v.unit} of {v.name} is not in UnitDefinitions"
    experiment = md.defaultExperiment
    assert experiment is not None
    assert experiment.startTime is not None and experiment.stopTime is not None
    assert float(experiment.stopTime) > float(experiment.startTime)
    assert float(experiment.stepSize) > 0
    cs = md.coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert {u.variable.name for u in md.initialUnknowns} >= {v.name for v in outputs}
    assert [u.variable.name for u in md.outputs] == [v.name for v in outputs]
    assert md.guid and md.description


# -- honest output dependencies ------------------------------------------------------------

#: Two values of each input, and parameters that make every output meaningful.
PERTURBATIONS = {
    "quarter_car": ({"fixed_body": False}, {"y_S": (0.02, 0.07), "dy_S": (0.0, 0.5)}),
    "predator_prey": ({}, {"u": (0.0, 1.0)}),
}


@pytest.mark.parametrize("name", UNITS)
def test_declared_output_dependencies_are_the_true_ones(open_unit, name):
    """Changing an input changes exactly the outputs that declare it (same time, no step)."""
    parameters, inputs = PERTURBATIONS.get(name, ({}, {}))
    unit = open_unit(name)
    md = unit.description
    declared = {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.outputs}
    if not inputs:
        assert all(not deps for deps in declared.values())  # generators have no inputs
        return
    unit.initialize(**parameters)
    unit.set(**{k: v[0] for k, v in inputs.items()})
    assert unit.step(0.0, 0.05) == 0
    for input_name, (first, second) in inputs.items():
        unit.set(**{input_name: first})
        before = unit.outputs()
        unit.set(**{input_name: second})
        after = unit.outputs()
        unit.set(**{input_name: first})
        changed = {n for n in before if before[n] != after[n]}
        claims = {n for n, deps in declared.items() if input_name in deps}
        assert changed == claims, f"{name}: {input_name} changes {changed}, declared {claims}"


# -- FMU state ------------------------------------------------------------------------------

def _table(tmp_path: Path) -> str:
    path = tmp_path / "road_table.csv"
    path.write_text("t,y\n0,0\n0.3,0.02\n0.6,-0.01\n1.2,0.0\n")
    return str(path)


#: name -> (parameters, input schedule t -> inputs, step size, steps before the snapshot,
#: steps after).  Chosen so that the future after the snapshot has events in it.
STATE_CASES = {
    "quarter_car": lambda tmp: ({"fixed_body": False, "m_A": 300.0},
                                lambda t: {"y_S": 0.05 * math.sin(7 * t), "dy_S": 0.35 * math.cos(7 * t)},
                                0.013, 40, 60),
    "quarter_car_fixed": lambda tmp: ({}, lambda t: {"y_S": 0.1 if t > 0.3 else 0.0}, 0.01, 20, 50),
    "predator_prey": lambda tmp: ({"v1": 5.0}, lambda t: {"u": 1.0}, 0.05, 10, 60),  # prey dies at 0.73
    "road_profile": lambda tmp: ({"kind": "iso8608", "components": 40, "seed": 3},
                                 lambda t: {}, 0.01, 25, 40),
    "road_profile_table": lambda tmp: ({"kind": "table", "table_file": _table(tmp)},
                                       lambda t: {}, 0.05, 4, 20),
    "fishing_input": lambda tmp: ({"kind": "periodic", "t_start": 1.0, "period": 2.0, "duty": 0.3},
                                  lambda t: {}, 0.1, 7, 50),
}


def _future(unit, t0, h, steps, schedule):
    rows = []
    for k in range(steps):
        t = t0 + k * h
        inputs = schedule(t)
        if inputs:
            unit.set(**inputs)
        assert unit.step(t, h) == 0, unit.messages
        rows.append(unit.outputs())
    return rows


@pytest.mark.parametrize("case", sorted(STATE_CASES))
def test_state_round_trip_is_bit_identical(open_unit, tmp_path, case):
    name = case.split("_fixed")[0].split("_table")[0]
    parameters, schedule, h, before, after = STATE_CASES[case](tmp_path)
    unit = open_unit(name)
    unit.initialize(**parameters)
    _future(unit, 0.0, h, before, schedule)
    t0 = before * h
    state = unit.fmu.getFMUstate()
    reference = _future(unit, t0, h, after, schedule)
    assert reference[0] != reference[-1]  # the future really changes the outputs

    unit.fmu.setFMUstate(state)
    assert _future(unit, t0, h, after, schedule) == reference

    serialized = unit.fmu.serializeFMUstate(state)
    unit.fmu.freeFMUstate(state)
    _future(unit, t0 + after * h, h, 5, schedule)  # wander off, then come back from bytes
    restored = unit.fmu.deSerializeFMUstate(serialized)
    unit.fmu.setFMUstate(restored)
    assert _future(unit, t0, h, after, schedule) == reference
    unit.fmu.freeFMUstate(restored)

    # A fresh instance, initialized with its defaults, takes the whole state from the bytes.
    fresh = open_unit(name, instance_name=f"{name}_fresh")
    fresh.initialize()
    state = fresh.fmu.deSerializeFMUstate(serialized)
    fresh.fmu.setFMUstate(state)
    assert _future(fresh, t0, h, after, schedule) == reference
    fresh.fmu.freeFMUstate(state)


# -- refusal of bad parameters ----------------------------------------------------------------

def _malformed(tmp_path: Path) -> str:
    path = tmp_path / "bad.csv"
    path.write_text("time,height\n0,0\n1,abc\n")
    return str(path)


#: (unit, parameters, words the error message must contain)
BAD_PARAMETERS = [
    ("quarter_car", {"m_R": -60.0}, ["m_R", "-60", ">= 1 kg"]),
    ("quarter_car", {"m_A": 0.0, "fixed_body": False}, ["m_A", ">= 1 kg"]),
    ("quarter_car", {"c_R": 0.0}, ["c_R", "> 0"]),
    ("quarter_car", {"c_A": float("nan")}, ["c_A", "nan", "finite"]),
    ("quarter_car", {"d": -1.0}, ["parameter d ", ">= 0"]),
    ("quarter_car", {"y_R0": float("inf")}, ["y_R0", "finite"]),
    ("predator_prey", {"a1": float("nan")}, ["a1", "finite"]),
    ("predator_prey", {"b1": -0.5}, ["b1", ">= 0"]),
    ("predator_prey", {"max_population": 0.0}, ["max_population", "> 0"]),
    ("predator_prey", {"x1_0": 5e6}, ["x1_0", "max_population"]),
    ("road_profile", {"kind": "zigzag"}, ["kind", "zigzag", "'step'", "'table'"]),
    ("road_profile", {"frequency": 0.0, "kind": "sine"}, ["frequency", "> 0"]),
    ("road_profile", {"kind": "table", "table_file": "/nonexistent/road.csv"},
     ["table_file", "/nonexistent/road.csv"]),
    ("road_profile", {"kind": "table"}, ["table_file", "empty"]),
    ("road_profile", {"kind": "table", "table_file": "MALFORMED"}, ["table_file", "row 2"]),
    ("road_profile", {"t_end": 0.5}, ["t_end", "t_start"]),
    ("fishing_input", {"kind": "sometimes"}, ["kind", "sometimes", "'window'"]),
    ("fishing_input", {"duty": 1.5, "kind": "periodic"}, ["duty", "<= 1"]),
    ("fishing_input", {"kind": "table", "table_file": "/nonexistent/effort.csv"},
     ["table_file", "/nonexistent/effort.csv"]),
]


@pytest.mark.parametrize("name,parameters,words", BAD_PARAMETERS,
                         ids=[f"{n}-{'-'.join(map(str, p))}" for n, p, _ in BAD_PARAMETERS])
def test_bad_parameter_is_refused_then_instance_is_freed(open_unit, tmp_path, name, parameters, words):
    parameters = {k: (_malformed(tmp_path) if v == "MALFORMED" else v) for k, v in parameters.items()}
    unit = open_unit(name, instance_name="bad")
    # fmi2Error: the FMU's Linux front end (fmus/frontend) turns the logged error into the status
    assert unit.initialize(**parameters) == FMI_ERROR
    errors = unit.messages_with("error")
    assert len(errors) >= 1, unit.messages
    assert all(word in errors[0] for word in words), errors[0]
    assert set(unit.log_instance_names) == {"bad"}  # the logger is told which instance
    assert unit.step(0.0, 0.01) == FMI_ERROR
    assert unit.terminated()
    assert "refused" in unit.messages_with("error")[-1]
    assert unit.step(0.0, 0.01) == FMI_ERROR  # still refuses, no crash
    unit.free()  # fmi2Terminate + fmi2FreeInstance after the failure


def test_reset_after_refusal_then_good_parameters_simulate_normally(open_unit):
    unit = open_unit("quarter_car")
    assert unit.initialize(m_R=-1.0) == FMI_ERROR
    assert unit.step(0.0, 0.1) == FMI_ERROR
    unit.fmu.reset()
    unit.initialize(c_R=40000.0)
    unit.set(y_S=0.1)
    for k in range(30):
        assert unit.step(k * 0.1, 0.1) == 0
    # Settled at the static deflection c_R / (c_A + c_R) * 0.1 m of the new parameters.
    assert unit.real("y_R") == pytest.approx(0.1 * 40000 / 42000, abs=1e-9)


def test_failed_step_then_reset_recovers(open_unit):
    unit = open_unit("predator_prey")
    unit.initialize(max_population=20.0, v2=2.0)
    unit.set(u=1.0)
    status = 0
    for k in range(1000):
        status = unit.step(k * 0.01, 0.01)
        if status:
            break
    assert status == FMI_DISCARD
    unit.fmu.reset()
    unit.initialize()
    assert unit.step(0.0, 1.0) == 0 and unit.real("x1") > 0


# -- coexistence --------------------------------------------------------------------------------

def test_all_units_and_two_builds_of_one_unit_coexist(open_unit, tmp_path):
    """Four units plus a modified quarter_car build, all alive in one process, each runs its code."""
    runtime = tmp_path / "runtime"
    shutil.copytree(ROOT / "fmus" / "runtime", runtime, ignore=shutil.ignore_patterns("__pycache__"))
    source = runtime / "quarter_car.py"
    text = source.read_text()
    assert '"c_R": 20000.0' in text
    source.write_text(text.replace('"c_R": 20000.0', '"c_R": 40000.0', 1))
    modified = build_unit("quarter_car", tmp_path / "out", runtime_dir=runtime)
    assert modified.rebuilt
    md = read_model_description(str(modified.path))
    assert next(v.start for v in md.modelVariables if v.name == "c_R") == "40000.0"

    stiff = open_unit("quarter_car", instance_name="modified", fmu=modified.path)
    car = open_unit("quarter_car")
    road = open_unit("road_profile")
    fish = open_unit("fishing_input")
    pp = open_unit("predator_prey")
    assert stiff.description.guid != car.description.guid
    for unit in (stiff, car, road, fish, pp):
        unit.initialize()
    for k in range(300):  # interleaved: every unit steps in turn, 10 ms each
        t = k * 0.01
        for unit in (stiff, car, road, fish, pp):
            assert unit.step(t, 0.01) == 0
    # Each settled where its own code puts it (unconnected y_S = 0.1 m: a step at t = 0).
    assert car.real("y_R") == pytest.approx(0.1 * 20000 / 22000, abs=1e-6)
    assert stiff.real("y_R") == pytest.approx(0.1 * 40000 / 42000, abs=1e-6)
    assert road.real("y_S") == 0.1 and road.real("t_next") == 4.0
    assert fish.real("u") == 0.0 and fish.real("t_next") == 100.0
    v0 = 6.0 - 3.0 * math.log(6.0) + 2.0 - 1.4 * math.log(2.0)
    assert pp.real("V") == pytest.approx(v0, rel=1e-9)


def test_many_instances_of_one_unit_in_one_process(open_unit):
    """Instantiate, free and instantiate again, several instances alive at once."""
    alive = [open_unit("fishing_input", instance_name=f"f{i}") for i in range(3)]
    alive[0].free()
    again = open_unit("fishing_input", instance_name="again")
    for unit in (*alive[1:], again):
        unit.initialize(kind="constant", value=0.5)
        assert unit.step(0.0, 1.0) == 0 and unit.real("u") == 0.5


# -- standalone defaults -----------------------------------------------------------------------

def test_fmpy_simulate_generators_with_defaults(fmu_paths, tmp_path):
    """``fmpy simulate`` of each generator alone reproduces the report's input."""
    import numpy as np

    script = Path(sys.executable).with_name("fmpy")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "fmpy"]
    def window(t, lo, hi, value):  # breakpoints count as reached within 1e-9 (host round-off)
        return np.where((t >= lo - 1e-9) & (t < hi - 1e-9), value, 0.0)

    expected = {"road_profile": ("y_S", lambda t: window(t, 1.0, 4.0, 0.1)),
                "fishing_input": ("u", lambda t: window(t, 100.0, 150.0, 1.0))}
    for name, (column, formula) in expected.items():
        out = tmp_path / f"{name}.csv"
        run = subprocess.run([*command, "simulate", str(fmu_paths[name]), "--output-file", str(out)],
                             capture_output=True, text=True, timeout=120, cwd=tmp_path)
        assert run.returncode == 0, run.stdout + run.stderr
        data = np.genfromtxt(out, delimiter=",", names=True)
        md = read_model_description(str(fmu_paths[name]))
        assert data["time"][-1] == pytest.approx(float(md.defaultExperiment.stopTime))
        assert np.array_equal(data[column], formula(data["time"]))
        assert data[column].max() > 0.0


# -- runtime imports -----------------------------------------------------------------------------

def test_runtime_imports_only_stdlib_and_pythonfmu():
    """The code that runs inside the FMUs needs nothing beyond the standard library and pythonfmu."""
    allowed = set(sys.stdlib_module_names) | {"pythonfmu", "__future__"}
    offenders = []
    files = sorted((ROOT / "fmus" / "runtime").glob("*.py"))
    assert len(files) >= 10
    for path in files:
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level > 0:
                    continue  # relative import inside the runtime package
                names = [node.module or ""]
            else:
                continue
            offenders += [f"{path.name}: {n}" for n in names if n.split(".")[0] not in allowed]
    assert offenders == []
