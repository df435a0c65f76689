"""orchestrate.values: a user's value as its variable's FMI type, its text, what may be set.

The Integer range is checked against the C ``int`` of this platform (ctypes), the
text of a Real against Python's own float parser, the refusals against a model
description that declares every causality and variability of FMI 2.0, and the
conversion of ``Slave.set`` against the values a real FMU gives back.
"""

from __future__ import annotations

import ctypes
import math
import random
import zipfile
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from orchestrate import System
from orchestrate.errors import OrchestrateError
from orchestrate.fmu import FMUFile, Slave
from orchestrate.values import (BOOLEAN, ENUMERATION, INTEGER, REAL, STRING, BadValueError,
                                not_settable, parse_scalar, settable_names, to_fmi, to_text)
from tests.helpers.archives import edited_copy

#: The range of a C int, which an FMI 2.0 fmi2Integer is (independent of orchestrate).
C_INT_BITS = 8 * ctypes.sizeof(ctypes.c_int)
C_INT_MIN, C_INT_MAX = -2 ** (C_INT_BITS - 1), 2 ** (C_INT_BITS - 1) - 1

ACCEPTED = [
    (REAL, 3, 3.0), (REAL, -2.5, -2.5), (REAL, "2.5", 2.5), (REAL, " 1e-3 ", 1e-3), (REAL, "-0", -0.0),
    (INTEGER, 3, 3), (INTEGER, 3.0, 3), (INTEGER, "-7", -7), (INTEGER, "1e3", 1000),
    (INTEGER, C_INT_MAX, C_INT_MAX), (INTEGER, C_INT_MIN, C_INT_MIN), (INTEGER, str(C_INT_MIN), C_INT_MIN),
    (ENUMERATION, 2, 2), (ENUMERATION, "3", 3),
    (BOOLEAN, True, True), (BOOLEAN, False, False), (BOOLEAN, 1, True), (BOOLEAN, 0, False),
    (BOOLEAN, 1.0, True), (BOOLEAN, "TRUE", True), (BOOLEAN, " false ", False), (BOOLEAN, "1", True),
    (BOOLEAN, "0", False),
    (STRING, "A", "A"), (STRING, "", ""), (STRING, "3", "3"),
]

REFUSED = [
    (REAL, "heavy", "needs a number, got 'heavy'"), (REAL, True, "needs a number, got True"),
    (REAL, None, "needs a number, got None"), (REAL, [1.0], "needs a number, got [1.0]"),
    (REAL, math.nan, "needs a finite number, got nan"), (REAL, "inf", "needs a finite number, got 'inf'"),
    (REAL, -math.inf, "needs a finite number, got -inf"),
    (INTEGER, 1.5, "needs an integer, got 1.5"), (INTEGER, "1.5", "needs an integer, got '1.5'"),
    (INTEGER, "seven", "needs an integer, got 'seven'"), (INTEGER, False, "needs an integer, got False"),
    (INTEGER, math.nan, "needs an integer, got nan"), (INTEGER, math.inf, "needs an integer, got inf"),
    (INTEGER, C_INT_MAX + 1, f"{C_INT_MAX + 1} does not fit an FMI Integer"),
    (INTEGER, C_INT_MIN - 1, f"must be between {C_INT_MIN} and {C_INT_MAX}"),
    (INTEGER, 10 ** 400, "does not fit an FMI Integer"),
    (ENUMERATION, 2.5, "needs an integer, got 2.5"),
    (BOOLEAN, 2, "needs true or false, got 2"), (BOOLEAN, "yes", "needs true or false, got 'yes'"),
    (BOOLEAN, 0.5, "needs true or false, got 0.5"), (BOOLEAN, None, "needs true or false, got None"),
    (STRING, 1, "needs a string, got 1"), (STRING, None, "needs a string, got None"),
    (STRING, b"A", "needs a string, got b'A'"),
    ("Clock", "1", "has the type 'Clock'"),
    # FMI 3.0: each integer type has its own range, a Float32 its magnitude, a Binary needs bytes
    ("Int8", 128, "128 does not fit an FMI Int8: it must be between -128 and 127"),
    ("UInt8", -1, "-1 does not fit an FMI UInt8"), ("UInt64", 2 ** 64, "does not fit an FMI UInt64"),
    ("Int64", 1.5, "needs an integer, got 1.5"),
    ("Float32", 1e39, "does not fit an FMI Float32"), ("Float64", math.nan, "needs a finite number"),
    ("Binary", "not hex", "needs bytes or their hexadecimal text"), ("Binary", 3, "needs bytes"),
]

