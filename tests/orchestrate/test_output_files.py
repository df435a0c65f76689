"""Result files: permissions from the umask, no debris from killed runs, errors that name the file.

Killed writers and a full disk are real here: a child process is killed with
SIGKILL while it writes, and a file-size limit (RLIMIT_FSIZE) makes the
operating system refuse the write exactly as a full disk does.
"""

from __future__ import annotations

import os
import resource
import signal
import stat
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from orchestrate import cli
from orchestrate.files import STALE_AFTER, atomic_path
from orchestrate.results import Result


def _result() -> Result:
    t = np.linspace(0.0, 1.0, 11)
    return Result(t, ["m.x"], np.sin(t)[:, None], {"m.x": "m"})


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_result_files_get_the_permissions_the_umask_allows(tmp_path, umask):
    old = os.umask(umask)
    try:
        path = _result().to_csv(tmp_path / "r.csv")
    finally:
        os.umask(old)
    for written in (path, path.with_suffix(".json")):
        assert stat.S_IMODE(written.stat().st_mode) == 0o666 & ~umask


def _partials(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if ".partial" in p.name)


def test_a_killed_writer_leaves_no_final_file_and_the_next_write_removes_its_debris(tmp_path):
    target = tmp_path / "r.csv"
    writer = subprocess.Popen([sys.executable, "-c", textwrap.dedent(f"""
        import time
        from orchestrate.files import atomic_path
        with atomic_path({str(target)!r}) as tmp:
            tmp.write_text("time\\n0\\n")
            print("writing", flush=True)
            time.sleep(60)
        """)], stdout=subprocess.PIPE, text=True)
    try:
        assert writer.stdout.readline().strip() == "writing"
        os.kill(writer.pid, signal.SIGKILL)
    finally:
        writer.wait(timeout=30)
    left = _partials(tmp_path)
    assert len(left) == 1 and str(writer.pid) in left[0]
    assert not target.exists()

    _result().to_csv(target)
    assert _partials(tmp_path) == []
    assert Result.read_csv(target)["m.x"] == pytest.approx(np.sin(np.linspace(0, 1, 11)))


def test_temporary_files_of_running_writers_and_of_other_targets_are_kept(tmp_path):
    live = tmp_path / f".r.csv.{os.getpid()}.0123abcd.partial.csv"   # this process: running
    other = tmp_path / ".s.csv.1.0123abcd.partial.csv"                # another target
    young = tmp_path / ".r.csv.k3j2h1g0.partial.csv"                  # no pid, recent
    old = tmp_path / ".r.csv.a1b2c3d4.partial.csv"                    # no pid, old
    for path in (live, other, young, old):
        path.write_text("x")
    long_ago = time.time() - 2 * STALE_AFTER
    os.utime(old, (long_ago, long_ago))
    with atomic_path(tmp_path / "r.csv") as tmp:
        tmp.write_text("done")
    assert sorted(_partials(tmp_path)) == sorted([live.name, other.name, young.name])


def _limited_file_size(limit: int):
    def apply() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # the write fails instead of killing
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


def test_a_full_disk_names_the_file_and_leaves_nothing_half_written(fmu_paths, tmp_path):
    out = tmp_path / "out"
    # 500 kB: room for the extracted FMUs (< 400 kB each), not for the 1 MB result
    run = subprocess.run([sys.executable, "-m", "orchestrate.cli", "run", "quarter_car_step",
                          "-o", str(out), "--no-figures"], capture_output=True, text=True,
                         preexec_fn=_limited_file_size(500_000), timeout=300)
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    assert str(out / "quarter_car_step.csv") in run.stderr
    assert "-o" in run.stderr  # the fix: write elsewhere
    assert list(out.iterdir()) == []


def test_an_empty_output_path_is_refused_before_anything_runs(fmu_paths, tmp_path, monkeypatch,
                                                              capsys):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as stop:
        cli.main(["run", "quarter_car_step", "-o", "", "--no-figures"])
    assert stop.value.code == 2
    assert "output path is empty" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_an_old_temporary_file_whose_process_id_runs_again_is_removed(tmp_path):
    # process ids are reused: pid 1 always runs, the file was left a day and more ago
    reused = tmp_path / ".r.csv.1.0123abcd.partial.csv"
    recent = tmp_path / f".r.csv.{os.getpid()}.4567abcd.partial.csv"
    for path in (reused, recent):
        path.write_text("x")
    long_ago = time.time() - 2 * STALE_AFTER
    os.utime(reused, (long_ago, long_ago))
    with atomic_path(tmp_path / "r.csv") as tmp:
        tmp.write_text("done")
    assert _partials(tmp_path) == [recent.name]
