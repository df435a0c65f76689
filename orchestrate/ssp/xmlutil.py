"""Safe XML parsing of SSP files and the SSP 1.0 namespaces.

Every file is parsed with defusedxml and DTDs are refused outright: SSP files
need no DTD, and refusing one rules out entity expansion ("billion laughs") and
external entities.  Files whose prefixes ``ssd:``/``ssc:``/``ssv:`` are used
without a namespace declaration (some tools write such ``.ssv`` files) are
repaired with a warning.
"""

from __future__ import annotations

import re
import warnings
from xml.etree.ElementTree import Element, ParseError

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from ssp_values import NAMESPACES as SSP_NAMESPACES

from .errors import SSPError, SSPWarning

OSP = "http://opensimulationplatform.com/SSP/OSPAnnotations"
#: Namespace of orchestrate's own annotation (step size, algorithm, output interval).
ORC = "https://github.com/fmu-course/orchestrate/SSP"
#: The SSP 1.0 namespaces and the annotations' ones, by prefix.
NAMESPACES = {**SSP_NAMESPACES, "osp": OSP, "orc": ORC}
PREFIXES = {uri: prefix for prefix, uri in NAMESPACES.items()}


def q(prefix: str, name: str) -> str:
    """Clark name ``{uri}name`` of ``prefix:name``."""
    return f"{{{NAMESPACES[prefix]}}}{name}"


def pretty(tag: str) -> str:
    """``ssd:Component`` for ``{uri}Component`` (the way the file spells it)."""
    if tag.startswith("{"):
        uri, _, name = tag[1:].partition("}")
        return f"{PREFIXES.get(uri, uri)}:{name}"
    return tag


def parse_xml(data: bytes, where: str) -> Element:
    """Parse ``data`` (the file ``where``) safely; raise SSPError with the reason.

    Raises
    ------
    SSPError
        Malformed XML (with line and column), or a DTD / entity declaration.
    """
    try:
        return SafeET.fromstring(data, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except DefusedXmlException as error:
        raise SSPError(f"{where}: refused: the file declares a DTD or entities ({error}); SSP "
                       "files need none, and entity expansion is not allowed") from None
    except ParseError as error:
        if "unbound prefix" in str(error):
            repaired = _declare_prefixes(data)
            if repaired is not None:
                try:
                    root = SafeET.fromstring(repaired, forbid_dtd=True)
                except (DefusedXmlException, ParseError):
                    pass
                else:
                    warnings.warn_explicit(f"{where}: uses SSP prefixes without declaring their "
                                           "namespaces; read with the standard SSP 1.0 namespaces",
                                           SSPWarning, where, 0)
                    return root
        raise SSPError(f"{where}: malformed XML: {error}") from None


def _declare_prefixes(data: bytes) -> bytes | None:
    """``data`` with the standard SSP namespace declarations added to its root element."""
    text = data.decode("utf-8", "replace")
    match = re.search(r"<([A-Za-z_][\w.-]*:)?[A-Za-z_][\w.-]*", re.sub(r"<\?.*?\?>|<!--.*?-->", lambda m: " " * len(m.group()), text, flags=re.S))
    if match is None:
        return None
    declared = set(re.findall(r"xmlns:(\w+)\s*=", text))
    extra = "".join(f' xmlns:{p}="{uri}"' for p, uri in NAMESPACES.items()
                    if p not in declared and f"{p}:" in text)
    return (text[:match.end()] + extra + text[match.end():]).encode("utf-8")


def children(element: Element, prefix: str, name: str) -> list[Element]:
    """Direct children ``prefix:name`` of ``element``."""
    return element.findall(q(prefix, name))


def child(element: Element, prefix: str, name: str) -> Element | None:
    """The first direct child ``prefix:name`` of ``element``, or None."""
    return element.find(q(prefix, name))


def real(element: Element, attribute: str, where: str, default: float | None = None) -> float | None:
    """Attribute as a float (``default`` if absent); SSPError naming the element if not a number."""
    text = element.get(attribute)
    if text is None:
        return default
    try:
        return float(text)
    except ValueError:
        raise SSPError(f"{where}: {pretty(element.tag)} {attribute}={text!r} is not a number") from None


def boolean(text: str | None, default: bool = False) -> bool:
    """An xs:boolean attribute value."""
    if text is None:
        return default
    return text.strip() in ("true", "1")