FMI3_ACCEPTED = [
    ("Int8", "-128", -128), ("UInt64", 2 ** 64 - 1, 2 ** 64 - 1), ("Int64", -2 ** 63, -2 ** 63),
    ("UInt32", 4294967295.0, 4294967295), ("Float32", "3.5", 3.5), ("Float64", 1, 1.0),
    ("Binary", "666f6f", b"foo"), ("Binary", b"\x00\xff", b"\x00\xff"),
]


@pytest.mark.parametrize("type_name, value, expected", FMI3_ACCEPTED)
def test_every_fmi3_type_takes_the_values_of_its_range(type_name, value, expected):
    typed = to_fmi(type_name, value)
    assert typed == expected and type(typed) is type(expected)


@pytest.mark.parametrize("type_name, value, expected", ACCEPTED)
def test_every_type_takes_its_values_and_their_text(type_name, value, expected):
    typed = to_fmi(type_name, value)
    assert typed == expected and type(typed) is type(expected)
    if type_name == REAL:
        assert math.copysign(1.0, typed) == math.copysign(1.0, expected)


@pytest.mark.parametrize("type_name, value, message", REFUSED)
def test_every_refusal_says_what_the_variable_needs(type_name, value, message):
    with pytest.raises(BadValueError) as caught:
        to_fmi(type_name, value)
    assert message in str(caught.value)
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, OrchestrateError)


def test_an_accepted_integer_survives_the_c_int_and_a_refused_one_would_not():
    for value in (C_INT_MIN, -1, 0, C_INT_MAX):
        assert ctypes.c_int(to_fmi(INTEGER, value)).value == value
    for value in (C_INT_MIN - 1, C_INT_MAX + 1):
        assert ctypes.c_int(value).value != value  # what setting it unchecked would do
        with pytest.raises(ValueError, match="does not fit an FMI Integer"):
            to_fmi(INTEGER, value)


def test_text_reads_back_to_the_same_value_bit_for_bit():
    rng = random.Random(7)
    reals = [rng.uniform(-1e6, 1e6) for _ in range(200)] + [5e-324, 1.7976931348623157e308, 0.1, -0.0]
    for value in reals:
        text = to_text(REAL, value)
        assert float(text) == value and math.copysign(1.0, float(text)) == math.copysign(1.0, value)
        assert to_fmi(REAL, text) == value
    assert [to_text(BOOLEAN, v) for v in (True, 0, "TRUE", "0")] == ["true", "false", "true", "false"]
    assert [to_text(INTEGER, v) for v in (3.0, "-7", C_INT_MAX)] == ["3", "-7", str(C_INT_MAX)]
    assert to_text(ENUMERATION, 2.0) == "2" and to_text(STRING, "a b") == "a b"
    for type_name, value, _ in ACCEPTED:
        assert to_fmi(type_name, to_text(type_name, value)) == to_fmi(type_name, value)
    with pytest.raises(ValueError, match="needs a finite number"):
        to_text(REAL, math.nan)


@pytest.mark.parametrize("text, expected", [
    ("true", True), ("False", False), ("3", 3), ("-12", -12), ("2.5", 2.5), ("1e3", 1000.0),
    ("A", "A"), ("road 1", "road 1"), ("", ""),
])
def test_command_line_text_is_read_as_the_value_it_writes(text, expected):
    value = parse_scalar(text)
    assert value == expected and type(value) is type(expected)


