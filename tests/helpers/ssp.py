"""Helpers shared by the SSP and Ecos tests: reference systems and fixture packing."""

from __future__ import annotations

import warnings
import zipfile
from pathlib import Path

from fmus import UNITS, fmu_path
from orchestrate import System
from tests.helpers.systems import car_system

DATA = Path(__file__).resolve().parents[1] / "data" / "ssp"
SHARED_SCHEMAS = Path("/work/shared/ssp-schema/1.0")


def quarter_car_system(**road: object) -> System:
    """road_profile -> quarter_car (y_S, dy_S), parameter set ``report``."""
    return car_system(dict(road))


def predator_prey_system(value: float = 1.0, **model: object) -> System:
    """fishing_input (constant u) -> predator_prey, parameter set ``report_text``."""
    system = System()
    system.add("fishing_input", fmu_path("fishing_input"), {"kind": "constant", "value": value})
    system.add("predator_prey", fmu_path("predator_prey"), dict(model), parameter_set="report_text")
    system.connect("fishing_input.u", "predator_prey.u")
    return system


def pack_fixture(name: str, target: Path, fmus: dict[str, str] | None = None,
                 edit=None) -> Path:
    """Zip ``tests/data/ssp/<name>`` with the built FMUs under resources/ into ``target``.

    ``fmus`` maps archive names (``resources/x.fmu``) to unit names; by default every
    ``resources/<unit>.fmu`` the SSD mentions.  ``edit(text) -> text`` may change the SSD.
    """
    folder = DATA / name
    ssd = (folder / "SystemStructure.ssd").read_text(encoding="utf-8")
    if edit is not None:
        ssd = edit(ssd)
    if fmus is None:
        fmus = {f"resources/{unit}.fmu": unit for unit in UNITS if f"resources/{unit}.fmu" in ssd}
    with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("SystemStructure.ssd", ssd)
        for file in sorted(folder.rglob("*")):
            if file.is_file() and file.name != "SystemStructure.ssd":
                archive.write(file, file.relative_to(folder).as_posix())
        for entry, unit in fmus.items():
            archive.write(fmu_path(unit), entry)
    return target


def schema_dir() -> Path | None:
    """The official schemas of the shared folder if present (else the validator's default)."""
    return SHARED_SCHEMAS if SHARED_SCHEMAS.is_dir() else None


#: The namespace declarations of an SSP file's root element (SSP 1.0 and 2.0 share them).
XMLNS = ('xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
         'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
         'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
         'xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping"')


def ssd_text(system: str, version: str = "1.0", extra: str = "", name: str = "t") -> str:
    """An SSD of the ``ssd:System`` element ``system`` (XML text), ``extra`` after it."""
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<ssd:SystemStructureDescription {XMLNS} '
            f'name="{name}" version="{version}">{system}{extra}</ssd:SystemStructureDescription>')


def ssv_text(parameters: str, version: str = "1.0", name: str = "values") -> str:
    """An .ssv file of the ``ssv:Parameter`` elements ``parameters`` (XML text)."""
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<ssv:ParameterSet {XMLNS} version="{version}" '
            f'name="{name}"><ssv:Parameters>{parameters}</ssv:Parameters></ssv:ParameterSet>')


def ssm_text(entries: str, version: str = "1.0") -> str:
    """An .ssm file of the ``ssm:MappingEntry`` elements ``entries`` (XML text)."""
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<ssm:ParameterMapping {XMLNS} '
            f'version="{version}">{entries}</ssm:ParameterMapping>')


def load_with_warnings(path, **kwargs):
    """``(system, info, messages)`` of :func:`orchestrate.ssp.load_ssp`, with the SSPWarnings it gave."""
    from orchestrate.ssp import SSPWarning, load_ssp

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        system, info = load_ssp(path, **kwargs)
    return system, info, [str(w.message) for w in caught if issubclass(w.category, SSPWarning)]


def pack(target: Path, files: dict[str, str | bytes], fmus: dict[str, "str | Path"] | None = None) -> Path:
    """Zip ``files`` (archive name -> text) and ``fmus`` (archive name -> unit name or FMU path)."""
    with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, data in files.items():
            archive.writestr(name, data)
        for entry, fmu in (fmus or {}).items():
            archive.write(fmu if isinstance(fmu, Path) else fmu_path(fmu), entry)
    return target
