"""The memory the FMU's Linux front end shares with the runtime: its one definition.

The front end (``fmus/frontend``) and the runtime (:mod:`.exchange`,
:mod:`.linear_exchange`, :mod:`.signal_exchange`) read and write the same structs.
They are declared here, as ctypes Structures, and only here: the build generates
the front end's C header ``layouts.h`` from :data:`STRUCTS` and :data:`CONSTANTS`
(``fmus/frontend/layout_header.py``), and the front end exports a table of the
``sizeof`` and ``offsetof`` its compiler gave every struct and field, and of the
constants, which :func:`mismatches` compares with ctypes' own before the runtime
attaches to the front end's buffers.

Standard library only: this runs inside the FMUs.
"""

from __future__ import annotations

import ctypes
import functools

from .signal_step import SHAPES

# -- codes ---------------------------------------------------------------------------------
#: What the front end may do with a value reference: the role in ``Shared.kind``'s low three
#: bits (0: leave it to Python; a feedthrough output is left to Python while its input is
#: pending, an affine one computed as ``base + gain * (input - reference)``).
ROLE_PYTHON, ROLE_OUTPUT, ROLE_INPUT, ROLE_FEEDTHROUGH, ROLE_AFFINE, ROLE_PARAMETER = range(6)
#: ... and the type in the next two bits.
TYPE_REAL, TYPE_INTEGER, TYPE_BOOLEAN = range(3)
#: Where a linear step's form is written: ``Shared.real[target]`` or ``Shared.reference[target]``.
INTO_REAL, INTO_REFERENCE = 0, 1
#: ``Signal.shape``: 0 (the unit steps in Python), else 1 + the index of the shape in SHAPES.
SHAPE_CODES = {f"SHAPE_{shape.upper()}": code for code, shape in enumerate(("none", *SHAPES))}

# -- capacities ----------------------------------------------------------------------------
#: States, output forms and discretizations kept (a grid's step sizes round to two or three)
#: of the linear step.
LINEAR_STATES, LINEAR_FORMS, LINEAR_SLOTS = 8, 16, 4
#: Breakpoints of a generator's step.
SIGNAL_BREAKPOINTS = 8

# -- structs -------------------------------------------------------------------------------


class Form(ctypes.Structure):
    """One output of the linear step: ``[-](term0 [+ term1]) [/ divisor]``, term k being
    ``[gain[k] *](x[minuend[k]] [- x[subtrahend[k]]])`` and the operand index n standing for
    0.0 (``linear_step.Form``)."""

    _fields_ = [
        ("target", ctypes.c_int32),         # value reference written
        ("into", ctypes.c_int32),           # INTO_REAL or INTO_REFERENCE
        ("terms", ctypes.c_int32),          # 1 or 2
        ("negate", ctypes.c_int32),
        ("scaled", ctypes.c_int32 * 2),     # term k is multiplied by gain[k]
        ("minuend", ctypes.c_int32 * 2),
        ("subtrahend", ctypes.c_int32 * 2),  # -1: none
        ("divided", ctypes.c_int32),        # divided by divisor
        ("gain", ctypes.c_double * 2),
        ("divisor", ctypes.c_double),
    ]


class Linear(ctypes.Structure):
    """A linear unit's step (``linear_exchange.FrontEndStep``): the state, the
    discretizations of the step sizes in use and the outputs as forms of the state."""

    _fields_ = [
        ("n", ctypes.c_int32),              # number of states; 0: the unit steps in Python
        ("stepping", ctypes.c_int32),       # set by Python: the unit would accept a step from time
        ("ahead", ctypes.c_int32),          # C stepped since Python last saw the state
        ("input", ctypes.c_int32),          # value reference of u
        ("rate", ctypes.c_int32),           # value reference of du
        ("forms", ctypes.c_int32),          # number of form
        ("clock", ctypes.c_int32),          # value reference of the unit's time; -1: none
        # slot k holds the matrices of the step sizes shortest[k] .. longest[k] (step sizes
        # between two that share matrices share them too); written by Python
        ("sized", ctypes.c_int32 * LINEAR_SLOTS),
        ("shortest", ctypes.c_double * LINEAR_SLOTS),
        ("longest", ctypes.c_double * LINEAR_SLOTS),
        ("time", ctypes.c_double),          # the unit's time [s]
        # a step from t is accepted if |t - time| <= tolerance * max(|t|, |time|, |h|, 1)
        ("tolerance", ctypes.c_double),
        ("x", ctypes.c_double * LINEAR_STATES),
        ("phi", ctypes.c_double * (LINEAR_STATES * LINEAR_STATES) * LINEAR_SLOTS),  # row-major
        ("gamma0", ctypes.c_double * LINEAR_STATES * LINEAR_SLOTS),
        ("gamma1", ctypes.c_double * LINEAR_STATES * LINEAR_SLOTS),
        ("form", Form * LINEAR_FORMS),
        ("discretize", ctypes.c_void_p),    # Python discretize(h) -> its slot, -1: cannot
        ("pull", ctypes.c_void_p),          # Python pull(): the state and time from here
    ]


