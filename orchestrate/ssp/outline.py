"""An outline of an SSP package: its components (with or without an FMU), their connectors
and the SSD's metadata, read without building a System."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path
from xml.etree.ElementTree import Element

from ..references import SEPARATOR
from .errors import SSPWarning
from .importer import open_reader
from .package import member_names


@dataclass(frozen=True)
class ComponentOutline:
    """One component of an SSP as read, whether or not it can run.

    Attributes
    ----------
    path : str
        Its instance name (``axle/wheel`` inside the subsystem ``axle``).
    source : str or None
        The member name of its FMU; None for a component without ``source``.
    connectors : dict of str to str
        Connector name -> kind (``input``, ``structuralParameter``, ...).
    """

    path: str
    source: str | None
    connectors: dict[str, str]


@dataclass(frozen=True)
class SSPOutline:
    """What an SSP package holds, read without building a System (see :func:`read_outline`).

    Attributes
    ----------
    name : str
        The SSD's name.
    versions : tuple of str
        The SSP version of each SSD read.
    components : tuple of ComponentOutline
        Every component, depth first in document order.
    metadata : tuple of Element
        The SSD's ``ssc:MetaData`` and ``ssc:Signature`` elements.
    """

    name: str
    versions: tuple[str, ...]
    components: tuple[ComponentOutline, ...]
    metadata: tuple[Element, ...]

    @property
    def runnable(self) -> bool:
        """True if every component has an FMU (:func:`load_ssp` refuses the others)."""
        return all(component.source is not None for component in self.components)


def read_outline(path: str | Path, workdir: str | Path | None = None) -> SSPOutline:
    """Read an SSP 1.0 or 2.0 package's components, connectors and metadata, including
    components without ``source`` (SSP 2.0 placeholders), which :func:`load_ssp` refuses.

    Parameters
    ----------
    path, workdir
        As for :func:`load_ssp`.

    Raises
    ------
    SSPError, UnsupportedSSPError
        As :func:`load_ssp`, except for components without source.
    """
    package, report, reader = open_reader(Path(path), workdir, strict=False)
    with member_names(package), warnings.catch_warnings():
        warnings.simplefilter("ignore", SSPWarning)
        tree, experiment = reader.read()
    components = tuple(
        ComponentOutline(SEPARATOR.join(node.path), package.label(node.fmu.path) if node.fmu else None,
                         {c.name: c.kind for c in node.connectors.values()})
        for node in tree.walk() if not node.is_system)
    return SSPOutline(experiment.name, tuple(reader.versions), components, reader.metadata)
