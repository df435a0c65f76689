"""orchestrate.references: ``"instance.variable"`` split and looked up, with one message everywhere.

The variables found are checked against the FMU's own modelDescription.xml, read
here with the standard library's XML parser; the messages against every place
that takes a reference from a user.
"""

from __future__ import annotations

import zipfile
import xml.etree.ElementTree as ET

import pytest

from orchestrate import System, simulate
from orchestrate.errors import OrchestrateError, ValidationError
from orchestrate.fmu import FMUFile
from orchestrate.references import (UnknownReferenceError, find_instance, find_variable,
                                    is_reference, lookup, split_reference)
from orchestrate.sweep import BaseCase, Sweep, SweepError


def _declared(path) -> dict[str, tuple[int, str]]:
    """name -> (valueReference, causality) as the FMU's modelDescription.xml declares them."""
    with zipfile.ZipFile(path) as archive:
        root = ET.fromstring(archive.read("modelDescription.xml"))
    return {v.get("name"): (int(v.get("valueReference")), v.get("causality", "local"))
            for v in root.iter("ScalarVariable")}


def _car_on_road(paths) -> System:
    system = System()
    system.add("road_profile", paths["road_profile"])
    system.add("quarter_car", paths["quarter_car"])
    system.connect("road_profile.y_S", "quarter_car.y_S")
    return system


@pytest.mark.parametrize("text, parts, complete", [
    ("quarter_car.m_R", ("quarter_car", "m_R"), True),
    ("body.x.y", ("body", "x.y"), True),          # the variable keeps its own dots
    ("m_R", ("m_R", ""), False),
    ("quarter_car.", ("quarter_car", ""), False),
    (".m_R", ("", "m_R"), False),
])
def test_a_reference_splits_at_its_first_dot(text, parts, complete):
    assert split_reference(text) == parts
    assert is_reference(text) is complete


def test_lookup_finds_the_variable_the_model_description_declares(fmu_paths):
    fmus = {"car": FMUFile.open(fmu_paths["quarter_car"]), "road": FMUFile.open(fmu_paths["road_profile"])}
    for instance, fmu in fmus.items():
        for name, (value_reference, causality) in _declared(fmu_paths[fmu.model_identifier]).items():
            found, variable, info = lookup(f"{instance}.{name}", fmus, "output")
            assert (found, variable) == (instance, name)
            assert (info.value_reference, info.causality) == (value_reference, causality)


def test_unknown_names_list_what_exists(fmu_paths):
    fmus = {"car": FMUFile.open(fmu_paths["quarter_car"])}
    outputs = [n for n, (_, causality) in _declared(fmu_paths["quarter_car"]).items() if causality == "output"]
    with pytest.raises(UnknownReferenceError) as caught:
        lookup("road.y_S", fmus, "output")
    assert str(caught.value) == "no instance 'road'; instances are car"
    with pytest.raises(UnknownReferenceError) as caught:
        lookup("car.height", fmus, "output")
    assert str(caught.value) == f"quarter_car.fmu has no variable 'height'; its outputs are {', '.join(outputs)}"
    assert isinstance(caught.value, KeyError) and isinstance(caught.value, OrchestrateError)
    with pytest.raises(UnknownReferenceError, match=r"^no instance 'x'; instances are none$"):
        find_instance("x", [])
    with pytest.raises(UnknownReferenceError,
                       match=r"^quarter_car.fmu \(instance car\) has no variable 'u'; its inputs are y_S, dy_S$"):
        find_variable(fmus["car"], "u", "input", instance="car")


def test_every_place_names_an_unknown_instance_the_same_way(fmu_paths):
    system = _car_on_road(fmu_paths)
    message = "no instance 'car'; instances are road_profile, quarter_car"
    with pytest.raises(ValidationError) as caught:
        System().add("road_profile", fmu_paths["road_profile"]).add(
            "quarter_car", fmu_paths["quarter_car"]).set("car.m_R", 1.0)
    assert message in str(caught.value)
    with pytest.raises(ValidationError) as caught:
        simulate(system, stop_time=0.1, step_size=0.01, variables=["car.y_R"], progress=False)
    assert f"car.y_R: cannot record: {message}" in str(caught.value)
    wired = _car_on_road(fmu_paths).connect("road_profile.dy_S", "car.dy_S")
    assert f"sink 'car.dy_S': {message}" in [p.message for p in wired.validate()]
    base = BaseCase(system, stop_time=0.1, step_size=0.01)
    with pytest.raises(SweepError, match=f"unknown parameter car.m_R: {message}"):
        Sweep(base, ["car.m_R=1:2:2"], ["rms:quarter_car.y_R"]).check()
    with pytest.raises(SweepError, match=f"rms:car.y_R.*{message}"):
        Sweep(base, ["quarter_car.m_R=40:50:2"], ["rms:car.y_R"]).check()


def test_every_place_names_an_unknown_variable_the_same_way(fmu_paths):
    system = _car_on_road(fmu_paths)
    with pytest.raises(ValidationError) as caught:
        simulate(system, stop_time=0.1, step_size=0.01, variables=["quarter_car.height"], progress=False)
    assert "cannot record: quarter_car.fmu has no variable 'height'; its outputs are y_A, y_R" in str(caught.value)
    base = BaseCase(system, stop_time=0.1, step_size=0.01)
    with pytest.raises(SweepError, match="quarter_car.fmu has no variable 'height'; its outputs are y_A"):
        Sweep(base, ["quarter_car.m_R=40:50:2"], ["rms:quarter_car.height"]).check()
    with pytest.raises(SweepError, match="quarter_car.fmu has no variable 'mass'; its parameters are m_A, m_R"):
        Sweep(base, ["quarter_car.mass=40:50:2"], ["rms:quarter_car.y_R"]).check()
    system.instances["quarter_car"].parameters["mass"] = 40.0
    assert ("quarter_car.fmu has no variable 'mass'; its parameters are m_A, m_R"
            in " ".join(p.message for p in system.validate()))


def test_the_explorer_names_the_instance_or_the_parameter_that_is_unknown():
    from orchestrate.course.explore.model import ExploreError, ExplorerModel

    model = ExplorerModel("quarter_car", simulate_now=False)
    with pytest.raises(ExploreError, match="no instance 'car'; instances are quarter_car, road_profile"):
        model.value("car.d")
    with pytest.raises(ExploreError, match="quarter_car has no parameter 'dd'; its parameters are m_A, m_R"):
        model.value("quarter_car.dd")