class Signal(ctypes.Structure):
    """A generator's step (``signal_exchange.FrontEndSignal``): the shape, its parameters
    (``signal_step.SHAPES``) and the breakpoints."""

    _fields_ = [
        ("shape", ctypes.c_int32),          # SHAPE_*; SHAPE_NONE: the unit steps in Python
        ("stepping", ctypes.c_int32),       # set by Python: the unit would accept a step from time
        ("ahead", ctypes.c_int32),          # C stepped since Python last saw the time
        ("value", ctypes.c_int32),          # value references of the outputs: the value,
        ("slope", ctypes.c_int32),          # its rate
        ("next", ctypes.c_int32),           # and the next breakpoint
        ("clock", ctypes.c_int32),          # value reference of the unit's time; -1: none
        ("breakpoints", ctypes.c_int32),    # number of breakpoint
        ("time", ctypes.c_double),          # the unit's time [s]
        ("tolerance", ctypes.c_double),     # of the step's start, as Linear.tolerance
        # t is at breakpoint b if t >= b - snap * max(1, |b|) (signals.py reached)
        ("snap", ctypes.c_double),
        ("none", ctypes.c_double),          # the next breakpoint when none follows
        ("offset", ctypes.c_double),
        ("amplitude", ctypes.c_double),
        ("start", ctypes.c_double),
        ("end", ctypes.c_double),
        ("omega", ctypes.c_double),
        ("breakpoint", ctypes.c_double * SIGNAL_BREAKPOINTS),  # increasing
        ("pull", ctypes.c_void_p),          # Python pull(): the time from here
    ]


class Shared(ctypes.Structure):
    """The buffer of one instance, indexed by value reference (``exchange.SharedValues``).

    Python fills ``kind`` when it attaches, publishes every output into ``real`` and
    ``integer`` and raises ``serving`` when they are current, and raises ``accepting``
    while inputs may be set; the front end clears both on every call that changes the
    mode, so that it and everything after it go to Python until Python raises them again.
    """

    _fields_ = [
        ("size", ctypes.c_int32),           # number of value references, 0 .. size - 1
        ("serving", ctypes.c_int32),        # outputs may be read from the buffer
        ("accepting", ctypes.c_int32),      # inputs may be written into the buffer
        ("pending", ctypes.c_int32),        # some input was set in C and not yet taken
        ("kind", ctypes.POINTER(ctypes.c_ubyte)),     # [size] role | type << 3
        ("dirty", ctypes.POINTER(ctypes.c_ubyte)),    # [size] 1: input set in C, not yet taken
        ("real", ctypes.POINTER(ctypes.c_double)),    # [size] values of Real variables
        ("integer", ctypes.POINTER(ctypes.c_int32)),  # [size] values of Integer and Boolean ones
        ("source", ctypes.POINTER(ctypes.c_int32)),   # [size] affine: value reference of the input
        ("base", ctypes.POINTER(ctypes.c_double)),    # [size] affine: base + gain * (input - reference)
        ("gain", ctypes.POINTER(ctypes.c_double)),
        ("reference", ctypes.POINTER(ctypes.c_double)),
        ("owner", ctypes.c_void_p),         # the front end's instance: fmu_course_log's first argument
        # Python step(t, h) -> FMI status, or NULL: set by Python with one reference for C
        ("step", ctypes.c_void_p),
        ("linear", Linear),
        ("signal", Signal),
        # set by the FMI 3 interface (earlyReturnAllowed): the step may stop at an event it locates
        ("return_early", ctypes.c_int32),
        # set by Python after each such step: 1 if it located an event (where it ended, or at its start)
        ("located", ctypes.c_int32),
    ]


#: The shared structs, each after the structs it contains (the C header's order).
STRUCTS: tuple[type[ctypes.Structure], ...] = (Form, Linear, Signal, Shared)

