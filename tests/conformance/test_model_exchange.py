"""Model Exchange FMUs as instances of a co-simulation, on C test FMUs with analytic solutions.

The FMUs (``cfmu_me/models``): ``decay_me`` (dx/dt = -k (x - u), a step event below
``x_low``), ``ball_me`` (a bouncing
ball: state events; ``ball_me3`` the same model as FMI 3.0), ``stair_me`` (time events, event iteration, a discrete input, the
end of the run); ``decay_cs`` is the Co-Simulation twin of ``decay_me``.  The integrator's
tolerance is each FMU's DefaultExperiment tolerance (``decay_me`` 1e-8, ``ball_me`` 1e-10).
"""

from __future__ import annotations

import math
import shutil
import zipfile

import numpy as np
import pytest

from orchestrate import System, simulate
from orchestrate import integrator
from orchestrate.errors import ValidationError
from orchestrate.instances import new_instance
from orchestrate.fmu import FMUFile
from orchestrate.interfaces import CO_SIMULATION, MODEL_EXCHANGE
from tests.helpers.analytic import bouncing_ball_height, bouncing_ball_impacts

DECAY_TOLERANCE, BALL_TOLERANCE = 1e-8, 1e-10  # the DefaultExperiments' tolerances
G, E, H0, V_MIN = 9.81, 0.7, 1.0, 0.1           # ball_me's parameters


def impacts() -> list[tuple[float, float]]:
    """The ball's impacts, analytic: (time [s], speed it leaves with [m/s])."""
    return bouncing_ball_impacts(H0, G, E, V_MIN)


@pytest.mark.parametrize("fmu", ["ball_me", "ball_me3"])  # FMI 2.0 and FMI 3.0
def test_the_ball_bounces_at_its_analytic_impact_times(me_fmu, fmu):
    result = simulate(System().add("ball", me_fmu(fmu)), stop_time=3.0, step_size=0.01)
    assert result.status == "completed" and result.info["interfaces"] == {"ball": MODEL_EXCHANGE}
    frame = result.to_pandas()
    located = np.unique(frame["ball.t_impact"].to_numpy())[1:]  # the time of each impact, as the FMU saw it
    expected = np.array([time for time, _ in impacts()])
    assert len(located) == len(expected) == frame["ball.impacts"].iloc[-1] == 11
    assert np.max(np.abs(located - expected)) < 1e-10
    assert np.max(np.abs(frame["ball.h"].to_numpy() - bouncing_ball_height(frame.index.to_numpy(), H0, G, E, V_MIN))) < 100 * BALL_TOLERANCE


@pytest.mark.parametrize("step_size", [0.1, 0.01])
def test_decay_is_integrated_within_its_tolerance(me_fmu, step_size):
    system = System().add("d", me_fmu("decay_me"), parameters={"k": 2.0})
    frame = simulate(system, stop_time=5.0, step_size=step_size).to_pandas()
    error = np.abs(frame["d.y"].to_numpy() - np.exp(-2.0 * frame.index.to_numpy()))
    assert 0 < np.max(error) < DECAY_TOLERANCE


@pytest.mark.parametrize("step_size", [0.1, 0.03])
def test_a_step_event_is_handled_after_the_step_it_was_asked_in(me_fmu, step_size):
    system = System().add("d", me_fmu("decay_me"), parameters={"k": 2.0, "x_low": 0.5})
    frame = simulate(system, stop_time=1.0, step_size=step_size).to_pandas()
    crossing = math.log(2.0) / 2.0  # x = exp(-2 t) reaches x_low = 0.5
    after = frame.index[frame["d.low"] == 1]
    assert after[0] == frame.index[frame.index > crossing][0]  # the first communication point after it
    assert list(frame["d.low"]) == [int(t > crossing) for t in frame.index]


