"""Values shared with the FMU's Linux front end, so that get and set stay in C.

The front end (``fmus/frontend/fmi2_frontend.c``) answers fmi2GetReal/Integer/
Boolean of outputs from a buffer this module fills, and keeps fmi2SetReal/
Integer/Boolean of inputs there until the next ``do_step`` takes them.  It calls
the step function the unit offers (:meth:`SharedValues.offer_step`) directly for
fmi2DoStep, past pythonfmu.  The buffer is the struct ``Shared`` of
:mod:`.frontend_layout`, whose layout :func:`attach` checks against the front end's
before it uses it.

Where there is no front end (pythonfmu's own binary, Windows) or it was switched
off (``FMU_COURSE_PURE_PYTHONFMU=1`` at fmi2Instantiate), :func:`attach` returns
None and every call goes through Python as pythonfmu does it.

Standard library only: this runs inside the FMUs.
"""

from __future__ import annotations

import ctypes
import operator
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from . import frontend_layout as layout
from .frontend_layout import ROLE_AFFINE, ROLE_FEEDTHROUGH, ROLE_INPUT, ROLE_OUTPUT, ROLE_PARAMETER
from .linear_exchange import Clock, FrontEndStep, fits, hand_over
from .model import UnitModel
from .signal_exchange import FrontEndSignal
from .spec import BOOLEAN, INTEGER, REAL, Variable

_TYPE_CODES = {REAL: layout.TYPE_REAL, INTEGER: layout.TYPE_INTEGER, BOOLEAN: layout.TYPE_BOOLEAN}
#: Causalities of the variables a step changes (published after every step).
_STEPPED = ("output", "independent")


#: Where an FMU keeps the front end: ``binaries/<folder>/<id>.so`` of FMI 2.0 and of FMI 3.0.
PLATFORM_FOLDERS = ("linux64", "x86_64-linux")

#: ``Shared *fmu_course_attach(int32_t size)`` of the front end.
_ATTACH = ctypes.CFUNCTYPE(ctypes.POINTER(layout.Shared), ctypes.c_int32)
#: ``void fmu_course_log(void *owner, int status, const char *category, const char *message)``.
_LOG = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)


def kind(variable: Variable, affine: bool = False) -> int:
    """The front end's code for what it may do with ``variable`` (0: leave it to Python).

    ``affine``: the unit publishes this feedthrough output as an affine function
    of its input (:class:`~.model.Affine`).
    """
    if variable.type not in _TYPE_CODES:
        return 0
    if variable.causality in _STEPPED:  # the independent variable: served as an output
        if not variable.depends_on:
            role = ROLE_OUTPUT
        else:
            role = ROLE_AFFINE if affine and variable.type == REAL else ROLE_FEEDTHROUGH
    elif variable.causality == "input":
        role = ROLE_INPUT
    elif variable.causality == "parameter":
        role = ROLE_PARAMETER
    else:
        return 0
    return role | _TYPE_CODES[variable.type] << 3


def _front_end(resources: str | None, model_identifier: str) -> int | None:
    """Handle of the already loaded front end of this FMU, found next to its resources
    folder (close it with ``_ctypes.dlclose``), or None."""
    import _ctypes

    if not resources or not sys.platform.startswith("linux"):
        return None
    for platform in PLATFORM_FOLDERS:
        path = Path(resources).parent / "binaries" / platform / f"{model_identifier}.so"
        try:  # RTLD_NOLOAD: only the copy the host loaded, never a second one
            return _ctypes.dlopen(str(path), os.RTLD_NOLOAD | os.RTLD_LOCAL)
        except OSError:
            continue
    return None


def _getter(names: list[str]) -> Callable[[object], tuple]:
    """``f(model)`` -> the attributes ``names`` of the model, as a tuple, in one call."""
    if not names:
        return lambda model: ()
    if len(names) == 1:
        single = operator.attrgetter(names[0])
        return lambda model: (single(model),)
    return operator.attrgetter(*names)


