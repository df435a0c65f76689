"""Named parameter sets that an FMU ships as SSP 1.0 parameter value files.

A set called ``<set>`` is the file ``resources/<set>.ssv`` inside the FMU: one
``ssv:ParameterSet`` (SSP 1.0 SystemStructureParameterValues) whose parameters are
start values of the FMU's variables, in the units of its model description.  The
project's units are built that way (``fmus/build.py``), and any other FMU that
carries such files has named sets too; SSP tools read the same files.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from .errors import FMULoadError

if TYPE_CHECKING:
    from .fmu import FMUFile

#: Folder of the FMU archive that holds the parameter value files.
FOLDER = "resources/"
#: File name ending of a parameter value file.
SUFFIX = ".ssv"


def member_name(set_name: str) -> str:
    """Archive member of the parameter set ``set_name`` (``resources/<set>.ssv``)."""
    return f"{FOLDER}{set_name}{SUFFIX}"


def set_names(members: Iterable[str]) -> tuple[str, ...]:
    """Names of the parameter sets among an FMU archive's member names, sorted.

    Only files directly in ``resources/`` count (an FMU's own resources may hold
    other ``.ssv`` files in sub-folders).
    """
    names = (m[len(FOLDER):-len(SUFFIX)] for m in members
             if m.startswith(FOLDER) and m.endswith(SUFFIX) and "/" not in m[len(FOLDER):])
    return tuple(sorted(n for n in names if n))


def read_set(fmu: "FMUFile", set_name: str) -> dict[str, object]:
    """The values of one parameter set file of ``fmu``, each of its variable's FMI type.

    The file is read with :func:`fmpy.ssp.ssd.read_ssv`, which checks it against the
    SSP 1.0 schema.

    Returns
    -------
    dict
        Variable name -> value (float for Real, int for Integer and Enumeration,
        bool for Boolean, str for String), in the file's order.

    Raises
    ------
    FMULoadError
        If the file is not valid SSP 1.0 parameter values, names a variable the FMU
        does not have, or holds a value its variable's type cannot take.
    """
    from fmpy.ssp.ssd import read_ssv

    from .values import to_fmi

    member = member_name(set_name)
    where = f"{fmu.path.name}: {member}"
    try:
        parameter_set = read_ssv(str(fmu.path), resource=member)
    except Exception as error:  # lxml's parse error, or fmpy's schema report (a bare Exception)
        first = (str(error).strip().splitlines() or ["unreadable"])[-1].strip()
        raise FMULoadError(f"{where} is not a valid SSP 1.0 parameter value file ({first}): "
                           "fix it or remove it from the FMU") from None
    values: dict[str, object] = {}
    for parameter in parameter_set.parameters:
        info = fmu.variables.get(parameter.name)
        if info is None:
            raise FMULoadError(f"{where} sets {parameter.name!r}, which the FMU does not have: "
                               "remove it from the file, or use the FMU it was written for")
        if parameter.name in values:
            raise FMULoadError(f"{where} sets {parameter.name!r} twice: keep one of its values")
        if parameter.type == "Binary":
            raise FMULoadError(f"{where}: {parameter.name!r} has a binary value, which an FMI 2.0 "
                               f"variable cannot take: give it as ssv:{info.type}")
        try:
            values[parameter.name] = to_fmi(info.type, parameter.value)
        except ValueError as error:
            raise FMULoadError(f"{where}: {parameter.name} ({info.type}) {error}") from None
    return values


def unknown_set(fmu: "FMUFile", set_name: str) -> KeyError:
    """The error for a set ``fmu`` does not ship: it names the sets it has, or says it has none."""
    if fmu.parameter_sets:
        return KeyError(f"{fmu.path.name} (model {fmu.model_name!r}) has no parameter set "
                        f"{set_name!r}: choose one of its sets: {', '.join(fmu.parameter_sets)}")
    return KeyError(f"parameter set {set_name!r}: {fmu.path.name} (model {fmu.model_name!r}) "
                    f"ships no named parameter sets (no {FOLDER}<set>{SUFFIX} files): give the "
                    f"values instead, or add {member_name(set_name)} (SSP 1.0 parameter values) "
                    "to the FMU")


def resolve_parameters(fmu: "FMUFile", set_name: str | None,
                       overrides: dict[str, object]) -> dict[str, object]:
    """Start values for an instance: its named set (if any), then the explicit values.

    Raises
    ------
    KeyError
        If ``fmu`` has no set ``set_name`` (see :func:`unknown_set`).
    FMULoadError
        If the set's file is broken (see :func:`read_set`).
    """
    values = fmu.parameter_set(set_name) if set_name else {}
    values.update(overrides)
    return values
