"""References ``"instance.variable"``: splitting them, and finding what they name.

Every place that takes a reference from a user (``System.set``, a connection, a
recorded variable, a swept parameter, a metric, an input file's column, a
``--set`` option) refuses an unknown name with the same message, naming the
known instances or the variables the place accepts::

    no instance 'car'; instances are road_profile, quarter_car
    quarter_car.fmu has no variable 'nope'; its parameters are m_A, m_R, ...
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

from .errors import OrchestrateError

if TYPE_CHECKING:
    from .fmu import FMUFile
    from .variables import VariableInfo


class UnknownReferenceError(OrchestrateError, KeyError):
    """A reference names no instance, or no variable of its instance; the message lists the known ones.

    A KeyError (a failed lookup), written as its message without the quotes of a KeyError.
    """

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


#: Separator of the parts of a nested instance name (``chassis/wheel``: the component ``wheel``
#: of the subsystem ``chassis``); ``.`` separates an instance from its variable.
SEPARATOR = "/"


def element_name_problem(name: object) -> str | None:
    """What makes ``name`` unusable as the name of one component or subsystem (None if nothing).

    A name is a non-empty text without ``.`` (which separates an instance from its
    variable), without :data:`SEPARATOR` (which joins nested names) and without
    control characters (line breaks, tabs: they break the columns of a CSV file).
    """
    if not isinstance(name, str):
        return f"a name is text, not {type(name).__name__} {name!r}"
    if not name.strip():
        return "the name is empty: give it a name of letters, digits or '_'"
    for char, why in ((".", "which separates an instance from its variable (instance.variable)"),
                      (SEPARATOR, "which joins the names of nested subsystems")):
        if char in name:
            return f"the name {name!r} contains '{char}', {why}: choose a name without it"
    if any(not char.isprintable() for char in name):
        return f"the name {name!r} contains a control character: choose a name without it"
    return None


def instance_name_problem(name: object) -> str | None:
    """What makes ``name`` unusable as an instance name (None if nothing).

    An instance name is one element name, or several joined by :data:`SEPARATOR`
    (``chassis/wheel``, as an SSP import flattens nested systems); each is
    checked by :func:`element_name_problem`.
    """
    if not isinstance(name, str):
        return element_name_problem(name)
    for part in name.split(SEPARATOR) if name.strip() else [name]:
        problem = element_name_problem(part)
        if problem is not None:
            if not part.strip() and name.strip():
                return (f"the name {name!r} has an empty part between '{SEPARATOR}' (which "
                        "joins the names of nested subsystems): choose a name without it")
            return problem.replace(f"the name {part!r}", f"the name {name!r}")
    return None


def split_reference(reference: str) -> tuple[str, str]:
    """``(instance, variable)`` of ``"instance.variable"``.

    The variable is everything after the first dot (it may hold dots itself,
    ``body.x``); it is empty when ``reference`` has no dot.
    """
    instance, _, variable = reference.partition(".")
    return instance, variable


def is_reference(text: str) -> bool:
    """True if ``text`` is written ``instance.variable`` (both parts non-empty)."""
    instance, variable = split_reference(text)
    return bool(instance and variable)


def _listing(names: Iterable[str]) -> str:
    return ", ".join(names) or "none"


def unknown_instance(instance: str, instances: Iterable[str]) -> str:
    """The message for ``instance`` missing from ``instances``."""
    return f"no instance {instance!r}; instances are {_listing(instances)}"


def unknown_variable(fmu: "FMUFile", name: str, wanted: str, candidates: Iterable[str] | None = None,
                     instance: str | None = None) -> str:
    """The message for variable ``name`` missing from ``fmu``.

    Parameters
    ----------
    fmu : FMUFile
        The FMU searched.
    name : str
        The variable asked for.
    wanted : str
        What the place takes, singular: ``parameter``, ``input``, ``output``.
    candidates : iterable of str, optional
        The names listed (default: the FMU's variables of causality ``wanted``).
    instance : str, optional
        The instance, named after the file when given.
    """
    names = fmu.names(wanted) if candidates is None else candidates
    of = f" (instance {instance})" if instance else ""
    return f"{fmu.path.name}{of} has no variable {name!r}; its {wanted}s are {_listing(names)}"


def find_instance(instance: str, instances: Iterable[str]) -> str:
    """``instance`` if it is one of ``instances``.

    Raises
    ------
    UnknownReferenceError
        Listing the instances.
    """
    known = list(instances)
    if instance not in known:
        raise UnknownReferenceError(unknown_instance(instance, known))
    return instance


def find_variable(fmu: "FMUFile", name: str, wanted: str, candidates: Iterable[str] | None = None,
                  instance: str | None = None) -> "VariableInfo":
    """The variable ``name`` of ``fmu``.

    Raises
    ------
    UnknownReferenceError
        Listing the variables the place takes (see :func:`unknown_variable`).
    """
    try:
        return fmu.variables[name]
    except KeyError:
        raise UnknownReferenceError(unknown_variable(fmu, name, wanted, candidates, instance)) from None


def lookup(reference: str, fmus: Mapping[str, "FMUFile"], wanted: str) -> tuple[str, str, "VariableInfo"]:
    """``(instance, variable, info)`` of ``"instance.variable"`` among the opened ``fmus``.

    Parameters
    ----------
    reference : str
        ``"instance.variable"``.
    fmus : mapping
        The opened FMUs by instance.
    wanted : str
        What the place takes (``output``, ``parameter``): the variables listed when
        the name is unknown.

    Raises
    ------
    UnknownReferenceError
        The instance or the variable does not exist.
    """
    instance, name = split_reference(reference)
    find_instance(instance, fmus)
    return instance, name, find_variable(fmus[instance], name, wanted)
