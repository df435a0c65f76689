"""A result file replaces only a regular file: devices, FIFOs, sockets and folders are refused."""

from __future__ import annotations

import os
import socket
import stat

import numpy as np
import pytest

from orchestrate import cli
from orchestrate.files import NotARegularFileError, atomic_path
from orchestrate.results import Result

needs_root = pytest.mark.skipif(os.geteuid() != 0, reason="mknod needs root")


def _result() -> Result:
    t = np.linspace(0.0, 1.0, 11)
    return Result(t, ["m.x"], np.sin(t)[:, None], {"m.x": "m"})


def _device(path):
    os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 7))  # /dev/full's numbers


@needs_root
def test_the_cli_refuses_a_device_node_before_running(fmu_paths, tmp_path, capsys):
    out = tmp_path / "D"
    out.mkdir()
    _device(out / "quarter_car_step.csv")
    status = cli.main(["run", "quarter_car_step", "--no-figures", "-o", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    assert f"{out / 'quarter_car_step.csv'}: it is a character device, not a regular file" in err
    assert stat.S_ISCHR(os.stat(out / "quarter_car_step.csv").st_mode)  # left as it was
    assert sorted(p.name for p in out.iterdir()) == ["quarter_car_step.csv"]  # no debris


def test_a_fifo_is_not_replaced(tmp_path):
    os.mkfifo(tmp_path / "r.csv")
    with pytest.raises(NotARegularFileError, match="a FIFO"):
        _result().to_csv(tmp_path / "r.csv")
    assert stat.S_ISFIFO(os.stat(tmp_path / "r.csv").st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]


def test_a_socket_and_a_folder_are_not_replaced(tmp_path):
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(str(tmp_path / "s.csv"))
    (tmp_path / "d.csv").mkdir()
    try:
        for name, kind in (("s.csv", "a socket"), ("d.csv", "a directory")):
            with pytest.raises(NotARegularFileError, match=kind) as refused:
                with atomic_path(tmp_path / name) as tmp:
                    tmp.write_text("x")
            assert refused.value.filename == str(tmp_path / name)
    finally:
        sock.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.csv", "s.csv"]


def test_a_target_that_becomes_a_fifo_while_written_is_not_replaced(tmp_path):
    with pytest.raises(NotARegularFileError):
        with atomic_path(tmp_path / "r.csv") as tmp:
            tmp.write_text("x")
            os.mkfifo(tmp_path / "r.csv")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]


def test_a_regular_file_and_a_link_to_one_are_replaced(tmp_path):
    (tmp_path / "old.csv").write_text("old")
    os.symlink(tmp_path / "old.csv", tmp_path / "link.csv")
    for name in ("old.csv", "link.csv"):
        with atomic_path(tmp_path / name) as tmp:
            tmp.write_text("new")
        assert (tmp_path / name).read_text() == "new"
