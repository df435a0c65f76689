"""Fixtures of the conformance suite: FMUs written in C, compiled once per session.

``c_fmu``
    factory ``c_fmu(name) -> Path`` of ``models/<name>.c`` built into an FMU
    (see ``cfmu/README.md``); each model is compiled once per session.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from .cfmu.build import build_c_fmu


@pytest.fixture(scope="session")
def c_fmu(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], Path]:
    folder = tmp_path_factory.mktemp("c_fmus")
    built: dict[str, Path] = {}

    def get(name: str) -> Path:
        if name not in built:
            built[name] = build_c_fmu(name, folder)
        return built[name]

    return get
