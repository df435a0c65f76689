"""Compile an FMI 1.0 Co-Simulation test model (``models/<name>.c`` + ``models/<name>.xml``) into an FMU.

An FMI 1.0 model is one C file that implements the whole API itself, every
function named with the model identifier as its prefix (``fmi1_api.h``); the
FMU holds ``modelDescription.xml`` and ``binaries/linux64/<name>.so``.
"""

from __future__ import annotations

from pathlib import Path

from ..cfmu.build import compile_fmu, model_files

HERE = Path(__file__).resolve().parent
MODELS = HERE / "models"


def build_fmi1_fmu(name: str, out_dir: str | Path) -> Path:
    """Build ``<out_dir>/<name>.fmu`` from ``models/<name>.c`` and ``models/<name>.xml``.

    Raises
    ------
    FileNotFoundError
        If the model's sources do not exist.
    RuntimeError
        If the C compiler fails (its output is in the message).
    """
    source, description = model_files(MODELS, name)
    return compile_fmu(name, [source], description, [HERE], out_dir, (f"MODEL_IDENTIFIER={name}",))
