"""Build the units into FMI 2.0 Co-Simulation FMUs with pythonfmu, and each also as FMI 3.0.

The FMI 3.0 build of a unit (``fmi3/<name>.fmu``, :mod:`fmus.fmi3`) is made from
its FMI 2.0 build where the Linux front end is built.

Each FMU embeds a copy of :mod:`fmus.runtime` under a package name made of the
unit name and a hash of the sources (``quarter_car_rt_<hash>``) and a script of a
matching unique name, because all pythonfmu FMUs in one process share one
``sys.modules``: with shared names the second FMU would silently run the first
one's code.  The GUID is derived from the same hash, so an unchanged source gives
the same FMU and a rebuild is skipped.

Each named parameter set of a unit travels in its FMU as an SSP 1.0 parameter
value file, ``resources/<set>.ssv``, so that orchestrate and any SSP tool find the
sets in the FMU itself.
"""

from __future__ import annotations

import hashlib
import html
import importlib
import os
import re
import shutil
import sys
import tempfile
import traceback
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree

import ssp_values
from ssp_values import parameter_values_file

from . import FMU_DIR, UNITS
from . import fmi3, frontend
from .runtime.fmi_slave import build_guid

RUNTIME_DIR = Path(__file__).resolve().parent / "runtime"

#: Version of what a build adds to the runtime sources (parameter set files, ...):
#: part of the source hash, so changing it rebuilds every FMU.
LAYOUT = "resources-ssv-1"
#: Names a parameter set may have: it becomes the file name ``resources/<set>.ssv``.
SET_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")


class BuildError(Exception):
    """A unit could not be built; the message says which source and why."""


@dataclass(frozen=True)
class BuildResult:
    """Outcome of building one unit."""

    name: str
    path: Path
    rebuilt: bool
    #: The FMI 3.0 build (None where the front end is not built: no FMI 3 build).
    path3: Path | None = None


