"""FMU files travel with a sweep: sent once, addressed by their SHA-256, kept by each worker.

A worker of a remote cluster does not see the client's files.  The client reads
each FMU of the base case once and scatters its bytes to the cluster under the
key ``fmu-<sha256>`` (:func:`send_fmus`); every run's task names the FMUs only by
file name and digest (:class:`ShippedFMU`).  A worker writes each FMU once into
its local directory, ``<local_directory>/orchestrate-fmus/<sha256>/<file name>``,
after checking the bytes against the digest, and runs from there
(:func:`local_fmu_paths`).  Dask moves the bytes to each worker once (from the
client or from another worker), however many runs there are.
"""

from __future__ import annotations

import hashlib
import tempfile
import threading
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

    @property
    def key(self) -> str:
        """Dask key of its bytes on the cluster."""
        return f"fmu-{self.sha256}"


def digest(data: bytes) -> str:
    """Hexadecimal SHA-256 of ``data``."""
    return hashlib.sha256(data).hexdigest()


def read_fmus(system: System) -> tuple[dict[str, ShippedFMU], dict[str, bytes]]:
    """Each instance's :class:`ShippedFMU`, and the bytes of each distinct file by Dask key.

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
            blobs[by_path[path].key] = data
        shipped[name] = by_path[path]
    return shipped, blobs


def send_fmus(client, system: System) -> tuple[dict[str, ShippedFMU], dict[str, object], int]:
    """Scatter the FMU files of ``system`` to the cluster of ``client``, once each.

    Returns
    -------
    shipped : dict
        Instance name -> :class:`ShippedFMU`.
    futures : dict
        Dask key -> Future of the file's bytes (pass it to the tasks: Dask hands
        each worker the bytes, fetched once per worker).
    sent : int
        Bytes scattered by the client [bytes].
    """
    shipped, blobs = read_fmus(system)
    futures = client.scatter(blobs, broadcast=False)
    return shipped, futures, sum(len(b) for b in blobs.values())


_verified: dict[Path, str] = {}
_lock = threading.Lock()


def _worker_folder() -> Path:
    try:
        from distributed import get_worker

        return Path(get_worker().local_directory) / FOLDER
    except (ImportError, ValueError):  # not in a Dask worker
        return Path(tempfile.gettempdir()) / FOLDER


def local_fmu_paths(shipped: dict[str, ShippedFMU], blobs: dict[str, bytes],
                    folder: Path | None = None) -> dict[str, Path]:
    """Where each instance's FMU is on this machine; written (once per process) if new.

    Parameters
    ----------
    shipped : dict
        Instance name -> :class:`ShippedFMU`.
    blobs : dict
        Dask key -> the file's bytes.
    folder : Path, optional
        Where to keep the files (default: the Dask worker's local directory).

    Raises
    ------
    SweepError
        Bytes that do not match their SHA-256 (damaged on the way).
    """
    folder = _worker_folder() if folder is None else Path(folder)
    paths = {}
    for instance, fmu in shipped.items():
        path = folder / fmu.sha256 / fmu.name
        with _lock:
            if _verified.get(path) != fmu.sha256:
                _store(path, fmu, blobs[fmu.key])
                _verified[path] = fmu.sha256
        paths[instance] = path
    return paths


def _store(path: Path, fmu: ShippedFMU, data: bytes) -> None:
    if digest(data) != fmu.sha256:
        raise SweepError(f"FMU {fmu.name} arrived damaged: its SHA-256 is not {fmu.sha256}")
    if path.is_file() and digest(path.read_bytes()) == fmu.sha256:
        return
    with atomic_path(path) as partial:
        partial.write_bytes(data)