# -- what may be set: a model description with every causality and variability -----------
_VARIABLES = [  # name, causality, variability, initial, Real start
    ("p", "parameter", "fixed", "exact", "1"),
    ("p_tunable", "parameter", "tunable", "exact", "1"),
    ("u", "input", "continuous", None, "0"),
    ("k", "local", "constant", "exact", "2"),
    ("k_parameter", "parameter", "constant", "exact", "2"),  # FMI forbids it; an exporter may write it
    ("y", "output", "continuous", "calculated", None),
    ("x", "local", "continuous", "calculated", None),
    ("c", "calculatedParameter", "fixed", "calculated", None),
    ("t", "independent", "continuous", None, None),
]


def _every_kind_fmu(path: Path) -> Path:
    rows = []
    for reference, (name, causality, variability, initial, start) in enumerate(_VARIABLES):
        attributes = f'name="{name}" valueReference="{reference}" causality="{causality}" ' \
                     f'variability="{variability}"' + (f' initial="{initial}"' if initial else "")
        real = f'<Real start="{start}"/>' if start else "<Real/>"
        rows.append(f"<ScalarVariable {attributes}>{real}</ScalarVariable>")
    outputs = next(i for i, v in enumerate(_VARIABLES) if v[0] == "y") + 1
    text = f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="every_kind" guid="{{0a7e6a0c-9d56-4c2e-8a3e-1f2b3c4d5e6f}}">
  <CoSimulation modelIdentifier="every_kind"/>
  <ModelVariables>{''.join(rows)}</ModelVariables>
  <ModelStructure><Outputs><Unknown index="{outputs}"/></Outputs></ModelStructure>
