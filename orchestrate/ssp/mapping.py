"""Parameter mappings (``ssm:ParameterMapping``, SSP 1.0 and 2.0): ``.ssm`` files and
inline mappings of an ``ssd:ParameterBinding``.

A mapping entry renames a parameter of the parameter set (``source``) to a parameter of
the element the binding belongs to (``target``), optionally through a transformation
(:mod:`orchestrate.ssp.transformations`) and without unit conversion
(``suppressUnitConversion``).  One source may feed several targets.  Parameters that no
entry names are applied under their own name, as without a mapping.  The binding's
``prefix`` is prepended to the parameter set's names before they are matched against
the entries' sources (an entry written with the bare name matches too).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING
from xml.etree.ElementTree import Element

from .archive import check_reference_kind
from .errors import SSPError
from .transformations import read_transformation
from .versions import check_version
from .xmlutil import boolean, child, children, parse_xml, pretty, q

if TYPE_CHECKING:
    from .bindings import BoundValue


@dataclass(frozen=True)
class MappingEntry:
    """One ``ssm:MappingEntry``: ``source`` (in the parameter set) -> ``target`` (in the element)."""

    source: str
    target: str
    transformation: Callable[[object], object] | None
    suppress_unit_conversion: bool

    def describe(self, label: str) -> str:
        """``mapping entry 'a' -> 'b' of m.ssm`` (for messages)."""
        return f"mapping entry {self.source!r} -> {self.target!r} of {label}"


@dataclass(frozen=True)
class ParameterMapping:
    """The entries of one ssm:ParameterMapping and the file (or element) it was read from."""

    label: str
    entries: tuple[MappingEntry, ...]
    #: Entries with an empty ``source`` (templates some tools write): they map nothing.
    empty_sources: int = 0

    def apply(self, values: list["BoundValue"], prefix: str) -> tuple[list["BoundValue"], list[MappingEntry]]:
        """(the values as they apply to the element, the entries that matched no value).

        Each value is named ``prefix + name``; the entries whose source is that name (or
        the bare name) give one value each under their target, with their transformation
        and, if they suppress it, no unit; a value no entry names keeps its name.
        """
        result, used = [], set()  # ids of the entries that matched
        for value in values:
            prefixed = prefix + value.name
            entries = [e for e in self.entries if e.source == prefixed] or \
                [e for e in self.entries if e.source == value.name]
            if not entries:
                result.append(value.renamed(prefixed))
            for entry in entries:
                used.add(id(entry))
                mapped = value.renamed(entry.target).then(entry.transformation, entry.describe(self.label))
                result.append(replace(mapped, unit=None) if entry.suppress_unit_conversion else mapped)
        return result, [entry for entry in self.entries if id(entry) not in used]


def read_mapping(element: Element, resolve: Callable, label: Callable, where: str) -> ParameterMapping:
    """The mapping of an ``ssd:ParameterMapping``: its ``.ssm`` file or its inline ssm:ParameterMapping.

    Parameters
    ----------
    element : Element
        The ``ssd:ParameterMapping`` of a binding.
    resolve, label : callable
        ``resolve(source, where) -> Path`` and ``label(path) -> str`` of the package.
    where : str
        The binding, for messages.

    Raises
    ------
    UnsupportedSSPError
        Another mapping type than ``application/x-ssp-parameter-mapping``, or
        ``sourceBase='component'``.
    SSPError
        No mapping, a malformed file, an entry without source or target.
    """
    check_reference_kind(element, "application/x-ssp-parameter-mapping", where)
    source = element.get("source")
    if source:
        file = resolve(source, where)
        file_label = label(file)
        document = parse_xml(file.read_bytes(), file_label)
    else:
        document = child(element, "ssm", "ParameterMapping")
        file_label = f"the inline mapping of {where.rpartition(': ')[2]}"
        if document is None:
            raise SSPError(f"{where}: ssd:ParameterMapping has neither a source nor an inline "
                           "ssm:ParameterMapping")
    if document.tag != q("ssm", "ParameterMapping"):
        raise SSPError(f"{file_label}: the root element is {pretty(document.tag)}, not ssm:ParameterMapping")
    check_version(document, file_label)
    entries, empty = [], 0
    for entry in children(document, "ssm", "MappingEntry"):
        entry_source, target = entry.get("source"), entry.get("target")
        if entry_source == "" and target:
            empty += 1
            continue
        if not entry_source or not target:
            raise SSPError(f"{file_label}: an ssm:MappingEntry needs a source and a target "
                           f"(source={entry_source!r}, target={target!r})")
        entry_where = f"{file_label}: mapping entry {entry_source!r} -> {target!r}"
        entries.append(MappingEntry(entry_source, target, read_transformation(entry, entry_where),
                                    boolean(entry.get("suppressUnitConversion"))))
    return ParameterMapping(file_label, tuple(entries), empty)
