"""SSPs and FMUs that are too big once unpacked, or SSPs nested too deep, are refused with a clear error.

Archives are built at test time: our exported predator_prey SSP (two FMUs, about
1 MB) padded with a file of zeros that deflates about a thousand times, as a
1.5 MB SSP expanding to 1 GiB would; the same padding inside an FMU of that SSP;
a 1000-deep chain of ssd:System elements.
"""

from __future__ import annotations

import shutil
import struct
import zipfile
from pathlib import Path

import pytest

from orchestrate import System, simulate
from orchestrate.cli import main
from orchestrate.errors import FMULoadError, OrchestrateError
from orchestrate.fmu import FMUFile
from orchestrate.ssp import SSPError, export_ssp, load_ssp
from orchestrate.unpacking import MAX_EXPANSION_RATIO, MIN_UNPACKED_BUDGET, unpacked_budget
from orchestrate.ssp.importer import MAX_SYSTEM_DEPTH
from fmus import fmu_path
from tests.helpers.ssp import predator_prey_system

MiB = 1024**2


def _pad(path: Path, padding_bytes: int) -> Path:
    """Add ``resources/padding.bin`` of ``padding_bytes`` zeros to the zip ``path``."""
    with zipfile.ZipFile(path, "a", zipfile.ZIP_DEFLATED) as archive:
        with archive.open("resources/padding.bin", "w", force_zip64=True) as sink:
            zeros = bytes(MiB)
            for _ in range(padding_bytes // MiB):
                sink.write(zeros)
    return path


def _padded(fmu_paths, path: Path, padding_bytes: int) -> Path:
    export_ssp(predator_prey_system(), path, 0.0, 1.0, 0.01)
    return _pad(path, padding_bytes)


def test_an_fmu_expanding_beyond_its_budget_is_refused(fmu_paths, tmp_path):
    fmu = _pad(Path(shutil.copy(fmu_path("predator_prey"), tmp_path / "lake.fmu")), 200 * MiB)
    with pytest.raises(FMULoadError, match=r"lake.fmu: refused: .*would unpack to 20\d.\d MiB.*"
                                           r"'resources/padding.bin' \(200.0 MiB\).*rebuild it"):
        FMUFile.open(fmu)
    system = System().add("lake", fmu)
    with pytest.raises(OrchestrateError, match="lake.fmu: refused"):
        simulate(system, stop_time=1.0, step_size=0.01, progress=False)


def test_an_oversized_fmu_inside_an_ssp_names_the_component(fmu_paths, tmp_path):
    ssp = tmp_path / "lake.ssp"
    export_ssp(predator_prey_system(), ssp, 0.0, 1.0, 0.01)
    fmu = _pad(Path(shutil.copy(fmu_path("predator_prey"), tmp_path / "predator_prey.fmu")), 200 * MiB)
    rebuilt = tmp_path / "rebuilt.ssp"
    with zipfile.ZipFile(ssp) as source, zipfile.ZipFile(rebuilt, "w", zipfile.ZIP_DEFLATED) as target:
        for info in source.infolist():
            if info.filename == "resources/predator_prey.fmu":
                target.write(fmu, info.filename)
            else:
                target.writestr(info, source.read(info))
    with pytest.raises(SSPError, match="component 'predator_prey'.*refused.*padding.bin"):
        load_ssp(rebuilt, tmp_path / "unpacked")


def test_budget_is_the_ratio_above_a_floor_and_below_the_cap():
    assert unpacked_budget(1000) == MIN_UNPACKED_BUDGET
    assert unpacked_budget(10 * MiB) == MAX_EXPANSION_RATIO * 10 * MiB
    assert unpacked_budget(1024**3) == 4 * 1024**3


def test_an_archive_expanding_beyond_its_budget_is_refused_before_writing(fmu_paths, tmp_path):
    ssp = _padded(fmu_paths, tmp_path / "bomb.ssp", 200 * MiB)
    size = ssp.stat().st_size
    assert size < 2 * MiB  # the zeros deflate about a thousand times
    workdir = tmp_path / "unpacked"
    with pytest.raises(SSPError) as refused:
        load_ssp(ssp, workdir)
    message = str(refused.value)
    assert str(ssp) in message
    assert "would unpack to 201" in message and "ratio" in message
    assert "'resources/padding.bin' (200.0 MiB)" in message
    assert "unpack it yourself and run the folder (orchestrate run FOLDER)" in message
    assert not workdir.exists() or not any(workdir.rglob("*"))


def test_the_same_package_without_padding_loads(fmu_paths, tmp_path):
    ssp = _padded(fmu_paths, tmp_path / "genuine.ssp", 0)
    system, _ = load_ssp(ssp, tmp_path / "unpacked")
    assert set(system.instances) == {"fishing_input", "predator_prey"}


def test_orchestrate_run_refuses_the_bomb_with_status_2(fmu_paths, tmp_path, capsys):
    ssp = _padded(fmu_paths, tmp_path / "bomb.ssp", 200 * MiB)
    status = main(["run", str(ssp), "-o", str(tmp_path / "out"), "--no-figures"])
    captured = capsys.readouterr()
    assert status == 2
    assert "padding.bin" in captured.err and "Traceback" not in captured.err


def test_a_genuine_package_unpacked_by_hand_runs_as_a_folder(fmu_paths, tmp_path, capsys):
    ssp = _padded(fmu_paths, tmp_path / "big.ssp", 0)
    with zipfile.ZipFile(ssp) as archive:
        archive.extractall(tmp_path / "big")
    status = main(["run", str(tmp_path / "big"), "-o", str(tmp_path / "out"), "--no-figures"])
    assert status == 0, capsys.readouterr().err
    assert (tmp_path / "out" / "big.csv").is_file()


def test_a_failure_while_unpacking_leaves_no_file(fmu_paths, tmp_path):
    ssp = tmp_path / "corrupt.ssp"
    export_ssp(predator_prey_system(), ssp, 0.0, 1.0, 0.01)
    data = bytearray(ssp.read_bytes())
    with zipfile.ZipFile(ssp) as archive:
        last = archive.infolist()[-1]
    name = last.filename.encode()
    central = next(i for i in range(len(data) - 46) if data[i:i + 4] == b"PK\x01\x02"
                   and data[i + 46:i + 46 + len(name)] == name)
    struct.pack_into("<I", data, central + 16, last.CRC ^ 1)  # its CRC-32 in the central directory
    ssp.write_bytes(bytes(data))
    workdir = tmp_path / "unpacked"
    with pytest.raises(SSPError, match="cannot unpack"):
        load_ssp(ssp, workdir)
    assert not [p for p in workdir.rglob("*") if p.is_file()]


def _nested_package(folder: Path, depth: int) -> Path:
    folder.mkdir()
    (folder / "resources").mkdir()
    (folder / "resources" / "predator_prey.fmu").write_bytes(fmu_path("predator_prey").read_bytes())
    opening = "".join(f'<ssd:System name="s{k}"><ssd:Elements>' for k in range(1, depth + 1))
    closing = "</ssd:Elements></ssd:System>" * depth
    (folder / "SystemStructure.ssd").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"'
        ' version="1.0" name="deep"><ssd:System name="top"><ssd:Elements>'
        f'{opening}<ssd:Component name="lake" source="resources/predator_prey.fmu"/>{closing}'
        '</ssd:Elements></ssd:System></ssd:SystemStructureDescription>', encoding="utf-8")
    return folder


