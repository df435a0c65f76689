"""FMI 3.0 Co-Simulation FMUs in orchestrate systems, alone and mixed with FMI 2.0 ones.

The FMUs are the C test FMUs of ``tests/helpers/fmi3_fmus.py`` (their analytic
behaviour is checked in ``test_fmi3_material.py``): what orchestrate reads of
them, what it refuses, and that runs give their analytic values; the two-mass
oscillator built as FMI 3 and as FMI 2 from one source couples across versions
bit for bit like the FMI-2-only coupling.
"""

from __future__ import annotations

import numpy as np
import pytest

from orchestrate import System, simulate
from orchestrate.errors import FMUError, MissingFunctionError, OrchestrateError
from orchestrate.fmi_types import ValueRangeError
from orchestrate.fmu import FMUFile

from tests.conformance.two_mass_oscillator import oscillator_system

TYPES = ("Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64",
         "UInt64", "Boolean", "String", "Binary", "Enumeration")


# -- reading ---------------------------------------------------------------------------------
def test_an_fmi3_model_description_reads_as_an_fmi2_one(fmi3_fmu):
    fmu = FMUFile(fmi3_fmu("all_types"))
    assert fmu.fmi_version == 3 and fmu.library_platform == "x86_64-linux"
    for k, type_name in enumerate(TYPES, start=1):
        source, sink = fmu.variable(f"{type_name}_input"), fmu.variable(f"{type_name}_output")
        assert (source.type, source.causality, source.value_reference) == (type_name, "input", 2 * k - 1)
        assert (sink.type, sink.causality, sink.dependencies) == (type_name, "output", (f"{type_name}_input",))
    assert fmu.variable("fixed_input").shape == (3,)
    assert fmu.variable("sized_input").shape == (4,)  # from the structural parameter n's start
    assert fmu.variable("n").causality == "structuralParameter"
    assert fmu.description_problems() == []


def test_capability_flags_are_read(fmi3_fmu):
    events, stop, partial = (FMUFile(fmi3_fmu(n)) for n in ("time_events", "stop_at", "partial_api"))
    assert (events.has_event_mode, events.might_return_early, events.can_get_set_state) == (True, True, True)
    assert (stop.has_event_mode, stop.might_return_early, stop.can_get_set_state) == (False, True, True)
    assert (partial.has_event_mode, partial.might_return_early, partial.can_get_set_state) == (False, False, False)


# -- types -----------------------------------------------------------------------------------
def _chain(fmi3_fmu) -> System:
    path = fmi3_fmu("all_types")
    system = System().add("a", path).add("b", path)
    for type_name in TYPES:
        system.connect(f"a.{type_name}_output", f"b.{type_name}_input")
    return system


START = {"Float32": 0.25, "Float64": -1.5e300, "Int8": -128, "UInt8": 255, "Int16": -32768,
         "UInt16": 65535, "Int32": -2 ** 31, "UInt32": 2 ** 32 - 1, "Int64": -2 ** 53,
         "UInt64": 2 ** 53, "Boolean": True, "Enumeration": 3}


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel"])
def test_every_type_passes_a_connection_unchanged(fmi3_fmu, algorithm):
    system = _chain(fmi3_fmu)
    for type_name, value in START.items():
        system.set(f"a.{type_name}_input", value)
    system.set("a.String_input", "héllo").set("a.Binary_input", b"\x00\xffbin")
    assert system.validate() == []
    result = simulate(system, stop_time=0.5, step_size=0.125, algorithm=algorithm, progress=False,
                      variables=[f"b.{t}_output" for t in START])
    assert result.status == "completed" and len(result.time) == 5
    for type_name, value in START.items():
        assert np.all(result[f"b.{type_name}_output"] == float(value)), type_name


def test_strings_and_binaries_reach_the_far_end(fmi3_fmu):
    from orchestrate.execution import Execution
    from orchestrate.experiment import Experiment

    system = _chain(fmi3_fmu).set("a.String_input", "héllo").set("a.Binary_input", "00ff10")
    execution = Execution(system.check(), Experiment(stop_time=0.25, step_size=0.125), progress=False,
                          variables=["b.Int8_output"])
    execution.initialize()
    try:
        execution.algorithm.advance(0.0, 0.25)
        b = execution.slaves["b"]
        assert b.get(["String_output", "Binary_output"]) == {"String_output": "héllo",
                                                            "Binary_output": b"\x00\xff\x10"}
    finally:
        execution.close()


