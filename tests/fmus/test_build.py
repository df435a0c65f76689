"""build_fmus.py and fmus.build: all units, idempotence, broken sources, command line."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from fmus import UNITS, unit_module
from fmus.build import BuildError, build_unit

ROOT = Path(__file__).resolve().parents[2]


def build_cli(*args: str, cwd: Path = ROOT, script: Path = ROOT / "build_fmus.py"):
    return subprocess.run([sys.executable, str(script), *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


def test_builds_every_unit_then_is_up_to_date(tmp_path):
    out = tmp_path / "fmus"
    first = build_cli("--out", str(out))
    assert first.returncode == 0, first.stderr
    files = {name: out / f"{name}.fmu" for name in UNITS}
    files3 = {name: out / "fmi3" / f"{name}.fmu" for name in UNITS}
    for name, path in files.items():
        assert f"{path}: built" in first.stdout
        with zipfile.ZipFile(path) as archive:
            names = archive.namelist()
        assert "modelDescription.xml" in names
        assert f"binaries/linux64/{name}.so" in names
    for name, path in files3.items():
        assert f"{path}: built" in first.stdout
        with zipfile.ZipFile(path) as archive:
            names = archive.namelist()
        assert b'fmiVersion="3.0"' in archive_bytes(path, "modelDescription.xml")
        assert {f"binaries/x86_64-linux/{name}.so", f"binaries/x86_64-linux/{name}_pythonfmu.so"} <= set(names)
        assert not any(n.startswith("binaries/linux64/") for n in names)
    files.update({f"{name} (FMI 3)": path for name, path in files3.items()})
    before = {name: (p.read_bytes(), p.stat().st_mtime_ns) for name, p in files.items()}

    second = build_cli("--out", str(out))
    assert second.returncode == 0, second.stderr
    for name, path in files.items():
        assert f"{path}: up to date" in second.stdout
        assert (path.read_bytes(), path.stat().st_mtime_ns) == before[name]
    assert sorted(p.name for p in out.iterdir()) == sorted([*(f"{n}.fmu" for n in UNITS), "fmi3"])
    assert sorted(p.name for p in (out / "fmi3").iterdir()) == sorted(f"{n}.fmu" for n in UNITS)


def archive_bytes(fmu: Path, member: str) -> bytes:
    with zipfile.ZipFile(fmu) as archive:
        return archive.read(member)


def test_one_unit_by_name(tmp_path):
    run = build_cli("fishing_input", "--out", str(tmp_path))
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fishing_input.fmu", "fmi3"]
    assert [p.name for p in (tmp_path / "fmi3").iterdir()] == ["fishing_input.fmu"]


def test_force_rebuilds(tmp_path):
    build_cli("road_profile", "--out", str(tmp_path))
    run = build_cli("road_profile", "--force", "--out", str(tmp_path))
    assert run.returncode == 0 and ": built" in run.stdout


def test_unknown_unit_name_exits_2(tmp_path):
    run = build_cli("quarter_bus", "--out", str(tmp_path))
    assert run.returncode == 2
    assert "unknown unit" in run.stderr and "quarter_bus" in run.stderr
    assert all(name in run.stderr for name in UNITS)
    assert list(tmp_path.iterdir()) == []


def test_help():
    run = build_cli("--help")
    assert run.returncode == 0
    assert "usage:" in run.stdout and "--force" in run.stdout and "--out" in run.stdout
    assert "quarter_car" in run.stdout


def _runtime_copy(tmp_path: Path) -> Path:
    runtime = tmp_path / "runtime"
    shutil.copytree(ROOT / "fmus" / "runtime", runtime, ignore=shutil.ignore_patterns("__pycache__"))
    return runtime


def test_syntax_error_is_reported_with_file_and_line(tmp_path):
    runtime = _runtime_copy(tmp_path)
    source = runtime / "ode.py"
    lines = source.read_text().splitlines() + ["", "def broken(:", "    pass"]
    source.write_text("\n".join(lines) + "\n")
    bad_line = len(lines) - 1
    out = tmp_path / "out"
    with pytest.raises(BuildError) as error:
        build_unit("predator_prey", out, runtime_dir=runtime)
    message = str(error.value)
    assert "ode.py" in message and f"line {bad_line}:" in message
    assert not out.exists() or list(out.iterdir()) == []  # no broken FMU left behind


def test_import_error_is_reported(tmp_path):
    runtime = _runtime_copy(tmp_path)
    source = runtime / "quarter_car.py"
    source.write_text(source.read_text().replace("from .linalg import expm, matvec",
                                                 "from .linalg import expm, matvec, nothing"))
    with pytest.raises(BuildError, match="quarter_car: ImportError.*nothing"):
        build_unit("quarter_car", tmp_path / "out", runtime_dir=runtime)


def test_broken_source_gives_exit_status_1(tmp_path):
    """The command line on a checkout whose runtime has a syntax error: message, exit 1."""
    project = tmp_path / "project"
    project.mkdir()
    shutil.copy2(ROOT / "build_fmus.py", project)
    shutil.copytree(ROOT / "fmus", project / "fmus",
                    ignore=shutil.ignore_patterns("__pycache__", "*.fmu"))
    shutil.copytree(ROOT / "ssp_values", project / "ssp_values",
                    ignore=shutil.ignore_patterns("__pycache__"))
    broken = project / "fmus" / "runtime" / "signals.py"
    broken.write_text(broken.read_text() + "\nthis is not python\n")
    run = build_cli("--out", str(tmp_path / "out"), cwd=project, script=project / "build_fmus.py")
    assert run.returncode == 1
    assert "FAILED" in run.stderr and "signals.py" in run.stderr and "line" in run.stderr
    assert not (tmp_path / "out").exists() or list((tmp_path / "out").iterdir()) == []


#: Installed as ``sitecustomize``: importing the master or the ``ssp`` extra fails.
BLOCK_THE_MASTER = """
import sys

