"""Connections between different units of one quantity are converted with the FMUs' own UnitDefinitions.

``unit_probe`` publishes length [mm], temperature [degC], speed [rpm] and a plain
value (no unit) as known functions of time, and echoes what its SI inputs
[m, K, rad/s, s] receive; instance ``src`` feeds instance ``snk``.  The expected values are written here from the
definitions in the two model descriptions (mm = 0.001 m, degC = K + 273.15,
rpm = 2 pi / 60 rad/s), not taken from orchestrate.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from orchestrate import System, simulate
from orchestrate.errors import ValidationError
from orchestrate.units import UnitWarning

#: source output -> (sink input, factor, offset) from the FMU's UnitDefinitions
CONVERSIONS = {
    "length": ("length_in", 0.001, 0.0),
    "temperature": ("temperature_in", 1.0, 273.15),
    "speed": ("speed_in", 0.10471975511965977, 0.0),
}


def _system(c_fmu, pairs) -> System:
    system = System().add("src", c_fmu("unit_probe")).add("snk", c_fmu("unit_probe"))
    for source, sink in pairs:
        system.connect(f"src.{source}", f"snk.{sink}")
    return system


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel"])
def test_compatible_units_are_converted_exactly(c_fmu, algorithm):
    system = _system(c_fmu, [(s, sink) for s, (sink, _, _) in CONVERSIONS.items()])
    assert system.validate() == []
    result = simulate(system, stop_time=1.0, step_size=0.125, algorithm=algorithm, progress=False)
    t = result.time
    assert np.array_equal(result["src.length"], 250.0 * t + 12.5)  # the source is what it says
    for source, (sink, factor, offset) in CONVERSIONS.items():
        delivered = result[f"snk.{source}_seen"]
        assert np.array_equal(delivered, factor * result[f"src.{source}"] + offset), source
    # and the physics: 1 mm is 1e-3 m, 0 degC is 273.15 K, 60 rpm is 2 pi rad/s
    np.testing.assert_allclose(result["snk.length_seen"], (250.0 * t + 12.5) / 1000, rtol=1e-15)
    np.testing.assert_allclose(result["snk.temperature_seen"], 20.0 + 10.0 * t + 273.15, rtol=1e-15)
    np.testing.assert_allclose(result["snk.speed_seen"], 3000.0 * t * 2 * math.pi / 60, rtol=1e-15)
    assert result.units["snk.speed_seen"] == "rad/s" and result.units["src.speed"] == "rpm"


def test_the_conversion_is_the_connections_factor_and_offset(c_fmu):
    system = _system(c_fmu, [(s, sink) for s, (sink, _, _) in CONVERSIONS.items()])
    resolved = system.resolved_connections(system.load())
    assert [(c.factor, c.offset) for c in resolved] == [(f, o) for _, f, o in CONVERSIONS.values()]
    assert [(c.factor, c.offset) for c in system.connections] == [(1.0, 0.0)] * 3  # unchanged


def test_a_stated_factor_wins_over_unit_conversion(c_fmu):
    system = System().add("src", c_fmu("unit_probe")).add("snk", c_fmu("unit_probe"))
    system.connect("src.length", "snk.length_in", factor=2.0)
    result = simulate(system, stop_time=1.0, step_size=0.125, progress=False)
    assert np.array_equal(result["snk.length_seen"], 2.0 * result["src.length"])


@pytest.mark.parametrize("source, sink, units", [
    ("length", "duration_in", ("'mm' (m)", "'s' (s)")),
    ("speed", "length_in", ("'rpm' (s-1.rad)", "'m' (m)")),
    ("temperature", "speed_in", ("'degC' (K)", "'rad/s' (s-1.rad)")),
])
def test_incompatible_dimensions_are_refused_naming_both_units(c_fmu, source, sink, units):
    system = _system(c_fmu, [(source, sink)])
    (problem,) = system.validate()
    assert problem.where == f"src.{source} -> snk.{sink}"
    assert "measure different quantities" in problem.message
    assert all(u in problem.message for u in units)
    with pytest.raises(ValidationError, match="different quantities"):
        simulate(system, stop_time=1.0, step_size=0.125, progress=False)


def test_one_side_without_a_unit_passes_with_a_warning(c_fmu):
    system = _system(c_fmu, [("plain", "duration_in")])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert system.validate() == []
    (warning,) = [w for w in caught if issubclass(w.category, UnitWarning)]
    assert "src.plain declares no unit" in str(warning.message)
    assert "snk.duration_in is in s" in str(warning.message)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnitWarning)
        result = simulate(system, stop_time=1.0, step_size=0.125, progress=False)
    assert np.array_equal(result["snk.duration_seen"], result["src.plain"])  # copied unconverted


def test_an_exported_ssp_converts_the_same_way(c_fmu, tmp_path):
    from orchestrate.ssp import export_ssp, load_ssp

    system = _system(c_fmu, [(s, sink) for s, (sink, _, _) in CONVERSIONS.items()])
    package = export_ssp(system, tmp_path / "units.ssp", stop_time=1.0, step_size=0.125)
    imported, _ = load_ssp(package)
    assert [(c.factor, c.offset) for c in imported.connections] == \
        [(f, o) for _, f, o in CONVERSIONS.values()]
    direct = simulate(system, stop_time=1.0, step_size=0.125, progress=False)
    again = simulate(imported, stop_time=1.0, step_size=0.125, progress=False)
    assert direct.columns == again.columns and np.array_equal(direct.values, again.values)
