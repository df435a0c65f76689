"""Edited copies of zip archives (FMUs, SSP packages) for tests of what a reader refuses."""

from __future__ import annotations

import zipfile
from collections.abc import Callable
from pathlib import Path


def edited_copy(archive: Path, target: Path, member: str, edit: Callable[[bytes], bytes]) -> Path:
    """Copy ``archive`` to ``target`` with ``member`` replaced by ``edit(its bytes)``; return target.

    Parameters
    ----------
    archive : Path
        The zip archive to copy (an FMU or an SSP package).
    target : Path
        Where the copy is written.
    member : str
        The archive member to edit (``modelDescription.xml``, ``SystemStructure.ssd``).
    edit : callable
        Takes the member's bytes and returns the new ones; every other member is copied as it is.
    """
    with zipfile.ZipFile(archive) as source, zipfile.ZipFile(target, "w") as copy:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == member:
                data = edit(data)
            copy.writestr(item, data)
    return target
