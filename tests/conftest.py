"""Shared fixtures: built FMUs, their unzipped folders and instrumented FMI instances.

The session fixture :func:`fmu_paths` builds every unit with
:func:`fmus.build.build_unit` (idempotent: an up-to-date FMU is left alone), so
``pytest`` works on a fresh clone right after installation.  Other test modules
can reuse:

``fmu_paths``
    dict unit name -> Path of the built ``fmus/<name>.fmu``.
``fmu_dirs``
    dict unit name -> Path of the FMU unzipped once per session.
``fmu3_paths``
    dict unit name -> Path of the FMI 3.0 build ``fmus/fmi3/<name>.fmu``.
``open_unit``
    factory ``open_unit(name, instance_name=None, fmu=None) -> UnitInstance``: an
    instantiated FMI 2.0 Co-Simulation slave (fmpy ``FMU2Slave``) with logging on
    and a logger callback that records every message with its status.  Every
    instance is terminated and freed at teardown unless the test did it.
"""

from __future__ import annotations

import ctypes
import math
import os
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2OK,
    fmi2Terminated,
)

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from fmus import UNITS, fmu_path  # noqa: E402
from fmus.build import build_unit  # noqa: E402

# Property-based tests explore new examples on developers' machines and replay the same
# examples in CI (CI=true), so that a green CI run is reproducible.
from hypothesis import settings  # noqa: E402

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

#: FMI status names by value.
STATUS_NAMES = ("ok", "warning", "discard", "error", "fatal", "pending")

_libc = ctypes.CDLL(None)
_libc.calloc.restype = ctypes.c_void_p
_libc.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
_libc.free.argtypes = [ctypes.c_void_p]


class UnitInstance:
    """An instantiated FMU with typed access by variable name and a message log.

    Parameters
    ----------
    fmu : Path
        The ``.fmu`` file (for its model description).
    unzip_dir : Path
        Folder the FMU was extracted to.
    instance_name : str
        FMI instance name (appears in the FMU's log messages).
    """

    def __init__(self, fmu: Path, unzip_dir: Path, instance_name: str) -> None:
        self.description = read_model_description(str(fmu))
        self.variables = {v.name: v for v in self.description.modelVariables}
        #: Every log message as (status name, message text).
        self.messages: list[tuple[str, str]] = []
        #: The instance name the FMU passed to the logger with each message.
        self.log_instance_names: list[str] = []
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = self._logger
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(_libc.calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(_libc.free)
        self._callbacks = callbacks
        self.fmu = FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=str(unzip_dir),
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.fmu.instantiate(callbacks=callbacks, loggingOn=True)
        self.freed = False

    def _log(self, env, instance_name, status, category, message) -> None:
        self.messages.append((STATUS_NAMES[status], message.decode("utf-8", "replace")))
        self.log_instance_names.append(instance_name.decode("utf-8", "replace") if instance_name else "")

    def messages_with(self, status: str) -> list[str]:
        """Texts of the logged messages of one status (``"error"``, ``"discard"``, ...)."""
        return [text for s, text in self.messages if s == status]

    # -- variables --------------------------------------------------------------
    def _by_type(self, names: tuple[str, ...]) -> dict[str, list]:
        groups: dict[str, list] = {}
        for name in names:
            v = self.variables[name]
            groups.setdefault(v.type, []).append(v)
        return groups

    def set(self, **values: object) -> None:
        """Set variables by name (any FMI type)."""
        for type_name, variables in self._by_type(tuple(values)).items():
            vrs = [v.valueReference for v in variables]
            vals = [values[v.name] for v in variables]
            if type_name == "Real":
                self.fmu.setReal(vrs, [float(x) for x in vals])
            elif type_name == "Integer":
                self.fmu.setInteger(vrs, [int(x) for x in vals])
            elif type_name == "Boolean":
                self.fmu.setBoolean(vrs, [bool(x) for x in vals])
            else:
                self.fmu.setString(vrs, [str(x) for x in vals])

    def get(self, *names: str) -> dict[str, object]:
        """Values of variables by name."""
        result: dict[str, object] = {}
        for type_name, variables in self._by_type(names).items():
            vrs = [v.valueReference for v in variables]
            getter = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger,
                      "Boolean": self.fmu.getBoolean, "String": self.fmu.getString}[type_name]
            for v, value in zip(variables, getter(vrs)):
                result[v.name] = value.decode() if isinstance(value, bytes) else value
        return result

    def real(self, name: str) -> float:
        """Value of one Real variable."""
        return self.fmu.getReal([self.variables[name].valueReference])[0]

    def outputs(self) -> dict[str, object]:
        """Values of every output."""
        return self.get(*[v.name for v in self.description.modelVariables
                          if v.causality == "output"])

    # -- life cycle -------------------------------------------------------------
    def initialize(self, start_time: float = 0.0, stop_time: float | None = None,
                   **parameters: object) -> int:
        """setupExperiment, enterInitializationMode, set parameters, exitInitializationMode.

        Returns the status of fmi2ExitInitializationMode instead of raising.
        """
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        self.fmu.enterInitializationMode()
        if parameters:
            self.set(**parameters)
        try:
            self.fmu.exitInitializationMode()
        except FMICallException as error:
            return error.status
        return fmi2OK

    def step(self, t: float, h: float) -> int:
        """fmi2DoStep from t over h; return the FMI status instead of raising."""
        try:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        except FMICallException as error:
            return error.status
        return fmi2OK

    def terminated(self) -> bool:
        """fmi2GetBooleanStatus(fmi2Terminated)."""
        return bool(self.fmu.getBooleanStatus(fmi2Terminated))

    def free(self) -> None:
        """fmi2Terminate and fmi2FreeInstance (once)."""
        if not self.freed:
            self.freed = True
            try:
                self.fmu.terminate()
            finally:
                self.fmu.freeInstance()


