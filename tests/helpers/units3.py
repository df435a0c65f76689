"""The FMI 3.0 builds of the units from tests: instances by variable name with their messages,
and the comparison of result files of the FMI 2 and FMI 3 builds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave

#: FMI 3 status names by value.
STATUS3 = ("ok", "warning", "discard", "error", "fatal")


class Unit3:
    """An instantiated FMI 3.0 unit (fmpy ``FMU3Slave``) that records every message.

    Parameters
    ----------
    fmu : Path
        The FMI 3 build.
    folder : Path
        Folder to extract it to.
    event_mode, early_return : bool
        ``eventModeUsed`` and ``earlyReturnAllowed`` of the instantiation.
    """

    def __init__(self, fmu: Path, folder: Path, event_mode: bool = False, early_return: bool = False) -> None:
        self.description = read_model_description(str(fmu))
        self.variables = {v.name: v for v in self.description.modelVariables}
        unzipped = extract(str(fmu), str(folder))
        self.messages: list[tuple[str, str]] = []
        self.fmu = FMU3Slave(guid=self.description.guid, unzipDirectory=unzipped,
                             modelIdentifier=self.description.coSimulation.modelIdentifier,
                             instanceName="unit3")
        self.fmu.instantiate(loggingOn=True, eventModeUsed=event_mode, earlyReturnAllowed=early_return,
                             logMessage=self._log)

    def _log(self, environment, status, category, message) -> None:
        self.messages.append((STATUS3[status] if 0 <= status < len(STATUS3) else str(status),
                              message.decode("utf-8", "replace")))

    def errors(self) -> list[str]:
        """The messages of status error, in order."""
        return [text for status, text in self.messages if status == "error"]

    def vr(self, *names: str) -> list[int]:
        """Value references of ``names``."""
        return [self.variables[name].valueReference for name in names]

    def set(self, **values: object) -> None:
        """Set variables by name with the setter of each one's type."""
        for name, value in values.items():
            v = self.variables[name]
            setter = {"Float64": self.fmu.setFloat64, "Int32": self.fmu.setInt32,
                      "Boolean": self.fmu.setBoolean, "String": self.fmu.setString}[v.type]
            setter([v.valueReference], [value])

    def get(self, name: str) -> object:
        """The value of one variable."""
        v = self.variables[name]
        getter = {"Float64": self.fmu.getFloat64, "Int32": self.fmu.getInt32,
                  "Boolean": self.fmu.getBoolean, "String": self.fmu.getString}[v.type]
        return getter([v.valueReference])[0]

    def initialize(self, start: float = 0.0, stop: float | None = None, **parameters: object) -> None:
        """Enter initialization, set ``parameters``, exit initialization."""
        self.fmu.enterInitializationMode(startTime=start, stopTime=stop)
        self.set(**parameters)
        self.fmu.exitInitializationMode()

    def free(self) -> None:
        """Free the instance (terminating it first where it may be)."""
        if self.fmu.component is not None:
            self.fmu.freeInstance()
            self.fmu.component = None


def event_rows_merged(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with one row per time: at an event, the values after it (the last row)."""
    return frame.drop_duplicates(frame.columns[0], keep="last").reset_index(drop=True)


def max_difference(fmi2: Path, fmi3: Path) -> float:
    """The largest absolute difference between two result CSVs of the same run, the FMI 3 one
    with its event rows merged; raises AssertionError if their columns or times differ."""
    a, b = pd.read_csv(fmi2), event_rows_merged(pd.read_csv(fmi3))
    assert list(a.columns) == list(b.columns), (fmi2.name, list(a.columns), list(b.columns))
    assert np.array_equal(a.iloc[:, 0].to_numpy(), b.iloc[:, 0].to_numpy()), f"{fmi2.name}: other times"
    numbers = a.select_dtypes("number").columns
    difference = (a[numbers].astype(float) - b[numbers].astype(float)).abs().to_numpy()
    same_nan = np.isnan(a[numbers].astype(float).to_numpy()) & np.isnan(b[numbers].astype(float).to_numpy())
    return float(np.max(np.where(same_nan, 0.0, difference), initial=0.0))
