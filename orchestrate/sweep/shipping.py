"""FMU files travel with a sweep: sent once, addressed by their SHA-256, kept by each worker.

A worker of a remote cluster does not see the client's files.  The client reads
each FMU of the base case once (:func:`read_fmus`) and registers a
:class:`~orchestrate.sweep.payload.SweepPayload` worker plugin holding the job and
the files' bytes: the scheduler hands it to every worker, also to workers that
join later.  Each worker checks the bytes against their SHA-256 and writes each
file once into its local directory,
``<local_directory>/orchestrate-fmus/<sha256>/<file name>`` (:func:`store_fmus`),
and its runs use those files.  The tasks themselves carry only the payload's
name and the run's parameters, so the bytes sent do not grow with the number of
runs, and nothing on a worker refers to the client's paths or folders.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from ..files import atomic_path
from ..structure import System
from .store import SweepError

#: Folder, under a worker's local directory, holding the FMUs it received.
FOLDER = "orchestrate-fmus"


@dataclass(frozen=True)
class ShippedFMU:
    """An FMU file as the workers know it: its file name and the SHA-256 of its bytes."""

    name: str
    sha256: str


def digest(data: bytes) -> str:
    """Hexadecimal SHA-256 of ``data``."""
    return hashlib.sha256(data).hexdigest()


def read_fmus(system: System) -> tuple[dict[str, ShippedFMU], dict[str, bytes]]:
    """Each instance's :class:`ShippedFMU`, and the bytes of each distinct file by SHA-256.

    Every file is read once, however many instances use it.
    """
    shipped: dict[str, ShippedFMU] = {}
    by_path: dict[Path, ShippedFMU] = {}
    blobs: dict[str, bytes] = {}
    for name, spec in system.instances.items():
        path = Path(spec.path).resolve()
        if path not in by_path:
            data = path.read_bytes()
            by_path[path] = ShippedFMU(path.name, digest(data))
            blobs[by_path[path].sha256] = data
        shipped[name] = by_path[path]
    return shipped, blobs


def store_fmus(shipped: dict[str, ShippedFMU], blobs: dict[str, bytes],
               folder: Path) -> dict[str, Path]:
    """Write each FMU under ``folder/<sha256>/`` (unless there already) and say where.

    Parameters
    ----------
    shipped : dict
        Instance name -> :class:`ShippedFMU`.
    blobs : dict
        SHA-256 -> the file's bytes.
    folder : Path
        Where this machine keeps received FMUs.

    Returns
    -------
    dict
        Instance name -> path of its FMU on this machine.

    Raises
    ------
    SweepError
        Bytes that do not match their SHA-256 (damaged on the way).
    """
    paths: dict[str, Path] = {}
    written: set[Path] = set()
    for instance, fmu in shipped.items():
        path = Path(folder) / fmu.sha256 / fmu.name
        if path not in written:
            data = blobs[fmu.sha256]
            if digest(data) != fmu.sha256:
                raise SweepError(f"FMU {fmu.name} arrived damaged: its SHA-256 is not {fmu.sha256}")
            if not (path.is_file() and digest(path.read_bytes()) == fmu.sha256):
                with atomic_path(path) as partial:
                    partial.write_bytes(data)
            written.add(path)
        paths[instance] = path
    return paths