def _publisher(published: list[tuple[int, Variable]], affine: list[tuple[int, str]],
               arrays: dict[str, memoryview]) -> Callable[[UnitModel], None]:
    """``publish(model)``: one function, made once, that writes the values of ``published``
    (value reference, variable) and the forms of the ``affine`` outputs (value reference,
    name) of a model into the front end's ``arrays`` (``real``, ``integer``, ``base``,
    ``gain``, ``reference``), with no loop or lookup of the plan at each call."""
    reals = [(vr, v.name) for vr, v in published if v.type == REAL]
    integers = [(vr, v) for vr, v in published if v.type != REAL]
    namespace: dict[str, object] = {"real_values": _getter([name for _, name in reals]),
                                    "integer_values": _getter([v.name for _, v in integers]),
                                    **arrays}
    lines = ["def publish(model):"]
    if affine:
        lines.append("    forms = model.affine_outputs()")
        lines += [f"    _, base[{vr}], gain[{vr}], reference[{vr}] = forms[{name!r}]" for vr, name in affine]
    if reals:
        lines.append("    " + "".join(f"real[{vr}], " for vr, _ in reals) + "= real_values(model)")
    if integers:
        lines.append("    values = integer_values(model)")
        lines += [f"    integer[{vr}] = (1 if values[{i}] else 0)" if v.type == BOOLEAN
                  else f"    integer[{vr}] = int(values[{i}])" for i, (vr, v) in enumerate(integers)]
    lines.append("    return None")
    exec(compile("\n".join(lines), "<exchange.publish>", "exec"), namespace)  # noqa: S102
    return namespace["publish"]  # type: ignore[return-value]


class SharedValues:
    """The buffer of one instance: outputs published into it, inputs taken from it.

    Parameters
    ----------
    shared : frontend_layout.Shared
        The front end's struct (owned by the front end).
    variables : sequence of Variable
        The unit's variables; their index is their value reference.
    model : UnitModel
        The model; its :meth:`~.model.UnitModel.affine_outputs` are published as
        their affine forms, the other outputs and the inputs as values.
    log : callable, optional
        The front end's ``fmu_course_log`` (None: it cannot step the unit directly).
    steps_linear : bool
        The front end can make a :class:`~.linear_step.LinearStep` in C.
    """

    def __init__(self, shared: layout.Shared, variables: Sequence[Variable], model: UnitModel,
                 log: Callable[[int, int, bytes, bytes], None] | None = None,
                 steps_linear: bool = False) -> None:
        self._shared = shared
        self._log = log
        self._steps_linear = steps_linear  # the front end can make a linear step in C
        #: The step the front end makes in C (a linear step or a generator's), or None.
        self._c_step: FrontEndStep | FrontEndSignal | None = None
        self._index = {v.name: vr for vr, v in enumerate(variables)}
        self._outputs = [v.name for v in variables if v.causality == "output"]
        #: Value reference of the unit's time (its independent variable), -1 if none.
        self._time_reference = next((vr for vr, v in enumerate(variables) if v.causality == "independent"), -1)
        size = len(variables)

        def view(field: str, ctype: type, code: str) -> memoryview:
            """The front end's array ``field`` as a flat memoryview of ``code`` items."""
            array = (ctype * size).from_address(ctypes.addressof(getattr(shared, field).contents))
            return memoryview(array).cast("B").cast(code)

        self._real = view("real", ctypes.c_double, "d")
        self._integer = view("integer", ctypes.c_int32, "i")
        self._dirty = view("dirty", ctypes.c_ubyte, "B")
        source, kinds = view("source", ctypes.c_int32, "i"), view("kind", ctypes.c_ubyte, "B")
        index = self._index
        affine = model.affine_outputs()
        for vr, v in enumerate(variables):
            kinds[vr] = kind(v, v.name in affine)
            if v.name in affine:
                source[vr] = index[affine[v.name].input]
        self._model = model
        published = [(vr, v) for vr, v in enumerate(variables) if kinds[vr] and v.name not in affine]
        arrays = {"real": self._real, "integer": self._integer, "base": view("base", ctypes.c_double, "d"),
                  "gain": view("gain", ctypes.c_double, "d"),
                  "reference": view("reference", ctypes.c_double, "d")}
        affine_vrs = [(index[name], name) for name in affine]
        #: publish(model) for the outputs alone (after a step, which changes no input or
        #: parameter) and for every variable.
        self._publishers = {everything: _publisher(
            [(vr, v) for vr, v in published if everything or v.causality in _STEPPED], affine_vrs, arrays)
            for everything in (False, True)}
        self._inputs = [(vr, v.type) for vr, v in enumerate(variables)
                        if v.causality == "input" and kinds[vr]]

    def publish(self, everything: bool = True) -> None:
        """Write every output's current value and the affine outputs' forms into the
        buffer, and the inputs' and parameters' values unless ``everything`` is false
        (after a step)."""
        self._publishers[everything](self._model)
        if self._c_step is not None:
            self._c_step.publish(everything)

    def take_inputs(self, setters: dict[str, dict[int, Callable[[object], None]]]) -> None:
        """Hand the inputs set in C since the last call to ``setters[type][vr](value)``."""
        shared = self._shared
        if not shared.pending:
            return
        shared.pending = 0
        dirty = self._dirty
        for vr, type_name in self._inputs:
            if dirty[vr]:
                dirty[vr] = 0
                if type_name == REAL:
                    setters[REAL][vr](self._real[vr])
                elif type_name == BOOLEAN:
                    setters[BOOLEAN][vr](bool(self._integer[vr]))
                else:
                    setters[INTEGER][vr](int(self._integer[vr]))

    def offer_step(self, step: Callable[[float, float], int], clock: Clock | None = None,
                   may_step: Callable[[], bool] | None = None) -> bool:
        """Let the front end call ``step(t, h) -> FMI status`` directly for fmi2DoStep.

        ``step`` must hand what it logs to :meth:`forward_logs`.  The front end keeps
        a reference to it until the instance is freed or reset.  False where the
        front end cannot forward log messages (it then steps through pythonfmu).

        With ``clock`` (the unit's time) and ``may_step()`` (True while the unit would
        accept a step from ``clock.time``), a model with a
        :meth:`~.model.UnitModel.linear_step` (see :mod:`.linear_exchange`) or a
        :meth:`~.model.UnitModel.signal_step` (see :mod:`.signal_exchange`) is stepped
        in C while ``may_step()``.
        """
        if self._log is None:
            return False
        self._shared.step = hand_over(step)
        offered = self._steps_linear and clock is not None and may_step is not None
        plan = self._model.linear_step() if offered else None
        if plan is not None and fits(plan):
            self._c_step = FrontEndStep(self._shared.linear, self._model, self._index, clock, may_step,
                                        self._time_reference)
        elif offered and self._model.signal_step() is not None:
            self._c_step = FrontEndSignal(self._shared.signal, self._model, self._index, self._outputs,
                                          clock, may_step, self._time_reference)
        return True

    def forward_logs(self, queue: list) -> None:
        """Pass the messages in ``queue`` (pythonfmu ``LogMsg``) to the host, then empty it."""
        log, owner = self._log, self._shared.owner
        for message in queue:
            log(owner, int(message.status), str(message.category).encode(), str(message.msg).encode())
        queue.clear()

    def open(self) -> None:
        """Let the front end serve published outputs and take inputs (after publishing)."""
        self._shared.serving = 1
        self._shared.accepting = 1

    def stop_inputs(self) -> None:
        """Inputs go to Python again (the unit refuses to step on)."""
        self._shared.accepting = 0

    @property
    def return_early(self) -> bool:
        """True if the step may stop at an event it locates (set by the FMI 3 interface when
        the host allows early return)."""
        return bool(self._shared.return_early)

    def report_event(self, located: bool) -> None:
        """Tell the FMI 3 interface whether the step just made located an event (the step ended
        there, or the event was at its start)."""
        self._shared.located = located

    @property
    def serving(self) -> bool:
        """True while the front end answers gets of outputs from the buffer."""
        return bool(self._shared.serving)