@pytest.mark.parametrize("period", [1.0, 0.3])  # time events at communication points, and between them
def test_the_stair_steps_at_its_time_events_and_ends_the_run(me_fmu, period):
    system = System().add("stair", me_fmu("stair_me"), parameters={"period": period, "last": 7})
    result = simulate(system, stop_time=10.0, step_size=0.25)
    assert result.status == "terminated" and result.info["end_time"] == pytest.approx(7 * period, abs=1e-12)
    frame = result.to_pandas()
    t = frame.index.to_numpy()
    assert list(frame["stair.counter"]) == list(np.floor(t / period + 1e-9).astype(int))
    assert list(frame["stair.doubled"]) == list(2 * frame["stair.counter"])  # the second pass of each event
    assert frame["stair.counter"].iloc[-1] == 7


def test_a_discrete_input_set_between_steps_takes_effect_at_the_next_event(me_fmu):
    system = System().add("stair", me_fmu("stair_me"))
    table = {"time": np.array([0.0, 2.5]), "stair.increment": np.array([1, 10])}
    frame = simulate(system, stop_time=5.0, step_size=0.25, inputs=table).to_pandas()
    steps = np.floor(frame.index.to_numpy() + 1e-9).astype(int)
    assert list(frame["stair.counter"]) == [int(n) if n <= 2 else 2 + 10 * int(n - 2) for n in steps]


def _lag_into_decay(c_fmu, me_fmu) -> tuple[System, str, object]:
    """A Co-Simulation lag (y = 1 - exp(-t)) feeding a Model Exchange decay (k = 2, x0 = 0)."""
    system = System().add("lag", c_fmu("first_order_lag"), parameters={"u": 1.0})
    system.add("d", me_fmu("decay_me"), parameters={"k": 2.0, "x0": 0.0}).connect("lag.y", "d.u")
    return system, "d.y", lambda t: 1 - 2 * np.exp(-t) + np.exp(-2 * t)


def _decay_into_lag(c_fmu, me_fmu) -> tuple[System, str, object]:
    """A Model Exchange decay (x = exp(-2 t)) feeding a Co-Simulation lag (T = 1)."""
    system = System().add("d", me_fmu("decay_me"), parameters={"k": 2.0, "x0": 1.0})
    system.add("lag", c_fmu("first_order_lag")).connect("d.y", "lag.u")
    return system, "lag.y", lambda t: np.exp(-t) - np.exp(-2 * t)


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel"])
@pytest.mark.parametrize("coupled", [_lag_into_decay, _decay_into_lag])
def test_the_coupling_error_of_a_model_exchange_unit_is_first_order(c_fmu, me_fmu, coupled, algorithm):
    system, output, exact = coupled(c_fmu, me_fmu)
    errors = []
    for step_size in (0.1, 0.05, 0.025, 0.0125):
        frame = simulate(system, stop_time=5.0, step_size=step_size, algorithm=algorithm).to_pandas()
        errors.append(np.max(np.abs(frame[output].to_numpy() - exact(frame.index.to_numpy()))))
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all(np.abs(ratios - 2) < 0.2), ratios


def test_a_model_exchange_unit_in_a_loop_runs_with_rollback(c_fmu, me_fmu):
    system, output, exact = _decay_into_lag(c_fmu, me_fmu)
    coarse = simulate(system, stop_time=5.0, step_size=0.1, algorithm="jacobi").to_pandas()
    adaptive = simulate(system, stop_time=5.0, step_size=0.1, algorithm="adaptive", output_interval=0.1)
    assert adaptive.info["rejected_steps"] > 0  # it rolled the Model Exchange instance back
    frame = adaptive.to_pandas()
    error = np.max(np.abs(frame[output].to_numpy() - exact(frame.index.to_numpy())))
    assert error < np.max(np.abs(coarse[output].to_numpy() - exact(coarse.index.to_numpy()))) / 10


