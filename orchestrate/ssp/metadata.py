"""``ssc:MetaData`` and ``ssc:Signature`` of SSP 2.0 files: kept as read, written back.

orchestrate does not interpret other tools' metadata or check signatures; it keeps the
elements of an SSD's root so that a package read and exported again carries them
(:func:`read_metadata`, ``export_ssp(..., metadata=...)``).
"""

from __future__ import annotations

import copy
from collections.abc import Iterable
from xml.etree.ElementTree import Element

from .xmlutil import q

#: The root-level elements kept through a round trip, in the order the schema wants them.
KEPT = (q("ssc", "MetaData"), q("ssc", "Signature"))


def read_metadata(document: Element) -> tuple[Element, ...]:
    """Copies of the ``ssc:MetaData`` and ``ssc:Signature`` children of an SSP file's root."""
    return tuple(copy.deepcopy(item) for item in document if item.tag in KEPT)


def insert_metadata(root: Element, elements: Iterable[Element]) -> None:
    """Insert ``elements`` into ``root`` where the SSP 2.0 schema wants them: before its
    ``Annotations``, MetaData before Signature."""
    ordered = sorted(elements, key=lambda item: KEPT.index(item.tag))
    position = next((k for k, item in enumerate(root) if item.tag.endswith("}Annotations")), len(root))
    for offset, item in enumerate(ordered):
        root.insert(position + offset, copy.deepcopy(item))
