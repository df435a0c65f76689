"""An FMU without a binary for this platform, or whose binary cannot load, is a validation problem.

The FMUs are made at test time from our fishing_input FMU: its linux64 binary removed
(binaries for other platforms only, or sources only), or replaced by a tiny shared
library linked against a library that is then deleted (a missing dependency).
"""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from fmus import fmu_path
from orchestrate import System
from orchestrate.cli import main
from orchestrate.errors import ValidationError
from orchestrate.execution import simulate

LIBRARY = "binaries/linux64/fishing_input.so"
pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="builds linux64 binaries")


def rewrite_fmu(target: Path, drop: str = "binaries/linux64/", add: dict[str, bytes] | None = None) -> Path:
    """fishing_input.fmu copied to ``target`` without the entries under ``drop``, plus ``add``."""
    with zipfile.ZipFile(fmu_path("fishing_input")) as source, zipfile.ZipFile(target, "w") as copy:
        for item in source.infolist():
            if not item.filename.startswith(drop):
                copy.writestr(item, source.read(item))
        for name, data in (add or {}).items():
            copy.writestr(name, data)
    return target


def _compile(source: str, output: Path, *flags: str) -> None:
    c_file = output.with_suffix(".c")
    c_file.write_text(source)
    subprocess.run(["cc", "-shared", "-fPIC", "-o", str(output), str(c_file), *flags], check=True)


@pytest.fixture
def missing_dependency_fmu(fmu_paths, tmp_path) -> Path:
    """An FMU whose linux64 library needs libvanished_dependency.so, which no longer exists."""
    dependency = tmp_path / "libvanished_dependency.so"
    _compile("int vanished(void) { return 1; }\n", dependency)
    library = tmp_path / "fishing_input.so"
    _compile("int vanished(void);\nint uses_it(void) { return vanished(); }\n", library,
             f"-L{tmp_path}", "-lvanished_dependency")
    dependency.unlink()
    return rewrite_fmu(tmp_path / "needs_dependency.fmu", add={LIBRARY: library.read_bytes()})


def _problems(path: Path) -> list[str]:
    system = System().add("effort", path)
    return [str(p) for p in system.validate()]


def test_fmu_with_binaries_for_other_platforms_only(fmu_paths, tmp_path):
    problems = _problems(rewrite_fmu(tmp_path / "windows_only.fmu"))
    assert len(problems) == 1
    assert problems[0].startswith("effort: windows_only.fmu has no binary for this platform")
    assert "it has binaries for win64 only" in problems[0]


def test_fmu_with_source_code_only(fmu_paths, tmp_path):
    path = rewrite_fmu(tmp_path / "sources_only.fmu", drop="binaries/",
                       add={"sources/fishing_input.c": b"/* the model */\n"})
    (problem,) = _problems(path)
    assert "holds source code only" in problem
    assert problem.endswith("compile its sources: System.add(..., compile=True) or orchestrate run "
                            "--compile; or export the FMU for linux64")


def test_fmu_with_neither_binaries_nor_sources_is_not_told_to_compile(fmu_paths, tmp_path):
    (problem,) = _problems(rewrite_fmu(tmp_path / "empty.fmu", drop="binaries/"))
    assert "it holds neither binaries nor sources" in problem
    assert "compile" not in problem and problem.endswith("export the FMU for linux64, or with its "
                                                         "source code")


def test_fmu_whose_binary_needs_a_missing_library(missing_dependency_fmu):
    (problem,) = _problems(missing_dependency_fmu)
    assert problem.startswith("effort: needs_dependency.fmu: its binary binaries/linux64/fishing_input.so "
                              "cannot be loaded")
    assert "libvanished_dependency.so: cannot open shared object file" in problem  # dlopen's message


def test_simulate_refuses_before_instantiating(missing_dependency_fmu):
    system = System().add("effort", missing_dependency_fmu)
    with pytest.raises(ValidationError, match="libvanished_dependency.so"):
        simulate(system, stop_time=1.0, step_size=0.1)


def test_our_fmus_load(fmu_paths):
    assert System().add("a", fmu_path("fishing_input")).add("b", fmu_path("quarter_car")).validate() == []


def _ssp_with(fmu: Path, target: Path) -> Path:
    ssd = ("<?xml version='1.0' encoding='UTF-8'?>\n"
           "<ssd:SystemStructureDescription xmlns:ssc='http://ssp-standard.org/SSP1/SystemStructureCommon' "
           "xmlns:ssd='http://ssp-standard.org/SSP1/SystemStructureDescription' name='t' version='1.0'>"
           "<ssd:System name='s'><ssd:Elements>"
           "<ssd:Component name='effort' source='resources/fishing_input.fmu'/>"
           "</ssd:Elements></ssd:System>"
           "<ssd:DefaultExperiment startTime='0' stopTime='1'/></ssd:SystemStructureDescription>")
    with zipfile.ZipFile(target, "w") as archive:
        archive.writestr("SystemStructure.ssd", ssd)
        archive.write(fmu, "resources/fishing_input.fmu")
    return target


@pytest.mark.parametrize("kind", ["windows_only", "missing_dependency"])
def test_run_ssp_ends_with_one_message_and_status_2(kind, missing_dependency_fmu, tmp_path, capsys):
    fmu = missing_dependency_fmu if kind == "missing_dependency" else rewrite_fmu(tmp_path / "w.fmu")
    ssp = _ssp_with(fmu, tmp_path / f"{kind}.ssp")
    output = tmp_path / "out"
    assert main(["run", str(ssp), "-o", str(output), "--step", "0.1"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert err.startswith("orchestrate run: error: the system has 1 problem(s):")
    assert "effort: fishing_input.fmu" in err
    assert ("win64" if kind == "windows_only" else "libvanished_dependency.so") in err
    assert not output.exists() or not any(output.iterdir())  # nothing half-written


def test_instantiating_an_unloadable_fmu_names_the_loader_message(missing_dependency_fmu):
    from orchestrate.errors import FMULoadError
    from orchestrate.fmu import FMUFile, Slave

    with pytest.raises(FMULoadError, match="^effort: needs_dependency.fmu: .*libvanished_dependency.so"):
        Slave(FMUFile.open(missing_dependency_fmu), "effort")


def test_a_system_of_fmus_for_other_platforms_can_still_be_packaged(fmu_paths, tmp_path):
    from orchestrate.ssp import export_ssp

    system = System().add("effort", rewrite_fmu(tmp_path / "windows_only.fmu"))
    package = export_ssp(system, tmp_path / "for_windows.ssp", stop_time=1.0, step_size=0.1)
    with zipfile.ZipFile(package) as archive:
        assert "resources/windows_only.fmu" in archive.namelist()
    assert system.validate(binaries=False) == [] and len(system.validate()) == 1