@pytest.fixture(scope="module")
def both_interfaces(c_fmu, me_fmu, tmp_path_factory) -> str:
    """``decay_me`` and its Co-Simulation twin ``decay_cs`` in one FMU with both interfaces."""
    me, cs = me_fmu("decay_me"), c_fmu("decay_cs")
    target = tmp_path_factory.mktemp("both") / "decay_both.fmu"
    shutil.copy(me, target)
    with zipfile.ZipFile(me) as archive:
        description = archive.read("modelDescription.xml").decode()
    element = ('<CoSimulation modelIdentifier="decay_cs" canHandleVariableCommunicationStepSize="true" '
               'canGetAndSetFMUstate="true"/>\n  <ModelExchange')
    with zipfile.ZipFile(cs) as source, zipfile.ZipFile(target, "w") as archive:
        archive.writestr("modelDescription.xml", description.replace("<ModelExchange", element, 1))
        archive.writestr("binaries/linux64/decay_cs.so", source.read("binaries/linux64/decay_cs.so"))
        with zipfile.ZipFile(me) as original:
            archive.writestr("binaries/linux64/decay_me.so", original.read("binaries/linux64/decay_me.so"))
    return str(target)


@pytest.mark.parametrize("interface, bound", [(None, 1e-12), (MODEL_EXCHANGE, DECAY_TOLERANCE)])
def test_an_fmu_with_both_interfaces_runs_co_simulation_unless_asked(both_interfaces, interface, bound):
    system = System().add("d", both_interfaces, parameters={"k": 2.0}, interface=interface)
    result = simulate(system, stop_time=5.0, step_size=0.1)
    assert result.info["interfaces"] == {"d": interface or CO_SIMULATION}
    frame = result.to_pandas()
    assert np.max(np.abs(frame["d.y"].to_numpy() - np.exp(-2.0 * frame.index.to_numpy()))) < bound


def test_model_exchange_and_co_simulation_instances_of_one_file_run_side_by_side(both_interfaces):
    system = System().add("cs", both_interfaces).add("me", both_interfaces, interface=MODEL_EXCHANGE)
    result = simulate(system, stop_time=1.0, step_size=0.1)
    assert result.info["interfaces"] == {"cs": CO_SIMULATION, "me": MODEL_EXCHANGE}
    assert np.max(np.abs(result.to_pandas()["cs.y"] - result.to_pandas()["me.y"])) < DECAY_TOLERANCE


def test_a_model_exchange_instance_says_what_it_is(me_fmu):
    slave = new_instance(FMUFile.open(me_fmu("decay_me")), "d")
    try:
        assert slave.INTERFACE == MODEL_EXCHANGE and slave.tolerance == DECAY_TOLERANCE
    finally:
        slave.free()


@pytest.mark.parametrize("fmu, interface, words", [
    ("decay_me", CO_SIMULATION, ["decay_me.fmu has no Co-Simulation interface (Model Exchange only)",
                                 "leave out interface='co_simulation'"]),
    ("first_order_lag", MODEL_EXCHANGE, ["first_order_lag.fmu has no Model Exchange interface "
                                         "(Co-Simulation only)", "leave out interface='model_exchange'"]),
])
def test_an_interface_the_fmu_lacks_is_refused_in_one_line(c_fmu, me_fmu, fmu, interface, words):
    path = me_fmu(fmu) if fmu.endswith("_me") else c_fmu(fmu)
    problems = System().add("x", path, interface=interface).validate()
    assert len(problems) == 1 and "\n" not in problems[0].message
    assert all(word in problems[0].message for word in words), problems[0].message


def test_an_unknown_interface_is_refused_when_added(me_fmu):
    with pytest.raises(ValidationError) as raised:
        System().add("x", me_fmu("decay_me"), interface="ME")
    assert "interface 'ME' is not one orchestrate runs: choose 'co_simulation' or 'model_exchange'" \
        in str(raised.value)


def test_an_integration_that_fails_is_one_error_naming_cvode(me_fmu, monkeypatch, capfd):
    monkeypatch.setattr(integrator, "MAX_STEPS", 2)
    with pytest.raises(integrator.IntegrationError) as raised:
        simulate(System().add("d", me_fmu("decay_me")), stop_time=5.0, step_size=1.0)
    message = str(raised.value)
    assert message.startswith("d: CVode returned error -1") and "mxstep" in message and "\n" not in message
    assert raised.value.result.status == "failed"
    assert capfd.readouterr().err == ""  # neither CVode's messages nor a traceback printed