BLOCKED = ("orchestrate", "xmlschema", "defusedxml")


class BlockTheMaster:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError(f"{name} is blocked: the units build with the base dependencies")
        return None


sys.meta_path.insert(0, BlockTheMaster())
"""


def _ssv_members(fmu: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(fmu) as archive:
        return {n: archive.read(n) for n in archive.namelist() if n.endswith(".ssv")}


def test_the_units_build_without_the_master_or_the_ssp_extra(fmu_paths, tmp_path):
    blocker = tmp_path / "site"
    blocker.mkdir()
    (blocker / "sitecustomize.py").write_text(BLOCK_THE_MASTER, encoding="utf-8")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(blocker), str(ROOT)])}
    for module in ("orchestrate", "xmlschema", "defusedxml"):
        refused = subprocess.run([sys.executable, "-c", f"import {module}"], env=env,
                                 capture_output=True, text=True, timeout=60)
        assert refused.returncode == 1 and f"{module} is blocked" in refused.stderr, module
    out = tmp_path / "fmus"
    run = subprocess.run([sys.executable, str(ROOT / "build_fmus.py"), "--out", str(out)], env=env,
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    for name in UNITS:
        members = _ssv_members(out / f"{name}.fmu")
        sets = unit_module(name).SPEC.parameter_sets
        assert sorted(members) == sorted(f"resources/{s}.ssv" for s in sets)
        assert members == _ssv_members(fmu_paths[name]), name


def test_a_set_file_is_written_byte_for_byte(fmu_paths):
    """The bytes of quarter_car's ``report`` set: SSP prefix, attribute order, indentation."""
    parameters = "".join(
        f'    <ssv:Parameter name="{name}">\n      <ssv:{kind} value="{value}" />\n'
        f'    </ssv:Parameter>\n'
        for name, kind, value in [("m_A", "Real", "250.0"), ("m_R", "Real", "60.0"),
                                  ("c_A", "Real", "2000.0"), ("c_R", "Real", "20000.0"),
                                  ("d", "Real", "2000.0"), ("fixed_body", "Boolean", "true")])
    expected = ('<?xml version="1.0" encoding="UTF-8"?>\n'
                '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"'
                ' version="1.0" name="report">\n  <ssv:Parameters>\n'
                f'{parameters}  </ssv:Parameters>\n</ssv:ParameterSet>\n')
    assert _ssv_members(fmu_paths["quarter_car"])["resources/report.ssv"] == expected.encode()


def test_unknown_unit_in_build_unit():
    with pytest.raises(BuildError, match="unknown unit 'tractor'"):
        build_unit("tractor")


def test_the_unit_list_names_each_unit_once_with_its_slave_and_spec():
    from fmus.runtime.slaves import SLAVES

    assert len(set(UNITS)) == len(UNITS) and tuple(SLAVES) == UNITS
    assert [unit_module(name).SPEC.name for name in UNITS] == list(UNITS)
    with pytest.raises(KeyError, match="unknown unit 'quarter_bus': choose from quarter_car, "):
        unit_module("quarter_bus")
