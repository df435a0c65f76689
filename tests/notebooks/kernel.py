"""Running the repository's notebooks from a clean kernel, as a student's Jupyter would.

:func:`execute` runs one notebook top to bottom with nbclient in a fresh kernel
whose working folder is ``notebooks/``; the kernel sees this checkout first
(``PYTHONPATH``) and draws with its own inline backend (``MPLBACKEND`` removed,
as CI sets it to Agg for the rest of the suite).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

REPOSITORY = Path(__file__).resolve().parents[2]
NOTEBOOKS = REPOSITORY / "notebooks"

#: Seconds one cell may run.
CELL_TIMEOUT = 300


def notebook_paths() -> list[Path]:
    """Every notebook of the repository's notebooks/ folder, by name."""
    return sorted(NOTEBOOKS.glob("*.ipynb"))


def kernel_environment() -> dict[str, str]:
    """The environment a notebook's kernel starts with."""
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPOSITORY), env.get("PYTHONPATH")) if p)
    return env


def execute(path: Path) -> tuple[nbformat.NotebookNode, float]:
    """Run the notebook at ``path`` in a new kernel; return it with its outputs and the wall time [s].

    Raises nbclient's CellExecutionError at the first cell that fails (unless
    the cell is tagged ``raises-exception``).
    """
    notebook = nbformat.read(path, as_version=4)
    client = NotebookClient(notebook, timeout=CELL_TIMEOUT, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    began = time.perf_counter()
    client.execute(env=kernel_environment())
    return notebook, time.perf_counter() - began