def build_all(out_dir: Path | None = None) -> dict[str, Path]:
    """Build every unit (idempotent) and return name -> FMU path."""
    paths = {}
    for name in UNITS:
        result = build_unit(name) if out_dir is None else build_unit(name, out_dir)
        paths[name] = result.path
    return paths


@pytest.fixture(scope="session")
def fmu_paths() -> dict[str, Path]:
    """dict unit name -> Path of the built FMU in fmus/ (built here if out of date)."""
    paths = build_all()
    assert paths == {name: fmu_path(name) for name in UNITS}
    return paths


@pytest.fixture(scope="session")
def fmu_dirs(fmu_paths: dict[str, Path], tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """dict unit name -> folder the FMU was extracted to (once per session)."""
    root = tmp_path_factory.mktemp("unzipped")
    return {name: Path(extract(str(path), str(root / name))) for name, path in fmu_paths.items()}


@pytest.fixture
def open_unit(fmu_paths: dict[str, Path], fmu_dirs: dict[str, Path],
              tmp_path_factory: pytest.TempPathFactory) -> Iterator[Callable[..., UnitInstance]]:
    """Factory of instantiated units; every instance is freed at teardown.

    ``open_unit(name, instance_name=None, fmu=None)``: ``fmu`` is another FMU file
    to load instead of the one built in fmus/ (it is extracted to a fresh folder).
    """
    instances: list[UnitInstance] = []

    def factory(name: str, instance_name: str | None = None, fmu: Path | None = None) -> UnitInstance:
        if fmu is None:
            path, folder = fmu_paths[name], fmu_dirs[name]
        else:
            path = Path(fmu)
            folder = Path(extract(str(path), str(tmp_path_factory.mktemp(f"{name}_alt"))))
        instance = UnitInstance(path, folder, instance_name or name)
        instances.append(instance)
        return instance

    yield factory
    for instance in instances:
        instance.free()


def communication_grid(stop: float, h: float, start: float = 0.0) -> list[float]:
    """Communication points ``start + n h`` up to ``stop`` (never accumulated ``t += h``)."""
    n = int(round((stop - start) / h))
    assert math.isclose(start + n * h, stop, rel_tol=1e-12), "stop is not on the grid"
    return [start + k * h for k in range(n + 1)]


@pytest.fixture(scope="session")
def grid() -> Callable[..., list[float]]:
    """The function :func:`communication_grid` (``grid(stop, h, start=0.0)``)."""
    return communication_grid


@pytest.fixture(scope="session")
def fmu3_paths(fmu_paths: dict[str, Path]) -> dict[str, Path]:
    """dict unit name -> Path of the FMI 3.0 build ``fmus/fmi3/<name>.fmu`` (built with ``fmu_paths``)."""
    paths = {name: fmu_path(name, 3) for name in UNITS}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    assert not missing, f"no FMI 3 build {missing}: build_fmus.py needs a C compiler for them"
    return paths


@pytest.fixture
def both_executors(monkeypatch: pytest.MonkeyPatch):
    """Every run of the test made by the compiled executor is made again by the Python one and
    must agree bit for bit (:mod:`tests.helpers.executors`); yields the compiled runs."""
    from tests.helpers.executors import twin_runs

    yield from twin_runs(monkeypatch)