def test_systems_nested_1000_deep_are_refused(fmu_paths, tmp_path):
    package = _nested_package(tmp_path / "deep", 1000)
    with pytest.raises(SSPError, match=f"nested more than {MAX_SYSTEM_DEPTH} deep.*move the inner"):
        load_ssp(package)


def test_systems_nested_to_the_stated_depth_load(fmu_paths, tmp_path):
    package = _nested_package(tmp_path / "deep", MAX_SYSTEM_DEPTH)
    system, _ = load_ssp(package)
    (name,) = system.instances
    assert name == "/".join(f"s{k}" for k in range(1, MAX_SYSTEM_DEPTH + 1)) + "/lake"


def test_orchestrate_run_refuses_deep_nesting_with_status_2(fmu_paths, tmp_path, capsys):
    package = _nested_package(tmp_path / "deep", 1000)
    ssp = tmp_path / "deep.ssp"
    with zipfile.ZipFile(ssp, "w", zipfile.ZIP_DEFLATED) as archive:
        for file in package.rglob("*"):
            archive.write(file, file.relative_to(package).as_posix())
    status = main(["run", str(ssp), "-o", str(tmp_path / "out"), "--no-figures"])
    captured = capsys.readouterr()
    assert status == 2
    assert "nested more than" in captured.err and "Traceback" not in captured.err