#: The constants both sides use, by their C name.
CONSTANTS: dict[str, int] = {
    "ROLE_PYTHON": ROLE_PYTHON, "ROLE_OUTPUT": ROLE_OUTPUT, "ROLE_INPUT": ROLE_INPUT,
    "ROLE_FEEDTHROUGH": ROLE_FEEDTHROUGH, "ROLE_AFFINE": ROLE_AFFINE, "ROLE_PARAMETER": ROLE_PARAMETER,
    "TYPE_REAL": TYPE_REAL, "TYPE_INTEGER": TYPE_INTEGER, "TYPE_BOOLEAN": TYPE_BOOLEAN,
    "INTO_REAL": INTO_REAL, "INTO_REFERENCE": INTO_REFERENCE,
    **SHAPE_CODES,
    "LINEAR_STATES": LINEAR_STATES, "LINEAR_FORMS": LINEAR_FORMS, "LINEAR_SLOTS": LINEAR_SLOTS,
    "SIGNAL_BREAKPOINTS": SIGNAL_BREAKPOINTS,
}


# -- the check -----------------------------------------------------------------------------


class LayoutEntry(ctypes.Structure):
    """One row of the front end's ``fmu_course_layout()`` table (the last has no name)."""

    _fields_ = [("name", ctypes.c_char_p), ("value", ctypes.c_int64)]


#: ``const LayoutEntry *fmu_course_layout(void)`` of the front end.
LAYOUT_FUNCTION = ctypes.CFUNCTYPE(ctypes.POINTER(LayoutEntry))


def expected_layout(structs: tuple[type[ctypes.Structure], ...] = STRUCTS,
                    constants: dict[str, int] | None = None) -> dict[str, int]:
    """The layout as ctypes makes it: ``"sizeof S"``, ``"offsetof S.f"``, ``"sizeof S.f"``
    of every struct S and field f [bytes], and every constant by name.

    This is the table the front end exports, entry for entry (the C header is generated
    from the same structs and constants).
    """
    table: dict[str, int] = {}
    for struct in structs:
        name = struct.__name__
        table[f"sizeof {name}"] = ctypes.sizeof(struct)
        for field, _ in struct._fields_:
            descriptor = getattr(struct, field)
            table[f"offsetof {name}.{field}"] = descriptor.offset
            table[f"sizeof {name}.{field}"] = descriptor.size
    table.update(CONSTANTS if constants is None else constants)
    return table


@functools.cache
def runtime_layout() -> dict[str, int]:
    """:func:`expected_layout` of this runtime's structs and constants (made once)."""
    return expected_layout()


def read_table(address: int) -> dict[str, int]:
    """The front end's layout table, from the address of its ``fmu_course_layout``."""
    rows = LAYOUT_FUNCTION(address)()
    table: dict[str, int] = {}
    if not rows:
        return table
    for k in range(10_000):  # a table without its end row stops here
        row = rows[k]
        if row.name is None:
            break
        table[row.name.decode()] = row.value
    return table


def mismatches(front_end: dict[str, int], expected: dict[str, int] | None = None) -> list[str]:
    """What differs between the front end's layout table and ctypes' (empty: they agree).

    Each item names the entry and both values, e.g.
    ``"offsetof Shared.linear: 88 in the front end, 96 in the runtime"``.
    """
    expected = runtime_layout() if expected is None else expected
    problems = [f"{name}: {front_end[name]} in the front end, {value} in the runtime"
                for name, value in expected.items() if name in front_end and front_end[name] != value]
    problems += [f"{name}: missing in the front end" for name in expected if name not in front_end]
    problems += [f"{name}: unknown to the runtime" for name in front_end if name not in expected]
    return problems


class LayoutMismatch(Exception):
    """The front end was compiled with other shared structs than the runtime's; the message
    names the first differences and the fix."""


def check(front_end: dict[str, int], expected: dict[str, int] | None = None) -> None:
    """Raise :class:`LayoutMismatch` unless the front end's table matches ctypes' layout."""
    problems = mismatches(front_end, expected) if front_end else ["it exports no table (fmu_course_layout)"]
    if problems:
        shown = "; ".join(problems[:3]) + (f"; and {len(problems) - 3} more" if len(problems) > 3 else "")
        raise LayoutMismatch(f"the FMU's front end and its runtime disagree on the shared structs "
                             f"({shown}): every call goes through pythonfmu; rebuild the FMU "
                             "(python build_fmus.py --force)")