def test_default_recording_takes_every_scalar_number_output(fmi3_fmu):
    result = simulate(System().add("a", fmi3_fmu("all_types")), stop_time=0.25, step_size=0.125, progress=False)
    elements = [f"a.fixed_output[{i}]" for i in (1, 2, 3)] + [f"a.sized_output[{i}]" for i in (1, 2, 3, 4)]
    assert result.columns == ([f"a.{t}_output" for t in TYPES if t not in ("String", "Binary")]
                              + elements[:3] + elements[3:] + ["a.sized_sum"])
    assert result["a.sized_sum"][-1] == 0.0 and result["a.UInt8_output"][-1] == 0


def test_widening_and_float_conversions_follow_the_rule_table(fmi3_fmu):
    path = fmi3_fmu("all_types")
    system = (System().add("a", path).add("b", path)
              .connect("a.Int8_output", "b.Int64_input").connect("a.UInt16_output", "b.Int32_input")
              .connect("a.Float32_output", "b.Float64_input").connect("a.Float64_output", "b.Float32_input")
              .set("a.Int8_input", -7).set("a.UInt16_input", 60000).set("a.Float32_input", 0.1)
              .set("a.Float64_input", 0.1))
    assert system.validate() == []
    result = simulate(system, stop_time=0.25, step_size=0.125, progress=False,
                      variables=["b.Int64_output", "b.Int32_output", "b.Float64_output", "b.Float32_output"])
    assert np.all(result["b.Int64_output"] == -7) and np.all(result["b.Int32_output"] == 60000)
    assert np.all(result["b.Float64_output"] == float(np.float32(0.1)))  # exact widening
    assert np.all(result["b.Float32_output"] == float(np.float32(0.1)))  # rounded to nearest


def test_an_int64_that_does_not_fit_an_int32_input_is_an_error_naming_connection_value_and_time(fmi3_fmu):
    path = fmi3_fmu("all_types")
    system = System().add("a", path).add("b", path).connect("a.Int64_output", "b.Int32_input")
    system.set("a.Int64_input", 2 ** 31)
    assert system.validate() == []  # allowed: checked at every exchange
    with pytest.raises(ValueRangeError) as caught:
        simulate(system, stop_time=0.25, step_size=0.125, progress=False)
    text = str(caught.value)
    assert "a.Int64_output -> b.Int32_input" in text and "2147483648" in text and "t = 0" in text
    assert "Int32" in text


@pytest.mark.parametrize("source, sink", [("Float64", "Int32"), ("Int32", "Float64"), ("Boolean", "Int8"),
                                          ("String", "Binary"), ("Enumeration", "Int64")])
def test_conversions_outside_the_rule_table_are_refused_by_validate(fmi3_fmu, source, sink):
    path = fmi3_fmu("all_types")
    system = System().add("a", path).add("b", path).connect(f"a.{source}_output", f"b.{sink}_input")
    problems = system.validate()
    assert len(problems) == 1 and "type mismatch" in problems[0].message
    assert f"a.{source}_output is {source}" in problems[0].message


def test_arrays_connect_whole_or_element_by_element_and_record_by_element(fmi3_fmu):
    path = fmi3_fmu("all_types")
    system = (System().add("a", path).add("b", path)
              .connect("a.fixed_output", "b.fixed_input")            # same shape (3,): whole
              .connect("a.fixed_output[3]", "b.sized_input[2]")      # one element
              .set("a.fixed_input[2]", 5.0))
    assert system.validate() == []
    result = simulate(system, stop_time=0.25, step_size=0.125, progress=False,
                      variables=["b.fixed_output", "b.sized_output[2]", "b.sized_sum"])
    assert result.columns == ["b.fixed_output[1]", "b.fixed_output[2]", "b.fixed_output[3]",
                              "b.sized_output[2]", "b.sized_sum"]
    assert result.values[-1].tolist() == [1.0, 5.0, 3.0, 3.0, 3.0]  # start 1 2 3, [2] set to 5


