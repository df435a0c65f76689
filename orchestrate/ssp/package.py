"""Where an SSP lies: an archive (unpacked first), a folder or an ``.ssd`` file, and how
messages name its files (the package's member names, not where it was unpacked)."""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from .archive import SSD_NAME, extract_package, member_label, resolve_reference
from .errors import SSPError


@dataclass(frozen=True)
class Package:
    """Where an SSD lies: the root folder of its (unpacked) package and the SSD file."""

    root: Path
    ssd: Path
    #: References must stay inside ``root`` (an archive); a folder the user names may
    #: refer to files beside it with ``..``.
    confined: bool = True
    #: How messages name the package's folder (the archive's name, not where it was unpacked).
    shown_as: str = ""

    def resolve(self, source: str, where: str, base: Path | None = None) -> Path:
        """The file a reference names (relative to ``base``, default the SSD's folder), checked."""
        return resolve_reference(self.root, base or self.ssd.parent, source, where, self.confined)

    def label(self, path: Path) -> str:
        """The member name of a file of the package (``resources/a.ssv``), for messages."""
        return member_label(path, self.root)


def find_ssd(path: Path, workdir: str | Path | None) -> tuple[Path, Path]:
    """(package root folder, its SSD) of an archive (unpacked first), a folder or an SSD.

    Raises
    ------
    SSPError
        The package has no SystemStructure.ssd at its root (the message lists what it holds).
    """
    if path.is_dir():
        root, ssd = path, path / SSD_NAME
    elif path.suffix.lower() == ".ssd":
        root, ssd = path.parent, path
    else:
        if workdir is None:
            workdir = tempfile.mkdtemp(prefix=f"orchestrate_ssp_{path.stem}_")
            atexit.register(shutil.rmtree, workdir, True)
        root = extract_package(path, Path(workdir))
        ssd = root / SSD_NAME
    if not ssd.is_file():
        listing = sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())[:10]
        raise SSPError(f"{path}: has no {SSD_NAME} at its root (it holds: "
                       f"{', '.join(listing) or 'nothing'})")
    return root, ssd


@contextmanager
def member_names(package: Package) -> Iterator[None]:
    """Refusals inside name the package's members (``car.ssp/resources/x.fmu``), not the
    folder the archive was unpacked into."""
    try:
        yield
    except SSPError as error:
        raise type(error)(str(error).replace(f"{package.root}{os.sep}", f"{package.shown_as}/")) from None
