"""Import an SSP 1.0 or 2.0 package as a :class:`~orchestrate.structure.System`.

What is read
    Files of SSP 1.0 and 2.0, mixed in one package (:mod:`orchestrate.ssp.versions`);
    ``ssd:Component`` (FMI 2.0 and 3.0 Co-Simulation FMUs inside the package, or
    another ``.ssd`` of it: ``application/x-ssp-definition``, read as a subsystem), nested
    ``ssd:System`` elements (flattened: the instance ``wheel`` of the subsystem
    ``axle`` becomes ``axle/wheel``), ``ssd:Connection`` chains through system
    connectors (written in either direction: as SSP 1.0 says, start and end carry
    no direction, the connectors' kinds or their FMU variables' causalities
    decide), ``ssd:ParameterBinding`` (external ``.ssv`` files and inline
    ``ssv:ParameterSet``, with ``prefix`` and parameter mappings, ``.ssm`` or inline, see
    :mod:`orchestrate.ssp.mapping`; later bindings win over earlier ones and system
    bindings over those of their elements), connections from a system's parameter
    connector into parameters (the value bound to the connector sets them before
    initialization, over their own bindings), ``ssd:Units`` and ``ssv:Units``,
    ``ssd:DefaultExperiment``; SSP 2.0's FMI 3 types, connector kinds
    (``structuralParameter``, ``constant``, ``local``), arrays (``ssc:Dimension``,
    ``startIndices``/``endIndices`` of component connectors, counted from 1 as FMI 3
    element names are, and array values) and ``ssc:MetaData``/``ssc:Signature`` (kept
    in the experiment info, see :mod:`orchestrate.ssp.metadata`).

How conversions are applied
    Along each connection chain the value is converted from the unit of each
    connector to the next one's (``ssc:Unit`` factor/offset; the FMU's unit
    definitions where the SSD has none), unless ``suppressUnitConversion``, and
    then ``ssc:LinearTransformation`` (``factor * value + offset``) is applied.
    The composition is one affine map, stored on the resulting
    :class:`~orchestrate.structure.Connection` as ``factor``/``offset`` and
    applied by the master at every exchange.  A parameter value with a ``unit``
    is converted to the unit of the variable it sets.

What is refused (UnsupportedSSPError naming the element)
    signal dictionaries, mapping transformations (Boolean/Integer/Enumeration) on
    connections between FMUs, components that are not FMUs or SSDs of the package
    (nested SSPs, Scheduled Execution), clocks, binary values,
    parameters fed by an FMU's output, components without ``source`` (read by
    :func:`orchestrate.ssp.outline.read_outline`, refused for running), and
    annotations whose meaning orchestrate cannot honour (an Ecos scenario).
    Other annotations are ignored with an :class:`SSPWarning` (``strict=True``
    turns that into an error).

The work is done by :mod:`orchestrate.ssp.reader` (the SSD into a tree of
:mod:`orchestrate.ssp.tree` nodes, with :mod:`orchestrate.ssp.bindings` and
:mod:`orchestrate.ssp.mapping` for the parameters) and :mod:`orchestrate.ssp.builder`
(the tree into a System).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from ..case import Case
from ..structure import System
from .builder import SystemBuilder
from .errors import SSPError
from .experiment import DefaultExperimentInfo
from .package import Package, find_ssd, member_names
from .reader import DocumentReader
from .report import ImportReport
from .tree import MAX_SYSTEM_DEPTH

__all__ = ["MAX_SYSTEM_DEPTH", "load_case", "load_ssp", "open_reader"]


def load_ssp(path: str | Path, workdir: str | Path | None = None,
             strict: bool = False) -> tuple[System, DefaultExperimentInfo]:
    """Read an SSP 1.0 or 2.0 package into a System and its default experiment.

    Parameters
    ----------
    path : str or Path
        An ``.ssp`` archive, an unpacked package folder, or its ``.ssd`` file (the SSD of
        a folder may refer to files beside the folder with ``..``; an archive's may not).
    workdir : str or Path, optional
        Folder to unpack the archive into (default: a temporary folder removed
        at exit; the System's FMU paths point into it).
    strict : bool
        Refuse anything that would be ignored (unknown annotations, parameters
        that match no variable) instead of warning.

    Returns
    -------
    (System, DefaultExperimentInfo)
        Run it with ``simulate(system, info.experiment)``, or use :func:`load_case`.

    Raises
    ------
    SSPError
        Not a zip, no SystemStructure.ssd, malformed or unsafe XML, unsafe archive
        entries, missing FMUs, unknown elements or connectors.
    UnsupportedSSPError
        A feature orchestrate cannot honour, named in the message.

    Examples
    --------
    >>> system, info = load_ssp("quarter_car_step.ssp")       # doctest: +SKIP
    >>> result = simulate(system, info.experiment)             # doctest: +SKIP
    """
    package, report, reader = open_reader(Path(path), workdir, strict)
    with member_names(package):
        tree, experiment = reader.read()
        system = SystemBuilder(report, reader.units).build(tree)
    if not system.instances:
        raise SSPError(f"{report.where}: the system has no components")
    return system, replace(experiment, ignored=tuple(report.ignored), versions=tuple(reader.versions),
                           metadata=reader.metadata)


def open_reader(path: Path, workdir: str | Path | None, strict: bool) -> tuple[Package, ImportReport, DocumentReader]:
    """The package at ``path`` (an archive unpacked first), its report and its SSD's reader."""
    root, ssd = find_ssd(path, workdir)
    archive = not (path.is_dir() or path.suffix.lower() == ".ssd")
    package = Package(root.resolve(), ssd.resolve(), confined=archive,
                       shown_as=path.name if archive else str(root))
    report = ImportReport(ssd.resolve().name, strict, str(path))
    return package, report, DocumentReader(package, report)


def load_case(path: str | Path, workdir: str | Path | None = None, strict: bool = False) -> Case:
    """Read an SSP 1.0 or 2.0 package into a :class:`~orchestrate.case.Case` named after the file.

    Parameters are those of :func:`load_ssp`; the case's experiment is the one
    the SSP states (unstated values come from the FMUs when it runs).

    Examples
    --------
    >>> result = load_case("quarter_car_step.ssp").run()    # doctest: +SKIP
    """
    system, info = load_ssp(path, workdir, strict)
    return Case(system, info.experiment, name=Path(path).stem)
