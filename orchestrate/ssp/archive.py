"""Opening SSP packages safely: a zip archive (``.ssp``), a folder or an ``.ssd`` file.

An archive is refused as a whole when any entry would land outside the
extraction folder (``../`` components, absolute paths, drive letters: the
"zip slip"), is a symbolic link, or when it would unpack to more than its
budget (:func:`orchestrate.unpacking.unpacked_budget`; a genuine package that
needs more can be unpacked by hand and run as a folder).  References from the
SSD (component sources, parameter files) are resolved with
:func:`resolve_reference`, which refuses the same escapes.
"""

from __future__ import annotations

import re
import shutil
import stat
import zipfile
from pathlib import Path, PurePosixPath
from urllib.parse import unquote, urlsplit
from xml.etree.ElementTree import Element

from ..unpacking import oversized
from .errors import SSPError, UnsupportedSSPError
from .xmlutil import pretty

#: Name of the system structure description at the root of an SSP.
SSD_NAME = "SystemStructure.ssd"


def _unsafe_entry(name: str) -> str | None:
    """Why the archive entry ``name`` is unsafe to extract, or None."""
    normalized = name.replace("\\", "/")
    if normalized.startswith("/") or re.match(r"^[A-Za-z]:", normalized):
        return "is an absolute path"
    if ".." in PurePosixPath(normalized).parts:
        return "climbs out of the archive with '..'"
    return None


def _check_unpacked_size(archive: Path, entries: list[zipfile.ZipInfo]) -> None:
    """Refuse ``archive`` when its entries would unpack to more than its budget."""
    problem = oversized(archive, entries)
    if problem:
        raise SSPError(f"{archive}: refused: {problem}: remove it from the package, or, if the package "
                       "is genuine, unpack it yourself and run the folder (orchestrate run FOLDER)")


def _unpack(package: zipfile.ZipFile, destinations: list[tuple[zipfile.ZipInfo, Path]]) -> None:
    """Write every entry to its destination; on failure remove the files written so far."""
    written: list[Path] = []
    try:
        for info, destination in destinations:
            if info.is_dir():
                destination.mkdir(parents=True, exist_ok=True)
                continue
            destination.parent.mkdir(parents=True, exist_ok=True)
            written.append(destination)
            with package.open(info) as source, open(destination, "wb") as sink:
                shutil.copyfileobj(source, sink)
    except BaseException:
        for path in written:
            path.unlink(missing_ok=True)
        raise


def extract_package(archive: Path, target: Path) -> Path:
    """Extract the SSP ``archive`` into ``target`` (checked first); return ``target``.

    Raises
    ------
    SSPError
        The file is missing or not a zip archive, an entry is unsafe, or the
        archive would unpack to more than :mod:`orchestrate.unpacking` allows (nothing
        is written then; a failure while unpacking removes the files written).
    """
    if not archive.is_file():
        raise SSPError(f"SSP file {archive} does not exist")
    if not zipfile.is_zipfile(archive):
        raise SSPError(f"{archive} is not an SSP package: an .ssp file is a zip archive holding "
                       f"{SSD_NAME} and its resources")
    try:
        with zipfile.ZipFile(archive) as package:
            entries = package.infolist()
            for info in entries:
                reason = _unsafe_entry(info.filename)
                if reason:
                    raise SSPError(f"{archive}: refused: archive entry {info.filename!r} {reason}; "
                                   "an SSP must keep every file inside the package")
                if stat.S_ISLNK(info.external_attr >> 16):
                    raise SSPError(f"{archive}: refused: archive entry {info.filename!r} is a "
                                   "symbolic link")
            _check_unpacked_size(archive, entries)
            root = target.resolve()
            destinations = []
            for info in entries:
                destination = (root / info.filename.replace("\\", "/")).resolve()
                if not destination.is_relative_to(root):
                    raise SSPError(f"{archive}: refused: archive entry {info.filename!r} would be "
                                   "written outside the package")
                destinations.append((info, destination))
            _unpack(package, destinations)
    except (zipfile.BadZipFile, zipfile.LargeZipFile, NotImplementedError, OSError) as error:
        raise SSPError(f"{archive}: cannot unpack the SSP archive: {error}") from None
    return target


def check_reference_kind(element: Element, mime_type: str, where: str) -> None:
    """Refuse a reference element (ParameterBinding, ParameterMapping) of another ``type``
    than ``mime_type`` or with ``sourceBase='component'`` (files inside an FMU).

    Raises
    ------
    UnsupportedSSPError
        Naming the element, its type and what orchestrate reads.
    """
    kind = element.get("type", mime_type)
    if kind != mime_type:
        raise UnsupportedSSPError(f"{where}: {pretty(element.tag)} type {kind!r} is not supported by "
                                  f"orchestrate: it reads {mime_type}")
    if element.get("sourceBase", "SSD") != "SSD":
        raise UnsupportedSSPError(f"{where}: {pretty(element.tag)} sourceBase='component' is not "
                                  "supported by orchestrate: put the file into the package")


def member_label(path: Path, root: Path) -> str:
    """How messages name ``path``: its member name in the package ``root`` (``resources/a.fmu``),
    or, for a file beside an unpacked folder, the path itself."""
    return path.relative_to(root).as_posix() if path.is_relative_to(root) else str(path)


def resolve_reference(root: Path, base: Path, reference: str, where: str, confined: bool = True) -> Path:
    """The file a relative URI ``reference`` in the SSD names, inside the package ``root``.

    Parameters
    ----------
    root : Path
        The package folder (nothing outside it may be referenced).
    base : Path
        Folder the reference is relative to (the SSD's folder).
    reference : str
        The ``source`` attribute.
    where : str
        What refers to it, for messages.
    confined : bool
        Refuse references outside ``root`` (``..``): True for an archive; a folder the
        user names may refer to files beside it (libcosim's test SSDs do).

    Raises
    ------
    SSPError
        The reference escapes a confined package, or the file does not exist.
    UnsupportedSSPError
        The reference is an absolute URI (``http:``, ``file:``).
    """
    parts = urlsplit(reference)
    if parts.scheme and len(parts.scheme) > 1 or parts.netloc:
        raise UnsupportedSSPError(f"{where}: source {reference!r} is an absolute URI; orchestrate "
                                  "runs SSPs whose files are inside the package (relative URIs)")
    path_text = unquote(parts.path)
    reason = _unsafe_entry(path_text)
    if reason and (confined or path_text.startswith("/") or re.match(r"^[A-Za-z]:", path_text)):
        raise SSPError(f"{where}: refused: source {reference!r} {reason}; it must name a file "
                       "inside the SSP package (unpack it and run the folder if the reference is meant)"
                       if confined else f"{where}: refused: source {reference!r} {reason}")
    path = (base / path_text).resolve()
    if confined and not path.is_relative_to(root.resolve()):
        raise SSPError(f"{where}: refused: source {reference!r} points outside the SSP package")
    if not path.is_file():
        raise SSPError(f"{where}: source {reference!r} is missing from the SSP package"
                       if path.is_relative_to(root.resolve()) else f"{where}: source {reference!r}: "
                       f"{path} does not exist")
    return path