def test_an_ssp_keeps_which_interface_each_component_runs_through(both_interfaces, tmp_path):
    from orchestrate.ssp.exporter import export_ssp
    from orchestrate.ssp.importer import load_ssp

    system = System().add("cs", both_interfaces).add("me", both_interfaces, interface=MODEL_EXCHANGE)
    path = export_ssp(system, tmp_path / "both.ssp", stop_time=1.0, step_size=0.1)
    loaded, _ = load_ssp(path)
    assert {name: spec.interface for name, spec in loaded.instances.items()} == \
        {"cs": CO_SIMULATION, "me": MODEL_EXCHANGE}
    result = simulate(loaded, stop_time=1.0, step_size=0.1)
    assert result.info["interfaces"] == {"cs": CO_SIMULATION, "me": MODEL_EXCHANGE}


def test_pooled_instances_of_a_sweep_run_each_interface_as_a_single_run_does(both_interfaces, me_fmu):
    from orchestrate.execution import Execution
    from orchestrate.experiment import Experiment
    from orchestrate.sweep.pool import SlavePool

    experiment = Experiment(stop_time=3.0, step_size=0.01)
    pool = SlavePool()
    for system in (System().add("ball", me_fmu("ball_me")),
                   System().add("d", both_interfaces), System().add("d", both_interfaces, interface=MODEL_EXCHANGE)):
        single = simulate(system, experiment, progress=False)
        for _ in range(2):  # the second run reuses the instance after fmi2Reset
            pooled = Execution(system.check(), experiment, slave_pool=pool, progress=False).run()
            assert pooled.info["interfaces"] == single.info["interfaces"]
            np.testing.assert_array_equal(pooled.values, single.values)
    assert pool.instantiated == 3 and pool.reused == 3  # one instance per file and interface
    pool.close()


def test_a_binary_without_the_model_exchange_functions_is_refused_in_one_line(c_fmu, tmp_path):
    source, target = c_fmu("first_order_lag"), tmp_path / "relabelled.fmu"
    with zipfile.ZipFile(source) as original, zipfile.ZipFile(target, "w") as copy:
        for item in original.infolist():
            data = original.read(item)
            if item.filename == "modelDescription.xml":  # its Co-Simulation binary, declared Model Exchange
                data = data.replace(b"<CoSimulation", b"<ModelExchange").replace(
                    b' canHandleVariableCommunicationStepSize="true"', b"")
            copy.writestr(item, data)
    problems = System().add("x", target).validate()
    assert len(problems) == 1 and "\n" not in problems[0].message
    assert problems[0].message == ("relabelled.fmu declares Model Exchange but its binary lacks "
                                   "fmi2EnterEventMode, fmi2NewDiscreteStates, fmi2EnterContinuousTimeMode, ...: "
                                   "export the FMU with its Model Exchange functions")


def test_an_fmu_call_failing_inside_cvode_is_raised_as_that_error(capfd):
    from orchestrate.errors import FMUError

    state = {"x": 1.0, "t": 0.0}

    def get_x(pointer, n):
        pointer[0] = state["x"]

    def set_x(pointer, n):
        state["x"] = pointer[0]

    def get_dx(pointer, n):  # dx/dt = -x, refused from t = 0.5 on
        if state["t"] >= 0.5:
            state["error"] = FMUError("d", "fmi2GetDerivatives", state["t"], "error", [])
            raise state["error"]
        pointer[0] = -state["x"]

    def nominals(pointer, n):
        pointer[0] = 1.0

    def set_time(t):
        state["t"] = t

    solver = integrator.Integrator("d", 1, 0, get_x, set_x, get_dx, lambda p, n: None, nominals, set_time,
                                   start=0.0, tolerance=1e-8)
    reached, event = solver.advance(0.25)
    assert (reached, event) == (0.25, False) and state["x"] == pytest.approx(math.exp(-0.25), abs=1e-8)
    with pytest.raises(FMUError) as raised:
        solver.advance(1.0)
    assert raised.value is state["error"] and str(raised.value).startswith("d: fmi2GetDerivatives returned error")
    assert capfd.readouterr().err == ""  # neither CVode's message nor a traceback from the callback