def test_arrays_of_other_shapes_are_refused_naming_both_shapes(fmi3_fmu):
    path = fmi3_fmu("all_types")
    system = System().add("a", path).add("b", path).connect("a.fixed_output", "b.sized_input")
    problems = system.validate()
    assert len(problems) == 1 and "shape mismatch" in problems[0].message
    assert "a.fixed_output has shape (3,), b.sized_input (4,)" in problems[0].message
    scalar = System().add("a", path).add("b", path).connect("a.fixed_output", "b.Float64_input")
    assert "b.Float64_input scalar" in scalar.validate()[0].message


def test_an_array_element_reference_names_the_elements_it_knows(fmi3_fmu):
    problems = System().add("a", fmi3_fmu("all_types")).set("a.fixed_input[4]", 1.0).validate()
    assert len(problems) == 1 and "fixed_input[3]" in problems[0].message


# -- the API an FMU implements ---------------------------------------------------------------
def test_a_function_missing_from_the_binary_is_an_error_naming_it(fmi3_fmu):
    system = System().add("p", fmi3_fmu("partial_api_no_get_float32"))
    with pytest.raises(MissingFunctionError) as caught:
        simulate(system, stop_time=0.25, step_size=0.125, progress=False, variables=["p.z"])
    assert "p: the FMU's binary does not implement fmi3GetFloat32" in str(caught.value)
    result = simulate(system, stop_time=0.25, step_size=0.125, progress=False, variables=["p.y"])  # without it: runs
    assert np.all(result["p.y"] == 2.0)


def test_a_function_answering_error_is_an_fmu_error_with_the_fmus_message(fmi3_fmu):
    with pytest.raises(FMUError) as caught:
        simulate(System().add("p", fmi3_fmu("partial_api")), stop_time=0.25, step_size=0.125, progress=False, variables=["p.k"])
    assert caught.value.call == "fmi3GetInt32" and "not implemented by this FMU" in str(caught.value)


def test_adaptive_needs_fmu_state_and_says_which_instance_lacks_it(fmi3_fmu):
    with pytest.raises(OrchestrateError, match="p cannot do"):
        simulate(System().add("p", fmi3_fmu("partial_api")), stop_time=0.25, step_size=0.125, algorithm="adaptive",
                 progress=False, variables=["p.y"])


def test_adaptive_runs_an_fmi3_fmu_with_state(fmi3_fmu):
    system = System().add("s", fmi3_fmu("stop_at")).set("s.t_stop", 10.0)
    result = simulate(system, stop_time=1.0, step_size=0.125, algorithm="adaptive", progress=False)
    np.testing.assert_allclose(result["s.x"], 2.0 * result.time, rtol=0, atol=1e-12)


# -- termination ------------------------------------------------------------------------------
@pytest.mark.parametrize("step", [0.25, 0.2])  # 0.75 a communication point, or inside a step
def test_terminate_simulation_ends_the_run_at_the_last_successful_time(fmi3_fmu, step):
    result = simulate(System().add("s", fmi3_fmu("stop_at")), stop_time=2.0, step_size=step, progress=False)
    assert result.status == "terminated" and result.time[-1] == pytest.approx(0.75, abs=1e-12)
    assert result["s.x"][-1] == pytest.approx(1.5, abs=1e-12)


