"""What the master knows of an FMU's variables: one :class:`VariableInfo` each, FMI 3 arrays
with one more per element.

An FMI 3 array (a variable with ``<Dimension>`` elements) is also seen as one scalar
variable per element, referenced as ``x[2,1]`` (indices from 1, row-major), so that
connections, recording and start values treat elements as they treat scalars.
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass


@dataclass(frozen=True)
class VariableInfo:
    """What a master needs to know of one FMU variable.

    ``dependencies`` lists the inputs an output depends on directly, or is None
    when the FMU does not say (then it may depend on every input).
    """

    name: str
    value_reference: int
    type: str
    causality: str
    variability: str
    unit: str | None
    start: object
    description: str
    dependencies: tuple[str, ...] | None = None
    #: FMI version of its FMU: 2 or 3.
    fmi_version: int = 2
    #: Its array shape (FMI 3 ``<Dimension>``, from a fixed size or a structural parameter's
    #: start value); ``()`` for a scalar.
    shape: tuple[int, ...] = ()
    #: For one element of an array (``x[2,1]``): the array's name and the element's
    #: index in its values (row-major, from 0); None for a variable of its own.
    array: str | None = None
    element: int | None = None
    #: Of an Enumeration: its declared type's name and the values of its items (None: not
    #: an Enumeration, or one whose type states no items).
    enumeration: tuple[str, tuple[int, ...]] | None = None


def enumeration_items(variable) -> tuple[str, tuple[int, ...]] | None:
    """(declared type name, item values) of an fmpy model variable of an Enumeration type, else None."""
    declared = getattr(variable, "declaredType", None)
    items = getattr(declared, "items", None) if variable.type == "Enumeration" else None
    if not items:
        return None
    return declared.name, tuple(int(item.value) for item in items)


def array_shape(variable, starts: dict[int, object]) -> tuple[int, ...]:
    """The array shape of an fmpy model variable: each Dimension's ``start``, or the start value
    of the structural parameter it names (``()`` for a scalar)."""
    shape = []
    for dimension in getattr(variable, "dimensions", None) or []:
        size = dimension.start if dimension.start is not None else starts.get(dimension.valueReference)
        try:
            shape.append(int(size))
        except (TypeError, ValueError):
            shape.append(0)  # unknown: refused where the variable is used
    return tuple(shape)


def element_names(name: str, shape: tuple[int, ...]) -> list[str]:
    """The references of the elements of array ``name`` of ``shape``, row-major: ``x[1,1]``, ``x[1,2]``, ..."""
    return [f"{name}[{','.join(str(i + 1) for i in index)}]" for index in itertools.product(*map(range, shape))]


def with_elements(variables: dict[str, VariableInfo]) -> dict[str, VariableInfo]:
    """``variables`` with, after each array, one variable per element (``x[2,1]``, see
    :func:`element_names`); every dependency on an array also names its elements.

    An element is a scalar of the array's type, causality and unit; its start value is
    the array's start value at its place (FMI 3 writes them separated by spaces).
    """
    arrays = {name: info for name, info in variables.items() if info.shape and all(info.shape)}
    if not arrays:
        return variables
    expanded = {name: element_names(name, info.shape) for name, info in arrays.items()}

    def dependencies(info: VariableInfo) -> tuple[str, ...] | None:
        if info.dependencies is None:
            return None
        return tuple(d for name in info.dependencies for d in (name, *expanded.get(name, ())))

    result: dict[str, VariableInfo] = {}
    for name, info in variables.items():
        info = dataclasses.replace(info, dependencies=dependencies(info))
        result[name] = info
        if name in expanded:
            starts = str(info.start).split() if info.start is not None else []
            for k, element in enumerate(expanded[name]):
                result[element] = dataclasses.replace(
                    info, name=element, shape=(), array=name, element=k,
                    start=starts[k] if k < len(starts) else (starts[0] if len(starts) == 1 else None))
    return result