</fmiModelDescription>
"""
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("modelDescription.xml", text)
    return path


def test_only_parameters_and_inputs_that_are_not_constant_can_be_set(tmp_path):
    fmu = FMUFile.open(_every_kind_fmu(tmp_path / "every_kind.fmu"))
    refusals = {name: not_settable(info) for name, info in fmu.variables.items()}
    assert [n for n, why in refusals.items() if why is None] == ["p", "p_tunable", "u"]
    assert settable_names(fmu.variables.values()) == ["p", "p_tunable", "u"]
    assert refusals["y"] == "is an output; only parameters and inputs can be set"
    assert refusals["x"] == "is a local; only parameters and inputs can be set"
    assert refusals["c"] == "is a calculatedParameter; only parameters and inputs can be set"
    assert refusals["t"] == "is an independent; only parameters and inputs can be set"
    assert refusals["k"] == "is a local; only parameters and inputs can be set"
    assert refusals["k_parameter"] == "is a constant and cannot be set"


def test_a_system_refuses_every_unsettable_value_at_once(tmp_path):
    path = _every_kind_fmu(tmp_path / "every_kind.fmu")
    system = System().add("e", path, {"p": 2.0, "u": "0.5", "y": 1.0, "c": 1.0, "p_tunable": "lots",
                                      "k_parameter": 3.0, "nope": 1.0})
    problems = {p.where: p.message for p in system.validate(binaries=False)}
    assert problems == {
        "e.y": "is an output; only parameters and inputs can be set",
        "e.c": "is a calculatedParameter; only parameters and inputs can be set",
        "e.p_tunable": "needs a number, got 'lots'",
        "e.k_parameter": "is a constant and cannot be set",
        "e.nope": "every_kind.fmu has no variable 'nope'; its parameters are p, p_tunable, u",
    }


# -- Slave.set converts as everything else does: checked on a real FMU ------------------
def test_slave_set_converts_text_to_the_variable_type(fmu_paths):
    slave = Slave(FMUFile(fmu_paths["quarter_car"]), "car")
    try:
        slave.setup_experiment(0.0, 1.0)
        slave.set({"fixed_body": "true", "m_R": "45.5"})
        assert slave.get(["fixed_body", "m_R"]) == {"fixed_body": True, "m_R": 45.5}
        slave.set({"fixed_body": "false"})  # the text "false" is False, not a non-empty string
        assert slave.get(["fixed_body"]) == {"fixed_body": False}
        with pytest.raises(BadValueError, match=r"car\.m_R: needs a number, got 'heavy'"):
            slave.set({"m_R": "heavy"})
        with pytest.raises(KeyError, match="has no variable 'mass'; its variables are m_A, m_R"):
            slave.set({"mass": 1.0})
        assert slave.get(["m_R"]) == {"m_R": 45.5}
    finally:
        slave.free()


def test_while_the_run_steps_only_inputs_can_be_set(tmp_path):
    fmu = FMUFile.open(_every_kind_fmu(tmp_path / "every_kind.fmu"))
    refusals = {name: not_settable(info, "run") for name, info in fmu.variables.items()}
    assert [n for n, why in refusals.items() if why is None] == ["u"]
    assert refusals["p_tunable"] == "is a parameter, not an input"
    assert refusals["y"] == "is an output, not an input"
    with pytest.raises(ValueError, match="when = 'later': choose start or run"):
        not_settable(fmu.variables["u"], "later")


# -- the same rules at the other doors: SSV files and the analysis -------------------------
def _rewrite(archive_path: Path, target: Path, member: str, old: str, new: str) -> Path:
    def replace(data: bytes) -> bytes:
        assert old.encode() in data
        return data.replace(old.encode(), new.encode())

    return edited_copy(archive_path, target, member, replace)


def test_ssv_files_are_written_and_read_with_the_same_rules(fmu_paths, tmp_path):
    from orchestrate.ssp import export_ssp, load_ssp
    from orchestrate.ssp.errors import SSPError

    system = System()
    system.add("road_profile", fmu_paths["road_profile"], {"kind": "iso8608", "iso_class": "C", "seed": 7.0})
    system.add("quarter_car", fmu_paths["quarter_car"], {"m_R": "45.5", "fixed_body": "TRUE"})
    system.connect("road_profile.y_S", "quarter_car.y_S")
    package = export_ssp(system, tmp_path / "car.ssp", stop_time=1.0, step_size=0.01)
    with zipfile.ZipFile(package) as archive:
        road = ET.fromstring(archive.read("resources/road_profile.ssv"))
        car = ET.fromstring(archive.read("resources/quarter_car.ssv"))
    written = {p.get("name"): (p[0].tag.rpartition("}")[2], p[0].get("value"))
               for root in (road, car) for p in root.iter("{http://ssp-standard.org/SSP1/SystemStructureParameterValues}Parameter")}
    assert written["seed"] == ("Integer", "7")
    assert written["m_R"] == ("Real", "45.5") and written["fixed_body"] == ("Boolean", "true")
    assert written["iso_class"] == ("String", "C")
    loaded, _ = load_ssp(package, workdir=tmp_path / "read")
    assert loaded.instances["road_profile"].parameters["seed"] == 7
    assert loaded.instances["quarter_car"].parameters["fixed_body"] is True
    member = "resources/road_profile.ssv"
    for bad, message in (("7.5", "'7.5' is not a valid Integer: needs an integer, got '7.5'"),
                         ("99999999999", "does not fit an FMI Integer")):
        broken = _rewrite(package, tmp_path / f"broken_{bad}.ssp", member, 'value="7"', f'value="{bad}"')
        with pytest.raises(SSPError, match=message):
            load_ssp(broken, workdir=tmp_path / f"read_{bad}")


def test_the_analysis_reads_text_values_with_the_same_rules():
    from fmus.runtime import quarter_car
    from orchestrate.course.analysis.errors import AnalysisError
    from orchestrate.course.analysis.parameters import resolve_parameters

    values = resolve_parameters(quarter_car.SPEC, "report", {"fixed_body": "false", "d": "1500"})
    assert values["fixed_body"] is False and values["d"] == 1500.0
    with pytest.raises(AnalysisError, match="parameter d: needs a number, got 'soft'"):
        resolve_parameters(quarter_car.SPEC, "report", {"d": "soft"})
    with pytest.raises(AnalysisError, match="parameter fixed_body: needs true or false, got 'yes'"):
        resolve_parameters(quarter_car.SPEC, "report", {"fixed_body": "yes"})
    with pytest.raises(AnalysisError, match="parameter d: needs a finite number, got 'nan'"):
        resolve_parameters(quarter_car.SPEC, "report", {"d": "nan"})
