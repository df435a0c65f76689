"""Instance names are checked when added, by the one rule the SSP importer uses too."""

from __future__ import annotations

import pytest

from fmus import fmu_path
from orchestrate import System
from orchestrate.errors import ValidationError
from orchestrate.references import element_name_problem, instance_name_problem


@pytest.mark.parametrize("name, says", [
    ("a.b", "the name 'a.b' contains '.', which separates an instance from its variable"),
    ("../../evil", "contains '.'"),
    ("", "the name is empty"),
    ("  ", "the name is empty"),
    ("a\nb", "contains a control character"),
    ("/wheel", "has an empty part between '/'"),
    ("chassis//wheel", "has an empty part between '/'"),
    (3, "a name is text, not int 3"),
])
def test_a_bad_instance_name_is_refused_when_added(fmu_paths, name, says):
    system = System()
    with pytest.raises(ValidationError) as refused:
        system.add(name, fmu_path("road_profile"))
    assert str(refused.value).splitlines()[1].startswith(f"  - {name!r}: ")
    assert says in str(refused.value)
    assert system.instances == {}


def test_good_names_and_nested_ones_are_accepted(fmu_paths):
    system = System().add("road_profile", fmu_path("road_profile")).add("chassis/wheel", fmu_path("quarter_car"))
    assert list(system.instances) == ["road_profile", "chassis/wheel"]


def test_one_rule_for_instances_and_ssp_elements():
    assert element_name_problem("wheel") is None and instance_name_problem("chassis/wheel") is None
    assert "'/'" in element_name_problem("chassis/wheel")  # an SSP element is one part
    assert element_name_problem("a.b") == instance_name_problem("a.b")
