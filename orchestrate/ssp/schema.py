"""Validation of SSP files against the official SSP 1.0 and 2.0 XML schemas (with xmlschema).

Each file is checked against the schemas of its own version (the ``version`` attribute
of its root element; a package may mix versions), or of the version asked for.  The SSP
2.0 schemas accept files of either version, so a mixed file (1.0 marked, with 2.0
elements) is checked with ``version="2.0"``.
"""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

from .archive import SSD_NAME, extract_package
from .xmlutil import parse_xml

#: The schema file of each kind of SSP file, by suffix.
_SCHEMA_FILES = {".ssd": "SystemStructureDescription.xsd", ".ssv": "SystemStructureParameterValues.xsd",
                 ".ssm": "SystemStructureParameterMapping.xsd"}


def default_schema_dir(version: str = "1.0") -> Path:
    """The schemas of SSP ``version``: for 1.0 the copy fmpy ships (identical to the Modelica
    Association's), for 2.0 the copy shipped with orchestrate (``orchestrate/ssp/schemas/2.0``)."""
    if version == "2.0":
        return Path(__file__).parent / "schemas" / "2.0"
    import fmpy

    return Path(fmpy.__file__).parent / "ssp" / "schema"


@functools.lru_cache(maxsize=16)
def _schema(path: str):
    import xmlschema

    return xmlschema.XMLSchema(path)


def validate_ssp(path: str | Path, schema_dir: str | Path | None = None,
                 version: str | None = None) -> list[str]:
    """Problems of an SSP package against the SSP schemas (empty if valid).

    Checks ``SystemStructure.ssd`` and every ``.ssd``, ``.ssv`` and ``.ssm`` file of the
    package against ``SystemStructureDescription.xsd``, ``SystemStructureParameterValues.xsd``
    and ``SystemStructureParameterMapping.xsd``.

    Parameters
    ----------
    path : str or Path
        The ``.ssp`` archive (or an unpacked package folder).
    schema_dir : str or Path, optional
        Folder of the ``.xsd`` files (default: :func:`default_schema_dir` of each file's version).
    version : {"1.0", "2.0"}, optional
        Check every file against this version's schemas (default: each file's own ``version``).
    """
    problems: list[str] = []
    with tempfile.TemporaryDirectory(prefix="ssp_validate_") as temp:
        root = Path(path) if Path(path).is_dir() else extract_package(Path(path), Path(temp))
        if not (root / SSD_NAME).is_file():
            return [f"{SSD_NAME} is missing"]
        files = [root / SSD_NAME] + sorted(p for p in root.rglob("*") if p.suffix in _SCHEMA_FILES
                                           and p != root / SSD_NAME)
        for file in files:
            problems.extend(_file_problems(file, str(file.relative_to(root)), schema_dir, version))
    return problems


def validate_ssv(path: str | Path, schema_dir: str | Path | None = None,
                 version: str | None = None) -> list[str]:
    """Problems of one parameter value file (``.ssv``) against the SSP schema (empty if valid).

    Parameters
    ----------
    path : str or Path
        The ``.ssv`` file.
    schema_dir : str or Path, optional
        Folder of the ``.xsd`` files (default: :func:`default_schema_dir` of its version).
    version : {"1.0", "2.0"}, optional
        The version whose schema to use (default: the file's own).
    """
    return _file_problems(Path(path), Path(path).name, schema_dir, version)


def _file_problems(file: Path, label: str, schema_dir: str | Path | None, version: str | None) -> list[str]:
    version = version or parse_xml(file.read_bytes(), label).get("version", "1.0")
    folder = Path(schema_dir) if schema_dir else default_schema_dir(version)
    schema = _schema(str(folder / _SCHEMA_FILES[file.suffix]))
    return [f"{label}: {error.reason} at {error.path}" for error in schema.iter_errors(str(file))]
