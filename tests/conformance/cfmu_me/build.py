"""Compile a Model Exchange test model (``models/<name>.c`` + ``models/<name>.xml``) into an FMU.

The FMU holds ``modelDescription.xml`` and ``binaries/linux64/<name>.so``, compiled
with the system's C compiler from the model and the generic FMI 2.0 Model Exchange
front end (``framework.c``), against the FMI headers fmpy installs (``fmpy/c-code/fmi*.h``,
BSD-2-Clause, Modelica Association).  A name in :data:`FMI3_MODELS` is the same model
through the FMI 3.0 front end (``framework3.c``, ``binaries/x86_64-linux/``), described
by ``models/<name>.xml``.
"""

from __future__ import annotations

from pathlib import Path

import fmpy

from ..cfmu.build import build_c_fmu

HERE = Path(__file__).resolve().parent
#: The FMI headers that fmpy installs.
FMI_HEADERS = Path(fmpy.__file__).resolve().parent / "c-code"
#: The FMI 3.0 FMUs: name -> the model (``models/<model>.c``) they are built from.
FMI3_MODELS = {"ball_me3": "ball_me"}


def build_me_fmu(name: str, out_dir: str | Path) -> Path:
    """Build ``<out_dir>/<name>.fmu``, an FMI 2.0 Model Exchange FMU from ``models/<name>.*``
    (FMI 3.0 for a name in :data:`FMI3_MODELS`).

    Raises
    ------
    FileNotFoundError, RuntimeError
        As :func:`tests.conformance.cfmu.build.build_c_fmu`.
    """
    if name in FMI3_MODELS:
        return build_c_fmu(name, out_dir, HERE, include=(FMI_HEADERS,), source=FMI3_MODELS[name],
                           framework="framework3.c", platform="x86_64-linux")
    return build_c_fmu(name, out_dir, HERE, include=(FMI_HEADERS,))