# -- mixed versions -----------------------------------------------------------------------------
def _mixed(fmi3_path, fmi2_path):
    system = oscillator_system(fmi2_path)
    system.instances["mass_2"].path = fmi3_path
    return system


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel", "breakpoints"])
def test_the_oscillator_coupled_across_versions_is_the_fmi2_coupling_bit_for_bit(fmi3_fmu, algorithm):
    three, two = fmi3_fmu("oscillator_mass3"), fmi3_fmu("oscillator_mass2")
    runs = {}
    for label, system in (("fmi2", oscillator_system(two)), ("fmi3", oscillator_system(three)),
                          ("mixed", _mixed(three, two)), ("mixed_other_way", _mixed(two, three))):
        result = simulate(system, stop_time=2.0, step_size=0.01, algorithm=algorithm, progress=False,
                          variables=["mass_1.x", "mass_1.v", "mass_2.x", "mass_2.v", "mass_2.F_out"])
        assert result.status == "completed" and len(result.time) == 201
        runs[label] = result.values
    for label in ("fmi3", "mixed", "mixed_other_way"):
        assert np.array_equal(runs[label], runs["fmi2"]), label
    assert np.ptp(runs["fmi2"][:, 0]) > 0.5  # it moves


def _with_description(source, target, *replacements: tuple[bytes, bytes]):
    """A copy of the FMU ``source`` at ``target`` whose modelDescription.xml has ``replacements`` made."""
    import zipfile

    with zipfile.ZipFile(source) as zin, zipfile.ZipFile(target, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == "modelDescription.xml":
                for old, new in replacements:
                    data = data.replace(old, new)
            zout.writestr(item, data)
    return target


def test_a_binary_that_refuses_its_declared_model_exchange_fails_naming_the_call(fmi3_fmu, tmp_path):
    source = fmi3_fmu("stop_at")
    relabelled = _with_description(source, tmp_path / "me_only.fmu", (b"<CoSimulation", b"<ModelExchange"),
                                   (b"</CoSimulation", b"</ModelExchange"),
                                   (b'canHandleVariableCommunicationStepSize="true"', b""),
                                   (b'mightReturnEarlyFromDoStep="true"', b""))
    system = System().add("me", relabelled).add("ok", source)
    assert system.validate() == []  # it declares Model Exchange and exports its functions
    with pytest.raises(FMUError) as raised:
        simulate(system, stop_time=0.1, step_size=0.05)
    first_line = str(raised.value).splitlines()[0]
    assert first_line.startswith("me: fmi3InstantiateModelExchange returned failed")
    assert "Co-Simulation only" in str(raised.value)


# -- Event Mode across FMUs ---------------------------------------------------------------------
EVENT_TIMES = (0.3, 0.7, 1.5, 2.0)
LEVELS = (0.0, 1.5, -2.0, 4.25, 0.5)


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel", "breakpoints"])
def test_time_events_land_exactly_and_give_two_rows_that_reach_the_next_fmu(fmi3_fmu, algorithm):
    system = (System().add("events", fmi3_fmu("time_events")).add("echo", fmi3_fmu("all_types"))
              .connect("events.n", "echo.Int32_input").connect("events.y", "echo.Float64_input"))
    result = simulate(system, stop_time=2.5, step_size=0.25, algorithm=algorithm, progress=False,
                      variables=["events.y", "echo.Int32_output", "echo.Float64_output"])
    assert result.info["events"] == 4 and result.status == "completed"
    grid = set(np.round(np.arange(11) * 0.25, 12))
    assert set(np.round(result.time, 12)) == grid | {0.3, 0.7}
    for j, event in enumerate(EVENT_TIMES):
        rows = np.flatnonzero(result.time == event)  # exactly: the points land on the event time
        assert len(rows) == 2, event
        before, after = rows
        assert result["events.y"][before] == LEVELS[j] and result["events.y"][after] == LEVELS[j + 1]
        assert result["echo.Int32_output"][after] == j + 1  # the new value reached the other FMU
        assert result["echo.Float64_output"][after] == LEVELS[j + 1]
    assert len(result.time) == len(grid) + 2 + len(EVENT_TIMES)


def test_an_fmi3_event_source_drives_an_fmi2_fmu(fmi3_fmu):
    system = (System().add("events", fmi3_fmu("time_events")).add("mass", fmi3_fmu("oscillator_mass2"))
              .connect("events.y", "mass.F_in"))
    result = simulate(system, stop_time=1.0, step_size=0.25, progress=False, variables=["events.y", "mass.x"])
    assert result.info["events"] == 2
    # the mass at rest until the force of 1.5 starts at 0.3: x stays 0 up to the event
    assert np.all(result["mass.x"][result.time <= 0.3] == 0.0) and result["mass.x"][-1] > 0.0


def test_a_run_without_event_mode_instances_counts_no_events(fmi3_fmu):
    result = simulate(System().add("events", fmi3_fmu("time_events")), stop_time=2.5, step_size=0.25, algorithm="adaptive",
                      progress=False)
    assert result.info["events"] == 0 and len(set(result.time)) == len(result.time)
    for t, y in zip(result.time, result["events.y"]):  # the FMU applied its own events
        assert y == LEVELS[sum(1 for e in EVENT_TIMES if e <= t + 1e-9)]


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel", "breakpoints"])
def test_plain_runs_fmi3_instances_without_event_mode(fmi3_fmu, algorithm):
    # event_mode=False: the FMU handles its events inside fmi3DoStep; the points stay on the grid
    system = (System().add("events", fmi3_fmu("time_events")).add("echo", fmi3_fmu("all_types"))
              .connect("events.n", "echo.Int32_input"))
    result = simulate(system, stop_time=2.5, step_size=0.25, algorithm=algorithm, progress=False,
                      algorithm_options={"event_mode": False},
                      variables=["events.y", "events.n", "echo.Int32_output"])
    assert result.status == "completed" and result.info["events"] == 0
    np.testing.assert_array_equal(np.round(result.time, 12), np.round(np.arange(11) * 0.25, 12))
    expected = [sum(1 for e in EVENT_TIMES if e <= t + 1e-9) for t in result.time]
    assert list(result["events.n"]) == expected
    assert list(result["events.y"]) == [LEVELS[n] for n in expected]
    assert list(result["echo.Int32_output"]) == expected


@pytest.mark.parametrize("options, message", [
    ({"event_mode": "off"}, "event_mode must be True or False, not 'off'"),
    ({"event_modes": False}, "takes no options event_modes"),
])
def test_an_invalid_event_mode_option_is_a_one_line_error(fmi3_fmu, options, message):
    with pytest.raises(OrchestrateError, match=message) as caught:
        simulate(System().add("events", fmi3_fmu("time_events")), stop_time=1.0, step_size=0.25,
                 progress=False, algorithm_options=options)
    assert "\n" not in str(caught.value)


def test_adaptive_takes_no_event_mode(fmi3_fmu):
    with pytest.raises(OrchestrateError, match="'adaptive' takes no option event_mode"):
        simulate(System().add("events", fmi3_fmu("time_events")), stop_time=1.0, step_size=0.25,
                 algorithm="adaptive", progress=False, algorithm_options={"event_mode": True})


# -- early return -----------------------------------------------------------------------------------
IMPACTS = (1.0, 2.0, 2.5, 2.75)  # bouncing_ball: impact times [s], speeds 10, 5, 2.5, 1.25 m/s


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel"])
def test_early_return_brings_the_system_to_each_impact_exactly(fmi3_fmu, algorithm):
    system = (System().add("ball", fmi3_fmu("bouncing_ball")).add("echo", fmi3_fmu("all_types"))
              .connect("ball.h", "echo.Float64_input"))
    result = simulate(system, stop_time=3.0, step_size=0.3, algorithm=algorithm, progress=False,
                      algorithm_options={"early_return": True},
                      variables=["ball.h", "ball.v", "echo.Float64_output"])
    assert result.status == "completed" and result.info["events"] == 4
    assert result.info["early_returns"] == 4  # no impact is a point of the 0.3 grid
    for impact, speed in zip(IMPACTS, (10.0, 5.0, 2.5, 1.25)):
        rows = np.flatnonzero(np.abs(result.time - impact) <= 1e-12)
        assert len(rows) == 2, impact
        before, after = rows
        assert result["ball.v"][before] == pytest.approx(-speed, abs=1e-9)
        assert result["ball.h"][before] == pytest.approx(0.0, abs=1e-9)
        expected_after = 0.0 if impact == 2.75 else speed / 2  # at rest from the last impact
        assert result["ball.v"][after] == pytest.approx(expected_after, abs=1e-9)
    # between impacts the flight is exact: h = u (t - t_k) - 5 (t - t_k)^2 after the impact at 1 s
    flight = (result.time > 1.0) & (result.time < 2.0)
    tau = result.time[flight] - 1.0
    np.testing.assert_allclose(result["ball.h"][flight], 5.0 * tau - 5.0 * tau ** 2, rtol=0, atol=1e-9)
    # the echo (rolled back and stepped with the ball) carries the ball's height at every row
    np.testing.assert_array_equal(result["echo.Float64_output"], result["ball.h"])


def test_early_return_refuses_up_front_an_instance_without_fmu_state(fmi3_fmu):
    system = System().add("ball", fmi3_fmu("bouncing_ball")).add("p", fmi3_fmu("partial_api"))
    with pytest.raises(OrchestrateError) as caught:
        simulate(system, stop_time=3.0, step_size=0.3, progress=False,
                 algorithm_options={"early_return": True})
    text = str(caught.value)
    assert "ball" in text and "p cannot save and restore" in text


def test_without_early_return_an_fmu_that_may_return_early_steps_to_the_grid(fmi3_fmu):
    result = simulate(System().add("ball", fmi3_fmu("bouncing_ball")), stop_time=3.0, step_size=0.3,
                      progress=False)
    assert result.info["early_returns"] == 0
    assert set(np.round(result.time, 12)) <= set(np.round(np.arange(11) * 0.3, 12)) | set(IMPACTS)


# -- everything else as for FMI 2 --------------------------------------------------------------------
def test_file_inputs_feed_fmi3_types(fmi3_fmu, tmp_path):
    table = tmp_path / "inputs.csv"
    table.write_text("time,a.Float64_input,a.Int8_input,a.Boolean_input,a.UInt64_input\n"
                     "0,0.0,-3,false,18446744073709551615\n1,2.0,7,true,5\n")
    result = simulate(System().add("a", fmi3_fmu("all_types")), stop_time=1.0, step_size=0.25,
                      inputs=table, progress=False,
                      variables=["a.Float64_output", "a.Int8_output", "a.Boolean_output", "a.UInt64_output"])
    np.testing.assert_allclose(result["a.Float64_output"], 2.0 * result.time, rtol=0, atol=1e-15)  # linear
    assert result["a.Int8_output"].tolist() == [-3, -3, -3, -3, 7]  # held
    assert result["a.Boolean_output"].tolist() == [0, 0, 0, 0, 1]
    assert result["a.UInt64_output"][0] == float(2 ** 64 - 1) and result["a.UInt64_output"][-1] == 5


def test_validate_names_a_component_with_clocks_in_one_line(fmi3_fmu, tmp_path):
    clocked = _with_description(fmi3_fmu("stop_at"), tmp_path / "clocked.fmu", (
        b"</ModelVariables>", b'<Clock name="tick" valueReference="99" causality="input" '
                              b'variability="discrete" intervalVariability="triggered"/></ModelVariables>'))
    problems = System().add("c", clocked).validate()
    assert any(p.where == "c" and "clocks" in p.message and "tick" in p.message and "\n" not in p.message
               for p in problems), problems


def test_units_convert_across_versions_with_the_fmus_unit_definitions(fmi3_fmu, c_fmu):
    # unit_probe (FMI 2): length = 250 t + 12.5 mm; the FMI 3 mass takes x_in in m
    system = (System().add("probe", c_fmu("unit_probe")).add("mass", fmi3_fmu("oscillator_mass3"))
              .connect("probe.length", "mass.x_in").set("mass.c_k", 1.0).set("mass.m", 1e30))
    assert system.validate() == []
    checked = system.check()
    assert checked.connections[0].factor == pytest.approx(1e-3) and checked.connections[0].offset == 0.0
    result = simulate(system, stop_time=1.0, step_size=0.25, progress=False, variables=["mass.F_out"])
    # the mass (1e30 kg) stays at rest: F_out = c_k (0 - x_in), x_in the probe's length in m
    np.testing.assert_allclose(result["mass.F_out"], -(250.0 * result.time + 12.5) / 1000.0, rtol=1e-12)


def _exported(system: System, path, **experiment) -> str:
    from orchestrate.ssp.exporter import export_ssp

    export_ssp(system, path, **experiment)
    return str(path)


def test_orchestrate_run_takes_an_ssp_with_fmi3_and_fmi2_components(fmi3_fmu, tmp_path):
    from tests.helpers.cli import orchestrate

    system = (System().add("events", fmi3_fmu("time_events")).add("mass", fmi3_fmu("oscillator_mass2"))
              .add("echo", fmi3_fmu("all_types")).connect("events.y", "mass.F_in")
              .connect("events.n", "echo.Int64_input").set("echo.Int8_input", -5))
    package = _exported(system, tmp_path / "mixed.ssp", stop_time=1.0, step_size=0.25)
    run = orchestrate("run", package, "-o", str(tmp_path / "out"), "--no-figures")
    assert run.returncode == 0, run.stderr
    import pandas as pd

    frame = pd.read_csv(tmp_path / "out" / "mixed.csv")
    at = frame[np.isclose(frame.time, 0.3, rtol=0, atol=1e-12)]
    assert at["events.y"].tolist() == [0.0, 1.5] and at["echo.Int64_output"].tolist() == [0, 1]
    assert (frame["echo.Int8_output"] == -5).all()


def test_orchestrate_run_exits_2_naming_a_value_that_does_not_fit(fmi3_fmu, tmp_path):
    from tests.helpers.cli import orchestrate

    path = fmi3_fmu("all_types")
    system = System().add("a", path).add("b", path).connect("a.Int64_output", "b.Int32_input")
    table = tmp_path / "big.csv"  # an SSV Integer is 32 bits: the Int64 value comes from a file
    table.write_text("time,a.Int64_input\n0,0\n0.25,-1099511627776\n")
    run = orchestrate("run", _exported(system, tmp_path / "overflow.ssp", stop_time=0.5, step_size=0.25),
                      "--input-file", str(table), "-o", str(tmp_path / "out"), "--no-figures")
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "a.Int64_output -> b.Int32_input" in lines[0] and "-1099511627776" in lines[0]
    assert "t = 0.25" in lines[0]


def test_pooled_instances_of_a_sweep_keep_event_mode_as_a_single_run_does(fmi3_fmu):
    from orchestrate.execution import Execution
    from orchestrate.experiment import Experiment
    from orchestrate.sweep.pool import SlavePool

    system = (System().add("events", fmi3_fmu("time_events")).add("echo", fmi3_fmu("all_types"))
              .connect("events.n", "echo.Int32_input").connect("events.y", "echo.Float64_input"))
    experiment = Experiment(stop_time=2.5, step_size=0.25, algorithm="jacobi")
    single = simulate(system, experiment, progress=False)
    pool = SlavePool()
    plain = Execution(system.check(), Experiment(stop_time=2.5, step_size=0.25,
                                                 algorithm_options={"event_mode": False}),
                      slave_pool=pool, progress=False).run()
    pooled = [Execution(system.check(), experiment, slave_pool=pool, progress=False).run()
              for _ in range(2)]
    # the instances made without Event Mode are not lent to runs that use it
    assert plain.info["events"] == 0 and pool.instantiated == 4 and pool.reused == 2
    for result in pooled:
        assert result.info["events"] == single.info["events"] == 4
        np.testing.assert_array_equal(result.time, single.time)
        np.testing.assert_array_equal(result.values, single.values)
    pool.close()


def test_new_instance_makes_the_instance_of_each_fmi_version_and_slave_refuses_fmi3(fmi3_fmu):
    from orchestrate.errors import FMULoadError
    from orchestrate.fmi3 import Slave3
    from orchestrate.fmu import Slave
    from orchestrate.instances import new_instance

    three, two = FMUFile(fmi3_fmu("oscillator_mass3")), FMUFile(fmi3_fmu("oscillator_mass2"))
    for fmu, cls in ((three, Slave3), (two, Slave)):
        slave = new_instance(fmu, "m")
        assert type(slave) is cls
        slave.free()
    with pytest.raises(FMULoadError, match="FMI 3 FMU.*new_instance"):
        Slave(three, "m")
