"""A `dask scheduler` and `dask worker` processes started by hand, as on a cluster."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

DASK = str(Path(sys.executable).with_name("dask"))


class DaskProcesses:
    """Scheduler and workers on loopback, each a process logging into ``folder``."""

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        self.processes: list[subprocess.Popen] = []
        self.logs = []
        scheduler_file = self.folder / "scheduler.json"
        self._start("scheduler", [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                  "--no-dashboard", "--scheduler-file", str(scheduler_file)])
        deadline = time.monotonic() + 30
        while not scheduler_file.exists() or not scheduler_file.read_text().strip():
            assert time.monotonic() < deadline, "dask scheduler did not start: " + self.log("scheduler")
            time.sleep(0.1)
        time.sleep(0.2)
        self.address = json.loads(scheduler_file.read_text())["address"]

    def _start(self, name: str, argv: list[str], cwd: Path | None = None) -> subprocess.Popen:
        log = open(self.folder / f"{name}.log", "w")
        self.logs.append(log)
        process = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT,
                                   cwd=str(cwd) if cwd else None)
        self.processes.append(process)
        return process

    def log(self, name: str) -> str:
        return (self.folder / f"{name}.log").read_text()

    def worker(self, name: str, prefix: tuple[str, ...] = (), cwd: Path | None = None,
               nanny: bool = True) -> subprocess.Popen:
        """Start `dask worker` (1 thread) named ``name``, behind the command ``prefix``."""
        argv = [*prefix, DASK, "worker", self.address, "--host", "127.0.0.1", "--nthreads", "1",
                "--nworkers", "1", "--no-dashboard", "--death-timeout", "30", "--name", name]
        if not nanny:
            argv.append("--no-nanny")
        return self._start(name, argv, cwd)

    def wait_for_workers(self, count: int, timeout: float = 60) -> None:
        from distributed import Client

        with Client(self.address, timeout="20s") as client:
            try:
                client.wait_for_workers(count, timeout=timeout)
            except TimeoutError:
                logs = {p.name: p.read_text()[-1500:] for p in self.folder.glob("*.log")}
                raise AssertionError(f"{count} Dask workers did not start: {logs}") from None

    def stop(self) -> None:
        for process in reversed(self.processes):
            process.terminate()
        for process in self.processes:
            try:
                process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                process.kill()
        for log in self.logs:
            log.close()
