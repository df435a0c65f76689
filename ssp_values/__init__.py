"""SSP parameter value files (``.ssv``, SSP 1.0 and 2.0), written with the Python standard library.

The one writer of the project's SSP parameter values: the unit build
(:mod:`fmus.build`, each FMU's ``resources/<set>.ssv``) and orchestrate's SSP
export (:mod:`orchestrate.ssp.exporter`, each instance's start values) both use
it, and neither imports the other.  It needs nothing but :mod:`xml.etree`, so the
units build without orchestrate and its ``ssp`` extra.

>>> parameter_values_file("report", [("m_A", "Real", 250.0, None)])  # doctest: +ELLIPSIS
b'<?xml version="1.0" encoding="UTF-8"?>\\n<ssv:ParameterSet xmlns:ssv=...

Reals are written with ``repr`` (they read back bit-identical), Booleans as
``true``/``false``, Integers and Enumerations as whole numbers.  Checking that a
value fits its variable is the caller's part (orchestrate's
:func:`orchestrate.values.to_fmi`, a unit's declared ranges).
"""

from __future__ import annotations

from collections.abc import Iterable
from xml.etree.ElementTree import Element, SubElement, register_namespace, tostring

SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
SSM = "http://ssp-standard.org/SSP1/SystemStructureParameterMapping"
SSB = "http://ssp-standard.org/SSP1/SystemStructureSignalDictionary"
#: The SSP 1.0 namespaces by the prefix the standard writes them with.
NAMESPACES = {"ssd": SSD, "ssc": SSC, "ssv": SSV, "ssm": SSM, "ssb": SSB}
#: SSV value types holding floats and integers (SSP 1.0's Real and Integer, SSP 2.0's FMI 3 types).
FLOAT_TYPES = ("Real", "Float64", "Float32")
INTEGER_TYPES = ("Integer", "Enumeration", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32",
                 "Int64", "UInt64")
#: The XML declaration every file starts with.
DECLARATION = b'<?xml version="1.0" encoding="UTF-8"?>\n'

for _prefix, _uri in NAMESPACES.items():
    register_namespace(_prefix, _uri)


def value_text(type_name: str, value: bool | int | float | str) -> str:
    """``value`` of FMI type ``type_name`` as the text of its SSV ``value`` attribute.

    Parameters
    ----------
    type_name : str
        ``Real``, ``Integer``, ``Enumeration``, ``Boolean`` or ``String``, or an FMI 3 number
        type of SSP 2.0 (``Float32``, ``Float64``, ``Int8`` .. ``UInt64``).
    value : bool, int, float or str
        A value the type holds (a Real may be given as an int: ``300`` is ``300.0``).

    Raises
    ------
    ValueError
        ``type_name`` is not a scalar type of SSV.
    """
    if type_name in FLOAT_TYPES:
        return repr(float(value))
    if type_name in INTEGER_TYPES:
        return str(int(value))
    if type_name == "Boolean":
        return "true" if value else "false"
    if type_name == "String":
        return str(value)
    raise ValueError(f"FMI type {type_name!r} has no SSV value: use Real, Integer, Enumeration, "
                     "Boolean or String")


def parameter_set_element(name: str,
                          parameters: Iterable[tuple[str, str, bool | int | float | str, str | None]],
                          version: str = "1.0") -> Element:
    """An ``ssv:ParameterSet`` (SystemStructureParameterValues of SSP ``version``).

    Parameters
    ----------
    name : str
        The set's ``name`` attribute.
    parameters : iterable of (str, str, object, str or None)
        Variable name, type (``Real``, ``Integer``, ``Enumeration``, ``Boolean``,
        ``String``; for SSP 2.0 also ``Float32``, ``Float64``, ``Int8`` .. ``UInt64``),
        value (see :func:`value_text`) and unit (written for floats only; None for the
        unit of the variable itself).
    version : {"1.0", "2.0"}
        The file's SSP version.
    """
    root = Element(f"{{{SSV}}}ParameterSet", version=version, name=name)
    elements = SubElement(root, f"{{{SSV}}}Parameters")
    for variable, type_name, value, unit in parameters:
        parameter = SubElement(elements, f"{{{SSV}}}Parameter", name=variable)
        ssv_type = "Integer" if type_name == "Enumeration" else type_name  # an item's value
        element = SubElement(parameter, f"{{{SSV}}}{ssv_type}", value=value_text(type_name, value))
        if unit and type_name in FLOAT_TYPES:
            element.set("unit", unit)
    return root


def parameter_values_file(name: str,
                          parameters: Iterable[tuple[str, str, bool | int | float | str, str | None]]
                          ) -> bytes:
    """The bytes of an ``.ssv`` file holding one :func:`parameter_set_element`."""
    return xml_bytes(parameter_set_element(name, parameters))


def xml_bytes(element: Element) -> bytes:
    """``element`` as the bytes of an SSP file: declaration, two-space indentation, UTF-8.

    The element's whitespace (``text`` and ``tail`` of elements with children) is
    replaced by the indentation.
    """
    _indent(element)
    return DECLARATION + tostring(element, encoding="utf-8") + b"\n"


def _indent(element: Element, level: int = 0) -> None:
    pad = "\n" + "  " * (level + 1)
    if len(element):
        element.text = pad
        for item in element:
            _indent(item, level + 1)
            item.tail = pad
        element[-1].tail = "\n" + "  " * level
