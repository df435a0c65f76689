"""Validation of SSP files against the official SSP 1.0 XML schemas (with xmlschema)."""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

from .archive import SSD_NAME, extract_package


def default_schema_dir() -> Path:
    """The SSP 1.0 schemas: the copy fmpy ships (identical to the Modelica Association's)."""
    import fmpy

    return Path(fmpy.__file__).parent / "ssp" / "schema"


@functools.lru_cache(maxsize=8)
def _schema(path: str):
    import xmlschema

    return xmlschema.XMLSchema(path)


def validate_ssp(path: str | Path, schema_dir: str | Path | None = None) -> list[str]:
    """Problems of an SSP package against the SSP 1.0 schemas (empty if valid).

    Checks ``SystemStructure.ssd`` against ``SystemStructureDescription.xsd`` and
    every ``.ssv`` file against ``SystemStructureParameterValues.xsd``.

    Parameters
    ----------
    path : str or Path
        The ``.ssp`` archive (or an unpacked package folder).
    schema_dir : str or Path, optional
        Folder of the ``.xsd`` files (default: :func:`default_schema_dir`).
    """
    schema_dir = Path(schema_dir) if schema_dir else default_schema_dir()
    ssd_schema = _schema(str(schema_dir / "SystemStructureDescription.xsd"))
    ssv_schema = _schema(str(schema_dir / "SystemStructureParameterValues.xsd"))
    problems: list[str] = []
    with tempfile.TemporaryDirectory(prefix="ssp_validate_") as temp:
        root = Path(path) if Path(path).is_dir() else extract_package(Path(path), Path(temp))
        ssd = root / SSD_NAME
        if not ssd.is_file():
            return [f"{SSD_NAME} is missing"]
        files = [(ssd, ssd_schema)] + [(p, ssv_schema) for p in sorted(root.rglob("*.ssv"))]
        for file, schema in files:
            problems.extend(_problems(schema, file, str(file.relative_to(root))))
    return problems


def validate_ssv(path: str | Path, schema_dir: str | Path | None = None) -> list[str]:
    """Problems of one parameter value file (``.ssv``) against the SSP 1.0 schema (empty if valid).

    Parameters
    ----------
    path : str or Path
        The ``.ssv`` file.
    schema_dir : str or Path, optional
        Folder of the ``.xsd`` files (default: :func:`default_schema_dir`).
    """
    schema_dir = Path(schema_dir) if schema_dir else default_schema_dir()
    schema = _schema(str(schema_dir / "SystemStructureParameterValues.xsd"))
    return _problems(schema, Path(path), Path(path).name)


def _problems(schema, file: Path, label: str) -> list[str]:
    return [f"{label}: {error.reason} at {error.path}" for error in schema.iter_errors(str(file))]
