"""Deliberately broken FMU files for the tests, written into a folder at test time.

``fmi1_cosimulation.fmu``
    A zip whose modelDescription.xml is FMI 1.0 (Co-Simulation stand-alone).
``model_exchange_only.fmu``
    An FMI 2.0 model description with a ModelExchange element and no CoSimulation, and no binary.
``not_a_zip.fmu``
    A text file with the .fmu extension.

Each has one Real output ``y`` [m] and one Real input ``u`` [m], so a connection to
it is well formed and only the file itself is at fault.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

FMI1 = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="old_unit" modelIdentifier="old_unit"
    guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}" numberOfContinuousStates="0"
    numberOfEventIndicators="0">
  <UnitDefinitions><BaseUnit unit="m"/></UnitDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output"><Real unit="m"/></ScalarVariable>
  </ModelVariables>
  <Implementation>
    <CoSimulation_StandAlone>
      <Capabilities canHandleVariableCommunicationStepSize="true"/>
    </CoSimulation_StandAlone>
  </Implementation>
</fmiModelDescription>
"""

ME_ONLY = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="me_unit" guid="{5b1f7d2e-0c1a-4f7e-9d55-3b0e0e5a7c11}"
    numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="me_unit"/>
  <UnitDefinitions><Unit name="m"><BaseUnit m="1"/></Unit></UnitDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="1"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def _zip(path: Path, text: str) -> None:
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        info = zipfile.ZipInfo("modelDescription.xml", date_time=(2024, 1, 1, 0, 0, 0))
        archive.writestr(info, text)


def write_broken_fmus(directory: Path) -> Path:
    """Write the three broken files into ``directory``; return it."""
    directory.mkdir(parents=True, exist_ok=True)
    _zip(directory / "fmi1_cosimulation.fmu", FMI1)
    _zip(directory / "model_exchange_only.fmu", ME_ONLY)
    (directory / "not_a_zip.fmu").write_text("this is a text file, not an FMU\n", encoding="utf-8")
    return directory