def attach(resources: str | None, model_identifier: str, variables: Sequence[Variable],
           model: UnitModel) -> SharedValues | None:
    """The buffer the front end keeps for the instance being created, or None.

    Call while the instance is created (in ``__init__``, inside fmi2Instantiate
    or fmi2Reset).  None where there is no front end or it keeps every call in
    Python.

    Raises
    ------
    frontend_layout.LayoutMismatch
        If the front end's shared structs are not the runtime's (``sizeof`` or
        ``offsetof`` of a struct or field, or a constant, differs): it is not attached
        to, so every call goes through pythonfmu.
    """
    import _ctypes

    handle = _front_end(resources, model_identifier)
    if handle is None:
        return None

    def symbol(name: str) -> int | None:
        """Address of ``name`` in the front end, or None (an older front end)."""
        try:
            return _ctypes.dlsym(handle, name)
        except OSError:
            return None

    try:
        attach_address = symbol("fmu_course_attach")  # None: a front end without shared values
        if attach_address:  # its structs must be ours before anything is written into them
            table_address = symbol("fmu_course_layout")
            layout.check(layout.read_table(table_address) if table_address else {})
        pointer = _ATTACH(attach_address)(len(variables)) if attach_address else None
        log_address = symbol("fmu_course_log")  # None: it cannot step the unit directly
        log = _LOG(log_address) if pointer and log_address else None
        steps_linear = symbol("fmu_course_c_steps") is not None  # it makes linear steps in C
    finally:
        _ctypes.dlclose(handle)  # balance the RTLD_NOLOAD open; the host keeps it loaded
    return SharedValues(pointer.contents, variables, model, log, steps_linear) if pointer else None
