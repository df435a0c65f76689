"""Algebraic loops named before a run: ``System.algebraic_loops()`` and ``orchestrate run``.

``gain`` (C, ``y = k u + b``) feeds its input through: two gains wired into each
other close a loop, a chain of them does not, and the two-mass oscillator's
feedback loop is no algebraic loop (each mass's outputs are its states).  The
command line names the loop once as a note and prints warnings as one line.
"""

from __future__ import annotations

import pytest

from orchestrate import System, cli, simulate
from orchestrate.errors import ValidationError
from orchestrate.ssp.exporter import export_ssp

from .gain_loop import gain_loop
from .two_mass_oscillator import oscillator_system

LOOP = "g2.y -> g1.u -> g1.y -> g2.u -> g2.y"


def test_a_loop_is_named_before_the_run_as_the_run_names_it(c_fmu):
    system = gain_loop(c_fmu("gain"), 0.5, 1.0, -1.5, 2.0)
    assert system.algebraic_loops() == [LOOP]
    with pytest.warns(UserWarning):
        result = simulate(system, stop_time=0.2, step_size=0.1, progress=False)
    assert result.info["algebraic_loops"] == [LOOP]


def test_three_gains_in_a_ring_and_a_chain_beside_it(c_fmu):
    gain = c_fmu("gain")
    system = System()
    for name in ("a", "b", "c", "d", "e"):
        system.add(name, gain)
    for source, sink in (("a", "b"), ("b", "c"), ("c", "a"), ("c", "d"), ("d", "e")):
        system.connect(f"{source}.y", f"{sink}.u")
    (loop,) = system.algebraic_loops()
    steps = loop.split(" -> ")
    assert steps[0] == steps[-1] and len(steps) == 7  # three outputs, three inputs, closed
    assert set(steps) == {f"{n}.{v}" for n in "abc" for v in "uy"}


def test_no_loop_in_a_chain_or_through_states(c_fmu):
    gain = c_fmu("gain")
    chain = System().add("g1", gain).add("g2", gain).connect("g1.y", "g2.u")
    assert chain.algebraic_loops() == []
    assert oscillator_system(c_fmu("oscillator_mass")).algebraic_loops() == []


def test_a_system_with_problems_is_refused_with_them(c_fmu):
    system = System().add("g1", c_fmu("gain")).connect("g1.y", "g1.nothing")
    with pytest.raises(ValidationError, match="has no variable 'nothing'"):
        system.algebraic_loops()


def test_orchestrate_run_notes_the_loop_once_and_prints_warnings_as_one_line(c_fmu, tmp_path, capsys):
    package = export_ssp(gain_loop(c_fmu("gain"), 0.5, 1.0, -1.5, 2.0), tmp_path / "loop.ssp",
                         stop_time=1.0, step_size=0.1)
    capsys.readouterr()
    status = cli.main(["run", str(package), "-o", str(tmp_path / "out"), "--step", "5"])
    assert status == 0
    err = capsys.readouterr().err.splitlines()
    notes = [line for line in err if "algebraic loop" in line]
    assert notes == [f"note: algebraic loop {LOOP}: initialization solves it by fixed-point "
                     "iteration; while stepping, one instance of it takes outputs computed from "
                     "the inputs of the previous communication point (see orchestrate.exchange)"]
    (step,) = [line for line in err if "step size" in line]
    assert step.startswith("warning: step size 5 is larger than the run from 0 to 1")
    assert not any(".py:" in line or "Warning" in line for line in err), err
