"""Reading ``ssd:ParameterBindings``: the values of ssv:ParameterSets (SSP 1.0 and 2.0), in
files or inline, named as they apply to their element (``prefix``, then the binding's
parameter mapping).

A value read is a :class:`BoundValue`: its name in the element it is bound to, the value
(a tuple for an SSP 2.0 array), its unit, its SSV type and where it came from, so that
every later refusal can say which SSV entry, which mapping entry and which connector it
concerns.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from xml.etree.ElementTree import Element

from ..values import to_fmi
from .archive import check_reference_kind
from .errors import SSPError, UnsupportedSSPError
from .mapping import ParameterMapping, read_mapping
from .versions import check_version
from .units import Unit, read_ssc_units
from .xmlutil import child, children, parse_xml, pretty, q

#: The ssv:Parameter value elements of SSP 1.0 and 2.0.
SSV_TYPES = ("Real", "Float64", "Float32", "Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32",
             "UInt32", "Int64", "UInt64", "Boolean", "String", "Enumeration", "Binary")
#: Types whose SSP 2.0 array values are ``<ssv:Value>`` children instead of a list attribute.
_LISTED_IN_CHILDREN = ("String", "Enumeration", "Binary")


@dataclass(frozen=True)
class BoundValue:
    """One value a parameter binding sets.

    Attributes
    ----------
    name : str
        The name it applies to in its element (after ``prefix`` and mapping), hierarchical
        (``wheel.m_R``) when bound to a system.
    value : object
        The value as read (an Enumeration as its item's name); a tuple for an array.
    unit : str or None
        Its unit (None: the target's own unit, no conversion).
    type_name : str
        Its SSV element (``Real``, ``Float32``, ``Int8``, ``Enumeration``, ...).
    origin : str
        Where it was read, for messages: ``SSV entry 'm' of resources/car.ssv``.
    transform : callable or None
        Applied after the unit conversion (a mapping entry's transformation, a connection's
        ``ssc:LinearTransformation`` on the way into a parameter); raises ValueError
        with the reason when the value does not map.
    via : str
        The mapping entries or connections it went through, for messages ('' if none).
    """

    name: str
    value: object
    unit: str | None
    type_name: str
    origin: str
    transform: Callable[[object], object] | None = None
    via: str = ""

    def renamed(self, name: str) -> "BoundValue":
        """The same value applied under another name (a system connector's inner end)."""
        return replace(self, name=name)

    def then(self, transform: Callable[[object], object] | None, via: str) -> "BoundValue":
        """The value with ``transform`` applied after its own transformation (None: none)."""
        if transform is None:
            return replace(self, via=_joined(self.via, via))
        first = self.transform
        composed = transform if first is None else (lambda value: transform(first(value)))
        return replace(self, transform=composed, via=_joined(self.via, via))

    def describe(self) -> str:
        """``SSV entry 'x' of f.ssv, mapped by entry 'x' -> 'y' of m.ssm`` (for messages)."""
        return self.origin + (f", {self.via}" if self.via else "")


def _joined(first: str, second: str) -> str:
    return ", ".join(part for part in (first, second) if part)


class BindingReader:
    """Reads the ``ssd:ParameterBindings`` of the elements of one SSP package.

    Parameters
    ----------
    resolve : callable
        ``resolve(source, where) -> Path``: the file a ``source`` attribute names.
    label : callable
        ``label(path) -> str``: how messages name a file of the package (its member name).
    where : str
        Name of the SSD, the start of every message.
    ignore : callable
        ``ignore(message)``: report something ignored (a warning, or a refusal if strict).
    """

    def __init__(self, resolve: Callable, label: Callable, where: str, ignore: Callable) -> None:
        self.resolve, self.label, self.where, self.ignore = resolve, label, where, ignore
        #: Units of the parameter sets, by name (the first definition read wins).
        self.units: dict[str, Unit] = {}
        #: Names of the ssv:ParameterSets read, in order.
        self.parameter_set_names: list[str] = []

    def read_bindings(self, element: Element, owner: str) -> list[list[BoundValue]]:
        """The values of each binding of ``element``, in document order, named as they apply."""
        bindings = child(element, "ssd", "ParameterBindings")
        result = []
        for binding in children(bindings, "ssd", "ParameterBinding") if bindings is not None else []:
            where = f"{self.where}: {owner} ssd:ParameterBinding"
            check_reference_kind(binding, "application/x-ssp-parameter-set", where)
            values = self._parameter_set_values(binding, where)
            prefix = binding.get("prefix", "")
            mapping_element = child(binding, "ssd", "ParameterMapping")
            if mapping_element is not None:
                mapping = read_mapping(mapping_element, self.resolve, self.label, where)
                result.append(self._mapped(values, prefix, mapping))
            else:
                result.append([value.renamed(prefix + value.name) for value in values])
        return result

    def _mapped(self, values: list[BoundValue], prefix: str, mapping: ParameterMapping) -> list[BoundValue]:
        """``values`` named and transformed by ``mapping``; mapping entries that match nothing warn."""
        mapped, unmatched = mapping.apply(values, prefix)
        if mapping.empty_sources:
            self.ignore(f"{mapping.label}: {mapping.empty_sources} mapping entries have an empty source "
                        "and map nothing; they were ignored")
        for entry in unmatched:
            self.ignore(f"{entry.describe(mapping.label)}: the parameter set has no parameter "
                        f"{entry.source!r}; the entry was ignored")
        return mapped

    def _parameter_set_values(self, binding: Element, where: str) -> list[BoundValue]:
        """The values of the ssv:ParameterSet a binding names (file) or holds (inline)."""
        source = binding.get("source")
        inline = child(binding, "ssd", "ParameterValues")
        if source:
            file = self.resolve(source, where)
            label = self.label(file)
            return self.read_parameter_set(parse_xml(file.read_bytes(), label), label)
        if inline is not None:
            parameter_set = child(inline, "ssv", "ParameterSet")
            if parameter_set is None:
                raise SSPError(f"{where}: ssd:ParameterValues holds no ssv:ParameterSet")
            return self.read_parameter_set(parameter_set, f"{where} (inline)")
        raise SSPError(f"{where}: has neither a source nor inline ssd:ParameterValues")

    def read_parameter_set(self, element: Element, where: str) -> list[BoundValue]:
        """The values of an ssv:ParameterSet (SSP 1.0 or 2.0)."""
        if element.tag != q("ssv", "ParameterSet"):
            raise SSPError(f"{where}: the root element is {pretty(element.tag)}, not ssv:ParameterSet")
        check_version(element, where)
        self.parameter_set_names.append(element.get("name", ""))
        self.units = {**read_ssc_units(child(element, "ssv", "Units"), where), **self.units}
        parameters = child(element, "ssv", "Parameters")
        return [self._parameter(parameter, where)
                for parameter in (children(parameters, "ssv", "Parameter") if parameters is not None else [])]

    def _parameter(self, parameter: Element, where: str) -> BoundValue:
        name = parameter.get("name", "")
        origin = f"SSV entry {name!r} of {where}"
        for type_name in SSV_TYPES:
            typed = child(parameter, "ssv", type_name)
            if typed is not None:
                break
        else:
            raise SSPError(f"{self.where}: {origin}: has no value element (ssv:Real, ssv:Float64, ...)")
        if type_name == "Binary":
            raise UnsupportedSSPError(f"{self.where}: {origin}: binary values (ssv:Binary) are not "
                                      "supported by orchestrate")
        texts = _value_texts(typed, type_name)
        if not texts:
            raise SSPError(f"{self.where}: {origin}: {pretty(typed.tag)} has no value")
        try:  # an Enumeration is written as the name of its item
            values = tuple(text if type_name == "Enumeration" else to_fmi(type_name, text) for text in texts)
        except ValueError as error:
            raise SSPError(f"{self.where}: {origin}: {' '.join(texts)!r} is not a valid "
                           f"{type_name}: {error}") from None
        value = values[0] if len(values) == 1 else values
        return BoundValue(name, value, typed.get("unit"), type_name, origin)


def _value_texts(typed: Element, type_name: str) -> list[str]:
    """The texts of one value, or of each element of an SSP 2.0 array value."""
    listed = [item.get("value", "") for item in children(typed, "ssv", "Value")]
    text = typed.get("value")
    if type_name in _LISTED_IN_CHILDREN:
        return listed or ([text] if text is not None else [])
    return text.split() if text is not None else []