def source_hash(name: str, runtime_dir: Path = RUNTIME_DIR) -> str:
    """Hash of everything that goes into unit ``name``: runtime sources, entry-point
    script, the writer of its parameter set files, the front end and pythonfmu's version."""
    import pythonfmu

    digest = hashlib.sha256(f"{name}\0{pythonfmu.__version__}\0{LAYOUT}\0".encode())
    digest.update(_entry_point(name, "PACKAGE").encode() + b"\0")
    for path in sorted(runtime_dir.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    digest.update(Path(ssp_values.__file__).read_bytes() + b"\0")  # writes resources/<set>.ssv
    if frontend.available():  # the Linux front end is part of the FMU where it can be built
        digest.update(frontend.digest_input())
    return digest.hexdigest()[:12]


def package_name(name: str, digest: str) -> str:
    """Name under which the runtime is embedded in the FMU of ``name``."""
    return f"{name}_rt_{digest}"


def fmu_guid(path: Path) -> str | None:
    """GUID (FMI 2) or instantiation token (FMI 3) of an existing FMU, or None if the file is
    missing or unreadable."""
    try:
        with zipfile.ZipFile(path) as archive:
            root = ElementTree.fromstring(archive.read("modelDescription.xml"))
    except (OSError, KeyError, zipfile.BadZipFile, ElementTree.ParseError):
        return None
    return root.get("guid") or root.get("instantiationToken")


def check_sources(runtime_dir: Path = RUNTIME_DIR) -> None:
    """Compile every runtime source; raise BuildError naming the file and line of an error."""
    for path in sorted(runtime_dir.glob("*.py")):
        try:
            compile(path.read_text(encoding="utf-8"), str(path), "exec")
        except SyntaxError as error:
            raise BuildError(
                f"{path}: line {error.lineno}: {error.msg}; fix the source and build again"
            ) from None


def _documentation(name: str, module) -> str:
    """documentation/index.html of a unit: module docstring and variable table."""
    spec = module.SPEC
    rows = "\n".join(
        f"<tr><td>{v.name}</td><td>{v.causality}</td><td>{v.type}</td>"
        f"<td>{html.escape(v.unit or '')}</td><td>{html.escape(str(v.start) if v.start is not None else '')}</td>"
        f"<td>{html.escape(v.description)}</td></tr>"
        for v in spec.variables
    )
    sets = "\n".join(
        f"<li><b>{set_name}</b>: {html.escape(', '.join(f'{k} = {v}' for k, v in values.items()))}</li>"
        for set_name, values in spec.parameter_sets.items()
    )
    return (
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{name}</title></head><body>"
        f"<h1>{name}</h1><p>{html.escape(spec.description)}</p>"
        f"<pre>{html.escape(module.__doc__ or '')}</pre>"
        f"<h2>Variables</h2><table border='1'><tr><th>name</th><th>causality</th><th>type</th>"
        f"<th>unit</th><th>start</th><th>description</th></tr>{rows}</table>"
        f"<h2>Parameter sets</h2><ul>{sets}</ul></body></html>"
    )


def parameter_set_files(spec, folder: Path) -> list[Path]:
    """Write each named parameter set of a unit as ``folder/<set>.ssv``; return the files.

    The files are SSP 1.0 parameter values (``ssv:ParameterSet`` named after the set),
    written by :mod:`ssp_values` with the standard library only; the tests check
    them against the SSP 1.0 schema.  Reals carry no ``unit`` attribute: they are in
    the unit of their variable in the FMU's model description.

    Parameters
    ----------
    spec : fmus.runtime.spec.UnitSpec
        The unit's declaration (its ``parameter_sets`` and variable types).
    folder : Path
        A folder that does not exist yet.

    Raises
    ------
    BuildError
        If a set's name cannot be a file name, or a value is outside its parameter's
        declared range (the check the FMU makes at initialization).
    """
    folder.mkdir()
    files = []
    for set_name, values in spec.parameter_sets.items():
        if not SET_NAME.fullmatch(set_name):
            raise BuildError(f"{spec.name}: parameter set {set_name!r} cannot be a file name "
                             "(resources/<set>.ssv): rename it with letters, digits, '_', '.' and '-'")
        problems = spec.check_parameters(values)
        if problems:
            raise BuildError(f"{spec.name}: parameter set {set_name!r}: {problems[0]}; "
                             "fix its values in the unit's source")
        file = folder / f"{set_name}.ssv"
        typed = ((k, spec.variable(k).type, value, None) for k, value in values.items())
        file.write_bytes(parameter_values_file(set_name, typed))
        files.append(file)
    return files


def _entry_point(name: str, package: str) -> str:
    """Source of the FMU's entry-point script (the module named in slavemodule.txt).

    pythonfmu 0.7.0's ``fmi2Instantiate`` re-executes this script on every
    instantiation; what it then gets wrong with references is balanced by
    :mod:`fmus.runtime.pythonfmu_refs` (a crash at the second instance, a leak of
    about 1 KB per instance).  The script therefore binds no class itself.
    """
    return (
        f'"""FMI entry point of the {name} unit (generated by build_fmus.py)."""\n'
        f"import {package}.slaves\n"
        f"import {package}.pythonfmu_refs\n"
        "\n"
        "# The slave class under the name \"\", and one reference to these globals: see\n"
        "# fmus/runtime/pythonfmu_refs.py (without it a second instance crashes the host).\n"
        f"{package}.pythonfmu_refs.prepare_entry_point(globals(), {package}.slaves.SLAVES[{name!r}])\n"
    )


def build_unit(name: str, out_dir: Path = FMU_DIR, force: bool = False,
               runtime_dir: Path = RUNTIME_DIR) -> BuildResult:
    """Build one unit into ``out_dir/<name>.fmu``.

    The FMU is written to a temporary file and moved into place only when
    complete, so a failed build never leaves a broken FMU behind.

    Parameters
    ----------
    name : str
        Unit name, one of :data:`fmus.UNITS`.
    out_dir : Path
        Destination folder.
    force : bool
        Rebuild even if the existing FMU was built from the same sources.
    runtime_dir : Path
        Folder of the runtime sources (a copy with changes builds a different unit).

    Raises
    ------
    BuildError
        If the name is unknown or a source does not compile or import.
    """
    if name not in UNITS:
        raise BuildError(f"unknown unit {name!r}: choose from {', '.join(UNITS)}")
    from pythonfmu.builder import FmuBuilder

    check_sources(runtime_dir)
    digest = source_hash(name, runtime_dir)
    package = package_name(name, digest)
    out_dir = Path(out_dir)
    target = out_dir / f"{name}.fmu"
    with tempfile.TemporaryDirectory(prefix=f"build_{name}_") as temp:
        temp_dir = Path(temp)
        shutil.copytree(runtime_dir, temp_dir / package,
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        script = temp_dir / f"{name}_{digest}.py"
        script.write_text(_entry_point(name, package), encoding="utf-8")
        sys.path.insert(0, str(temp_dir))
        try:
            module = importlib.import_module(f"{package}.{name}")
            expected_guid = build_guid(package)
            target3 = fmi3.target(out_dir, name)
            if not force and fmu_guid(target) == expected_guid and (
                    not frontend.available() or fmu_guid(target3) == expected_guid):
                return BuildResult(name, target, False, target3 if frontend.available() else None)
            docs = temp_dir / "documentation"
            docs.mkdir()
            (docs / "index.html").write_text(_documentation(name, module), encoding="utf-8")
            sets = parameter_set_files(module.SPEC, temp_dir / "parameter_sets")
            out_dir.mkdir(parents=True, exist_ok=True)
            partial = out_dir / f".{name}.partial.fmu"
            FmuBuilder.build_FMU(script, dest=partial, project_files=[temp_dir / package, *sets],
                                 documentation_folder=docs)
            if frontend.available():
                frontend.install_front_end(partial, name)
                partial3 = target3.with_name(f".{name}.partial.fmu")
                fmi3.build_fmi3(partial, partial3, module.SPEC, package)
                os.replace(partial3, target3)
            os.replace(partial, target)
        except BuildError:
            raise
        except Exception as error:
            where = traceback.extract_tb(error.__traceback__)[-1]
            raise BuildError(
                f"{name}: {type(error).__name__}: {error} (in {Path(where.filename).name} "
                f"line {where.lineno}); fix the source and build again"
            ) from None
        finally:
            sys.path.remove(str(temp_dir))
            for key in [k for k in sys.modules if k == package or k.startswith(package + ".")]:
                del sys.modules[key]
            sys.modules.pop(script.stem, None)
    return BuildResult(name, target, True, target3 if frontend.available() else None)

