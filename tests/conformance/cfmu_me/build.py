"""Compile a Model Exchange test model (``models/<name>.c`` + ``models/<name>.xml``) into an FMU.

The FMU holds ``modelDescription.xml`` and ``binaries/linux64/<name>.so``, compiled
with the system's C compiler from the model and the generic FMI 2.0 Model Exchange
front end (``framework.c``), against the FMI 2.0 headers fmpy installs
(``fmpy/c-code/fmi2*.h``, BSD-2-Clause, Modelica Association).
"""

from __future__ import annotations

from pathlib import Path

import fmpy

from ..cfmu.build import build_c_fmu

HERE = Path(__file__).resolve().parent
#: The FMI headers that fmpy installs.
FMI_HEADERS = Path(fmpy.__file__).resolve().parent / "c-code"


def build_me_fmu(name: str, out_dir: str | Path) -> Path:
    """Build ``<out_dir>/<name>.fmu``, an FMI 2.0 Model Exchange FMU, from ``models/<name>.*``.

    Raises
    ------
    FileNotFoundError, RuntimeError
        As :func:`tests.conformance.cfmu.build.build_c_fmu`.
    """
    return build_c_fmu(name, out_dir, HERE, include=(FMI_HEADERS,))
