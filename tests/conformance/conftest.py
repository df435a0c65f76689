"""Fixtures of the conformance suite: FMUs written in C, compiled once per session.

``c_fmu``
    factory ``c_fmu(name) -> Path`` of ``models/<name>.c`` built into an FMU
    (see ``cfmu/README.md``); each model is compiled once per session.
``me_fmu``
    factory ``me_fmu(name) -> Path`` of the FMI 2.0 Model Exchange model
    ``cfmu_me/models/<name>.c`` built into an FMU, once per session.
``fmi1_fmu``
    factory ``fmi1_fmu(name) -> Path`` of the FMI 1.0 test FMU ``cfmu1/models/<name>``
    (see ``cfmu1/README.md``), built once per session.
``fmi3_fmu``
    factory ``fmi3_fmu(name) -> Path`` of the FMI 3.0 test FMU ``name`` (one of
    :data:`tests.helpers.fmi3_fmus.NAMES`, see ``cfmu3/README.md``), built once per session.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from .cfmu.build import build_c_fmu
from .cfmu1.build import build_fmi1_fmu
from .cfmu3.build import build_fmu
from .cfmu_me.build import build_me_fmu


def _built_once(build: Callable[[str, Path], Path], folder: Path) -> Callable[[str], Path]:
    """Factory ``get(name) -> Path`` that builds each FMU with ``build(name, folder)`` once."""
    built: dict[str, Path] = {}

    def get(name: str) -> Path:
        if name not in built:
            built[name] = build(name, folder)
        return built[name]

    return get


@pytest.fixture(scope="session")
def c_fmu(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], Path]:
    """Factory ``c_fmu(name) -> Path`` of ``cfmu/models/<name>.c`` built into an FMU, once per session."""
    return _built_once(build_c_fmu, tmp_path_factory.mktemp("c_fmus"))


@pytest.fixture(scope="session")
def fmi3_fmu(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], Path]:
    """Factory ``fmi3_fmu(name) -> Path`` of the FMI 3.0 test FMU ``name``, built once per session."""
    return _built_once(build_fmu, tmp_path_factory.mktemp("fmi3_fmus"))


@pytest.fixture(scope="session")
def me_fmu(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], Path]:
    """Factory ``me_fmu(name) -> Path`` of ``cfmu_me/models/<name>.c`` built into a Model Exchange FMU."""
    return _built_once(build_me_fmu, tmp_path_factory.mktemp("me_fmus"))


@pytest.fixture(scope="session")
def fmi1_fmu(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], Path]:
    """Factory ``fmi1_fmu(name) -> Path`` of the FMI 1.0 test FMU ``name``, built once per session."""
    return _built_once(build_fmi1_fmu, tmp_path_factory.mktemp("fmi1_fmus"))


@pytest.fixture(autouse=True)
def _both_executors(both_executors):
    """Every conformance run is made by both executors and compared bit for bit."""
    return both_executors
