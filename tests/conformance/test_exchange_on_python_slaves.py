"""The master algorithms on Python test-double slaves (no FMI): the exchange, loops, termination.

Each test writes the textbook master loop by hand on the same Python models and
checks that orchestrate's algorithm does exactly the same, or checks a value
against its closed form.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from orchestrate.algorithms import Terminated, make_algorithm
from orchestrate.errors import NonFiniteValueError, OrchestrateError
from orchestrate.observers import FiniteCheck

from .python_slave import PythonSlave, python_ports

H = 0.05


def lag_step(state: str, source: str, tau: float):
    """Step function of tau dx/dt = u - x, integrated exactly with u held over the step."""
    def step(values: dict, t: float, h: float) -> None:
        u = values[source]
        values[state] = u + (values[state] - u) * math.exp(-h / tau)
    return step


def run(ports, algorithm: str, stop: float, h: float = H) -> list[dict[str, float]]:
    """Initialize and step ``ports`` to ``stop``; every output of every port at every point."""
    master = make_algorithm(algorithm, h)
    master.setup(ports, 0.0)
    master.exchange.initialize(0.0)
    rows = [snapshot(ports)]
    t = 0.0
    while t < stop - 1e-9 * h:
        t = master.advance(t, stop)
        rows.append(snapshot(ports))
    return rows


def snapshot(ports) -> dict[str, float]:
    return {f"{p.name}.{n}": float(c.array[k]) for p in ports for c in p.outputs.values()
            for k, n in enumerate(c.names)}


def two_lags_in_a_loop(calls=None):
    """a: x_a follows u_a (tau 0.3); b: x_b follows u_b (tau 0.7); a.x_a -> b.u_b, b.x_b -> a.u_a."""
    a = PythonSlave("a", {"u_a": 0.0}, {"x_a": 1.0}, lag_step("x_a", "u_a", 0.3),
                    dependencies={"x_a": ()}, calls=calls)
    b = PythonSlave("b", {"u_b": 0.0}, {"x_b": -0.5}, lag_step("x_b", "u_b", 0.7),
                    dependencies={"x_b": ()}, calls=calls)
    return python_ports([a, b], [("a.x_a", "b.u_b"), ("b.x_b", "a.u_a")])


def test_jacobi_in_a_feedback_loop_is_the_textbook_jacobi_loop():
    rows = run(two_lags_in_a_loop(), "jacobi", 2.0)
    # the textbook loop: both step on the inputs of t, then outputs read, then inputs set
    x_a, x_b = 1.0, -0.5
    u_a, u_b = x_b, x_a
    expected = [(x_a, x_b)]
    for _ in range(len(rows) - 1):
        x_a = u_a + (x_a - u_a) * math.exp(-H / 0.3)
        x_b = u_b + (x_b - u_b) * math.exp(-H / 0.7)
        u_a, u_b = x_b, x_a
        expected.append((x_a, x_b))
    got = [(r["a.x_a"], r["b.x_b"]) for r in rows]
    assert np.max(np.abs(np.array(got) - np.array(expected))) < 1e-12


def test_breakpoints_without_breakpoints_is_jacobi():
    assert run(two_lags_in_a_loop(), "breakpoints", 2.0) == run(two_lags_in_a_loop(), "jacobi", 2.0)


def test_gauss_seidel_in_a_feedback_loop_is_the_textbook_gauss_seidel_loop():
    rows = run(two_lags_in_a_loop(), "gauss_seidel", 2.0)
    x_a, x_b = 1.0, -0.5
    expected = [(x_a, x_b)]
    for _ in range(len(rows) - 1):
        x_a = x_b + (x_a - x_b) * math.exp(-H / 0.3)   # a first, on b's newest output
        x_b = x_a + (x_b - x_a) * math.exp(-H / 0.7)   # then b, on a's output just computed
        expected.append((x_a, x_b))
    got = [(r["a.x_a"], r["b.x_b"]) for r in rows]
    assert np.max(np.abs(np.array(got) - np.array(expected))) < 1e-12


def feedthrough_chain(calls):
    """s (a state) -> g (y = 2 u, direct feedthrough) -> r (a state), and r -> s: a feedback loop."""
    s = PythonSlave("s", {"u_s": 0.0}, {"x_s": 1.0}, lag_step("x_s", "u_s", 0.5),
                    dependencies={"x_s": ()}, calls=calls)

    def gain(values):
        values["y"] = 2.0 * values["u"]
    g = PythonSlave("g", {"u": 0.0}, {"y": 0.0}, lambda values, t, h: gain(values), feedthrough=gain,
                    dependencies={"y": ("u",)}, calls=calls)
    r = PythonSlave("r", {"u_r": 0.0}, {"x_r": 0.0}, lag_step("x_r", "u_r", 0.2),
                    dependencies={"x_r": ()}, calls=calls)
    # declared so that the instance order puts r before g: the exchange must still set g first
    return python_ports([r, s, g], [("s.x_s", "g.u"), ("g.y", "r.u_r"), ("r.x_r", "s.u_s")])


def test_the_exchange_reads_outputs_after_every_step_and_feedthrough_after_its_input_is_set():
    calls: list = []
    ports = feedthrough_chain(calls)
    master = make_algorithm("jacobi", H)
    master.setup(ports, 0.0)
    master.exchange.initialize(0.0)
    x_s = snapshot(ports)["s.x_s"]
    calls.clear()
    master.advance(0.0, 1.0)
    steps = [k for k, c in enumerate(calls) if c[1] == "step"]
    sets = [k for k, c in enumerate(calls) if c[1] == "set"]
    assert len(steps) == 3 and max(steps) < min(sets)  # every instance stepped before any input is set
    # g's output is read after g's input is set, and before it is set into r
    g_set = calls.index(("g", "set", ("u",)))
    g_get = next(k for k, c in enumerate(calls) if c == ("g", "get", ("y",)) and k > g_set)
    assert g_get < calls.index(("r", "set", ("u_r",)))
    # so r receives 2 x_s(t + h), not a value of the previous communication point
    x_s_new = snapshot(ports)["s.x_s"]
    assert x_s_new != x_s
    assert ports[[p.name for p in ports].index("r")].inputs["Real"].array[0] == 2.0 * x_s_new


def gains_in_a_loop(k1: float, b1: float, k2: float, b2: float):
    def gain(k, b, u, y):
        def feedthrough(values):
            values[y] = k * values[u] + b
        return feedthrough
    one, two = gain(k1, b1, "u1", "y1"), gain(k2, b2, "u2", "y2")
    g1 = PythonSlave("g1", {"u1": 0.0}, {"y1": 0.0}, lambda v, t, h: one(v), feedthrough=one,
                     dependencies={"y1": ("u1",)})
    g2 = PythonSlave("g2", {"u2": 0.0}, {"y2": 0.0}, lambda v, t, h: two(v), feedthrough=two)
    return python_ports([g1, g2], [("g1.y1", "g2.u2"), ("g2.y2", "g1.u1")])


def test_an_algebraic_loop_initializes_to_its_fixed_point():
    ports = gains_in_a_loop(0.8, 1.0, -0.9, 0.5)
    master = make_algorithm("jacobi", H)
    master.setup(ports, 0.0)
    assert master.exchange.loops == [["g2.y2", "g1.u1", "g1.y1", "g2.u2", "g2.y2"]]
    master.exchange.initialize(0.0)
    y1 = (0.8 * 0.5 + 1.0) / (1 - 0.8 * -0.9)  # y1 = k1 (k2 y1 + b2) + b1
    values = snapshot(ports)
    assert values["g1.y1"] == pytest.approx(y1, rel=1e-11)
    assert values["g2.y2"] == pytest.approx(-0.9 * y1 + 0.5, rel=1e-11)


def test_an_algebraic_loop_that_does_not_converge_is_named():
    ports = gains_in_a_loop(1.5, 1.0, -1.0, 0.0)
    master = make_algorithm("jacobi", H)
    master.setup(ports, 0.0)
    with pytest.raises(OrchestrateError, match=r"algebraic loop g2\.y2 -> g1\.u1 -> g1\.y1 -> "
                                               r"g2\.u2 -> g2\.y2 did not converge at t = 0"):
        master.exchange.initialize(0.0)


def test_an_instance_that_ends_the_run_has_its_last_successful_time_and_outputs_kept():
    def step(values, t, h):
        if t + h > 0.33:
            values["y"] = 0.33
            return counter.end(0.33)
        values["y"] = t + h
    counter = PythonSlave("counter", {}, {"y": 0.0}, step, dependencies={"y": ()})
    ports = python_ports([counter], [])
    master = make_algorithm("jacobi", 0.1)
    master.setup(ports, 0.0)
    master.exchange.initialize(0.0)
    t = 0.0
    with pytest.raises(Terminated) as ended:
        while True:
            t = master.advance(t, 1.0)
    assert ended.value.time == 0.33 and ended.value.instance == "counter"
    assert snapshot(ports)["counter.y"] == 0.33  # read at the last successful time


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_the_first_non_finite_output_stops_the_run_naming_instance_variable_and_time(bad):
    def step(values, t, h):
        values["y"] = bad if t + h > 0.25 else 1.0
    ok = PythonSlave("ok", {}, {"z": 3.0}, lambda v, t, h: None, dependencies={"z": ()})
    broken = PythonSlave("broken", {}, {"x": 0.0, "y": 0.0}, step, dependencies={"x": (), "y": ()})
    ports = python_ports([ok, broken], [])
    master, check = make_algorithm("jacobi", 0.1), FiniteCheck()
    master.setup(ports, 0.0)
    check.simulation_initialized(ports, 0.0, 1.0, 0.1)
    t = 0.0
    with pytest.raises(NonFiniteValueError) as error:
        while t < 1.0:
            t = master.advance(t, 1.0)
            check.step_complete(t)
    assert (error.value.instance, error.value.variable) == ("broken", "y")
    assert error.value.time == pytest.approx(0.3)
    assert f"broken.y is {bad} at t = 0.3" in str(error.value)
