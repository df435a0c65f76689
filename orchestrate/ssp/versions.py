"""The SSP versions orchestrate reads (1.0 and 2.0) and what tells them apart.

SSP 2.0 keeps the namespaces of SSP 1.0: only the ``version`` attribute of each
file's root element (``ssd:SystemStructureDescription``, ``ssv:ParameterSet``,
``ssm:ParameterMapping``) names its version, and the files of one package may be of
either version (mixed packages are allowed since SSP 2.0).  Each file is read by
what it contains: an SSP 2.0 element in a file marked 1.0 is read as well.
"""

from __future__ import annotations

from xml.etree.ElementTree import Element

from .errors import UnsupportedSSPError
from .xmlutil import pretty

#: The versions of SSP files orchestrate reads.
VERSIONS = ("1.0", "2.0")


def check_version(element: Element, where: str) -> str:
    """The ``version`` of an SSP file's root ``element``: ``"1.0"`` or ``"2.0"``.

    Raises
    ------
    UnsupportedSSPError
        Any other version (or none), naming the file and what orchestrate reads.
    """
    version = element.get("version")
    if version not in VERSIONS:
        raise UnsupportedSSPError(f"{where}: {pretty(element.tag)} version {version!r}: orchestrate "
                                  f"reads SSP {' and '.join(VERSIONS)} files")
    return version
