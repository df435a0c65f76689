"""The textbook exchange of values between communication points, shared by every parallel master.

After every instance has stepped from t to t + h:

1. every output is read (:meth:`Port.read`);
2. every input is set from its source (:meth:`Port.pull`; an input fed from a
   table takes the table's value, :mod:`orchestrate.inputs`), instance after
   instance in *feedthrough order*: an instance whose outputs depend directly
   on its inputs (ModelStructure dependencies; an output that lists none may
   depend on every input) reads them again right after its inputs are set,
   before they feed another instance or are recorded.

Step 1 is skipped for an instance whose outputs are read again in step 2
before any other instance takes them (its first values would never be used),
so a chain of instances pays one read and one set per instance.

An **algebraic loop** (a cycle of direct feedthrough across connections) has
no feedthrough order.  While stepping, the loop is broken where the
feedthrough order is (the instance of the loop declared first, in the
instance order): that instance's inputs take its sources' values read in
step 1, i.e. computed from the inputs of the previous communication point.
This is the one-step (Jacobi) delay every explicit co-simulation master puts in
an algebraic loop; it makes the loop's error first order in h.  At
initialization, :meth:`Exchange.initialize` removes it by fixed-point
iteration.

The feedthrough order is one of instances, not of single variables: two
instances that feed each other through outputs that depend on inputs, without
closing a loop variable by variable (a.y depends on a.u and feeds b.v; b.z
depends on b.w, not on b.v, and feeds a.u), are ordered as if they did close
one, with the same one-step delay.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np

from .coupling import Port, instance_order
from .errors import NonFiniteValueError, OrchestrateError
from .feedthrough import algebraic_loops, describe, direct_inputs

#: Fixed-point iteration of algebraic loops at initialization stops when no input
#: changes by more than ``LOOP_TOLERANCE * (1 + |value|)`` in one pass.
LOOP_TOLERANCE = 1e-12
#: ... and gives up after this many passes.
LOOP_ITERATIONS = 1000


# check_finite multiplies by zero on purpose: inf * 0 is NaN is how it finds an inf.
warnings.filterwarnings("ignore", "invalid value encountered in dot", RuntimeWarning, __name__)


def check_finite(array: np.ndarray, zeros: np.ndarray, names: list[tuple[Port, str]], t: float) -> None:
    """Raise NonFiniteValueError naming the first NaN or infinite value of the Real ``array``.

    Parameters
    ----------
    array : numpy.ndarray
        Real values exchanged (outputs read, or inputs set through a transformed connection).
    zeros : numpy.ndarray
        Zeros of the size of ``array``: ``array . 0`` is 0 when every value is finite,
        NaN otherwise (one cheap call).
    names : list of (Port, str)
        The port and variable of each value.
    t : float
        The time of the values [the models' time unit].
    """
    if array.dot(zeros) != 0.0:
        bad = int(np.flatnonzero(~np.isfinite(array))[0])
        port, variable = names[bad]
        raise NonFiniteValueError(port.name, variable, t, float(array[bad]), port.slave.messages[-20:])


def finite_checks(port: Port, clock) -> tuple[Callable[[], None] | None, Callable[[], None] | None]:
    """The checks of what ``port`` hands on, for a master that steps instances one after another.

    Returns
    -------
    (inputs, outputs) : callables or None
        ``inputs()`` checks the Real inputs set through a transformed connection
        (None if there are none), ``outputs()`` the Real outputs read (None if
        there are none); each raises :class:`~orchestrate.errors.NonFiniteValueError`
        at ``clock.time``.
    """
    def check(channel) -> Callable[[], None] | None:
        if channel is None or not channel.array.size:
            return None
        array, zeros, names = channel.array, np.zeros(channel.array.size), [(port, n) for n in channel.names]
        return lambda: check_finite(array, zeros, names, clock.time)
    return (check(port.inputs.get("Real")) if port.scaled_feeds else None,
            check(port.outputs.get("Real")))


def loop_note(loop: str) -> str:
    """What orchestrate does with the algebraic loop ``loop``, as one line of text.

    Parameters
    ----------
    loop : str
        The loop as :func:`~orchestrate.feedthrough.describe` writes it (``a.y -> b.u -> b.y -> a.u -> a.y``).
    """
    return (f"algebraic loop {loop}: initialization solves it by fixed-point iteration; while "
            "stepping, one instance of it takes outputs computed from the inputs of the previous "
            "communication point (see orchestrate.exchange)")


def _direct_outputs(port: Port) -> set[str]:
    """Outputs of ``port`` that depend directly on one of its inputs fed by a connection or a table."""
    fed = [name for channel in port.inputs.values() for name in channel.names] + list(port.file_inputs)
    variables = port.slave.fmu.variables
    return {name for channel in port.outputs.values() for name in channel.names
            if direct_inputs(variables[name], fed)}


class Exchange:
    """The prepared exchange of a list of ports (see the module docstring).

    Parameters
    ----------
    ports : list of Port
        Every port, in instance order (as :func:`~orchestrate.coupling.build_ports` returns them).

    Attributes
    ----------
    loops : list of list of str
        The algebraic loops, each a closed path of ``instance.variable``.
    """

    def __init__(self, ports: list[Port], clock=None) -> None:
        self.ports = ports
        #: The time of the values exchanged (``clock.time``), which a non-finite value names;
        #: None: :meth:`__call__` does not check them.
        self.clock = clock
        # (array, zeros, [(port, variable)]) of the Real values checked finite after each exchange:
        # transformed inputs first, as the cause of the outputs' values, then every output (one
        # array over all of them when the ports are a coupling.Ports)
        checked = [(p.inputs["Real"].array, [(p, n) for n in p.inputs["Real"].names])
                   for p in ports if p.scaled_feeds and "Real" in p.inputs]
        if hasattr(ports, "real_outputs"):
            checked.append((ports.real_outputs, ports.real_output_names))
        else:
            checked += [(p.outputs["Real"].array, [(p, n) for n in p.outputs["Real"].names])
                        for p in ports if "Real" in p.outputs]
        self._checked = tuple((a, np.zeros(a.size), names) for a, names in checked if a.size)
        direct = {p.name: _direct_outputs(p) for p in ports}
        names = [p.name for p in ports]
        edges = [(src, p.name) for p in ports for src, src_var, _ in p.sources if src_var in direct[src]]
        by_name = {p.name: p for p in ports}
        then: list = []
        setting: list = []  # the instance whose inputs each call of `then` sets (None: it reads)
        set_at: dict[str, int] = {}  # where in `then` each instance's inputs are set ...
        read_again_at: dict[str, int] = {}  # ... and its outputs read again
        for name in instance_order(names, edges):
            port = by_name[name]
            if port.inputs or port.file_inputs:
                set_at[name] = len(then)
                then.append(port.pull)
                setting.append(name)
                if direct[name]:
                    read_again_at[name] = len(then)
                    then.append(port.read)
                    setting.append(None)
        self._then = tuple(then)
        self._setting = tuple(setting)
        # The first read is needed unless the outputs are read again before any instance takes them.
        first_use: dict[str, int] = {}
        for p in ports:
            for src, _, _ in p.sources:
                first_use[src] = min(first_use.get(src, len(then)), set_at[p.name])
        self._first = tuple(p.read for p in ports if p.outputs and (
            p.name not in read_again_at or first_use.get(p.name, len(then)) < read_again_at[p.name]))
        self.loops = algebraic_loops({p.name: p.slave.fmu.variables for p in ports},
                                     [(src, src_var, p.name, dst_var)
                                      for p in ports for src, src_var, dst_var in p.sources])

    def __call__(self) -> None:
        """Exchange after a step: read the outputs, then set the inputs in feedthrough order.

        Then every Real output and every Real input set through a transformed
        connection is checked finite, before any instance steps on them.

        Raises
        ------
        NonFiniteValueError
            A value is NaN or infinite (naming it and ``clock.time``).
        """
        for read in self._first:
            read()
        self.set_inputs()
        if self.clock is not None:
            self.check(self.clock.time)

    def at_end(self, ended: str) -> None:
        """Exchange at the time instance ``ended`` ended the run: read every output, then set
        the inputs in feedthrough order, except those of ``ended`` (an FMU that returned
        fmi2Discard takes no more values), so the last point recorded holds what each
        input's source had there."""
        for port in self.ports:
            port.read()
        for call, setting in zip(self._then, self._setting):
            if setting != ended:
                call()

    def sequence(self) -> list[tuple[str, Port]]:
        """The exchange after a step as data: ``(call, port)`` in the order :meth:`__call__` makes
        them, ``call`` the name of the port's method (``read``, ``pull`` or ``pull_checked``)."""
        return [(call.__name__, call.__self__) for call in (*self._first, *self._then)]

    def checked_arrays(self) -> list[np.ndarray]:
        """The arrays of Real values :meth:`check` checks, in its order."""
        return [array for array, _, _ in self._checked]

    def check(self, time: float) -> None:
        """Raise NonFiniteValueError naming the first NaN or infinite value exchanged (at ``time``)."""
        for array, zeros, names in self._checked:
            check_finite(array, zeros, names, time)

    def initialize(self, time: float) -> None:
        """Exchange at an initialization point; iterate algebraic loops to a fixed point.

        Every output is read first, then the inputs are set in feedthrough order
        (which is exact without loops).  With algebraic loops the second part is
        repeated until no input changes by more than ``LOOP_TOLERANCE * (1 +
        |value|)`` in one pass.

        Parameters
        ----------
        time : float
            The time of the exchange, for the message of a loop that does not converge.

        Raises
        ------
        OrchestrateError
            A loop did not converge in ``LOOP_ITERATIONS`` passes (the message names it).
        """
        for port in self.ports:
            port.read()
        self.set_inputs()
        # the numbers decide convergence: a String takes its source's text in every pass
        inputs = [c.array for p in self.ports for c in p.inputs.values() if c.type not in ("String", "Binary")]
        if not self.loops or not inputs:
            return
        change = np.inf
        for _ in range(LOOP_ITERATIONS):
            before = np.concatenate(inputs)
            self.set_inputs()
            change = float(np.max(np.abs(np.concatenate(inputs) - before) / (1.0 + np.abs(before))))
            if change <= LOOP_TOLERANCE:  # NaN never is
                return
        loops = "; ".join(describe(loop) for loop in self.loops)
        raise OrchestrateError(
            f"the algebraic loop {loops} did not converge at t = {time:g}: after "
            f"{LOOP_ITERATIONS} fixed-point passes an input still changed by {change:.3g} "
            f"(relative), above the tolerance {LOOP_TOLERANCE:g}. Fixed-point iteration needs "
            "a loop gain below 1 in magnitude: change the gains, or break the loop with an "
            "instance whose outputs do not depend directly on its inputs")

    def set_inputs(self) -> None:
        """Set the inputs in feedthrough order, reading again the outputs that depend on them."""
        for call in self._then:
            call()
