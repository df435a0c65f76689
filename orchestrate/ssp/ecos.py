"""Run an SSP in the Ecos co-simulation engine: in process (ecospy) or its ``ecos`` command line.

Both return a :class:`~orchestrate.results.Result` with ``instance.variable``
columns, so that trajectories compare directly with orchestrate's.  Ecos is a
fixed-step master that steps every instance on the inputs of the step's start
and then exchanges values: orchestrate's ``jacobi``.

The command line is a non-Python host: it needs libpython preloaded and the
embedded interpreter's paths (:func:`orchestrate.host_env.host_environment`).  Its CSV
writer prints Reals with 6 decimals (``std::to_string``), so trajectories read
from it agree with other tools only to :data:`CSV_RESOLUTION`; the
``linearTransformation`` of Ecos' CsvConfig schema, which could scale values
before printing, is ignored by ecos 0.7.2's CSV writer.
"""

from __future__ import annotations

import csv
import os
import shutil
import stat
import subprocess
from pathlib import Path

import numpy as np

from ..errors import OrchestrateError
from ..host_env import host_environment
from ..references import split_reference
from ..results import Result

#: Largest rounding error of a value in the ``ecos simulate`` CSV (6 decimals).
CSV_RESOLUTION = 5e-7


class EcosError(OrchestrateError):
    """Ecos could not load or run the SSP."""


def _identifier(reference: str) -> str:
    instance, variable = split_reference(reference)
    return f"{instance}::{variable}"


def run_ecos(ssp: str | Path, step_size: float, stop_time: float, variables: list[str],
             start_time: float = 0.0, parameter_set: str | None = "default") -> Result:
    """Simulate ``ssp`` with ecospy (the Ecos C++ engine in this process).

    Parameters
    ----------
    ssp : str or Path
        The SSP package.
    step_size, stop_time, start_time : float
        Fixed step and experiment.
    variables : list of str
        ``instance.variable`` Reals to record at every step.
    parameter_set : str, optional
        ssv:ParameterSet name to apply at initialization (Ecos applies none otherwise).
    """
    from ecospy import EcosLib, EcosSimulation

    EcosLib.set_log_level("warn")
    identifiers = [_identifier(v) for v in variables]
    n = int(round((stop_time - start_time) / step_size))
    times, rows = [], []
    try:
        simulation = EcosSimulation(ssp_path=str(ssp), step_size=step_size)
    except Exception as error:
        raise EcosError(f"ecospy could not load {ssp}: {error}") from None
    try:
        if not simulation.init(start_time, parameter_set):
            raise EcosError(f"ecospy could not initialize {ssp}: {EcosLib.get_last_error()}")
        for k in range(n + 1):
            if k:
                simulation.step()
            times.append(start_time + k * step_size)
            rows.append([simulation.get_real(i) for i in identifiers])
        simulation.terminate()
    finally:
        simulation.free()
    return Result(np.array(times), list(variables), np.array(rows, dtype=float),
                  info={"tool": "ecospy", "step_size": step_size})


def ecos_executable() -> Path | None:
    """The ``ecos`` command line shipped with ecospy (made executable if needed), or None."""
    try:
        import ecospy
    except ImportError:
        return None
    binaries = Path(ecospy.__file__).parent / "binaries"
    path = binaries / ("ecos.exe" if os.name == "nt" else "ecos")
    if not path.is_file():
        found = shutil.which("ecos")
        return Path(found) if found else None
    if os.name != "nt" and not os.access(path, os.X_OK):
        try:
            path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
        except OSError:
            return None
    return path


def _csv_config(variables: list[str], path: Path) -> Path:
    by_instance: dict[str, list[str]] = {}
    for reference in variables:
        instance, variable = split_reference(reference)
        by_instance.setdefault(instance, []).append(variable)
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<ecos:CsvConfig xmlns:ecos="http://github.com/Ecos-platform/libecos/resources/schema/CsvConfig">',
             "  <ecos:components>"]
    for instance, names in by_instance.items():
        lines.append(f'    <ecos:component name="{instance}">')
        for name in names:
            lines.append(f'      <ecos:variable name="{name}"/>')
        lines.append("    </ecos:component>")
    lines += ["  </ecos:components>", "</ecos:CsvConfig>"]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def run_ecos_cli(ssp: str | Path, step_size: float, stop_time: float, variables: list[str],
                 workdir: str | Path, start_time: float = 0.0, parameter_set: str | None = "default",
                 environment: dict[str, str] | None = None, timeout: float = 300.0) -> Result:
    """Simulate ``ssp`` with ``ecos simulate`` (a separate, non-Python process).

    Parameters
    ----------
    workdir : str or Path
        Folder for the CsvConfig and the CSV Ecos writes.
    environment : dict, optional
        Extra environment (default: :func:`orchestrate.host_env.host_environment`).

    Returns
    -------
    Result
        The recorded values at the communication points Ecos wrote.
    """
    executable = ecos_executable()
    if executable is None:
        raise EcosError("the ecos command line was not found (install ecospy)")
    workdir = Path(workdir).resolve()
    workdir.mkdir(parents=True, exist_ok=True)
    if environment is None:
        environment = host_environment()
    config = _csv_config(variables, workdir / "CsvConfig.xml")
    command = [str(executable), "simulate", "--path", str(Path(ssp).resolve()),
               "--stepSize", repr(step_size), "--startTime", repr(start_time),
               "--stopTime", repr(stop_time), "--csvConfig", str(config), "--noParallel",
               "--logLevel", "warn"]
    if parameter_set:
        command += ["--parameterSet", parameter_set]
    before = set(workdir.glob("*.csv"))
    completed = subprocess.run(command, cwd=workdir, env={**os.environ, **environment},
                               capture_output=True, text=True, timeout=timeout)
    written = sorted(set(workdir.glob("*.csv")) - before) or sorted(workdir.glob("*.csv"))
    if completed.returncode != 0 or not written:
        raise EcosError(f"`{' '.join(command)}` failed (exit {completed.returncode}):\n"
                        f"{(completed.stderr or completed.stdout)[-2000:]}")
    return read_ecos_csv(written[-1], variables, step_size, start_time)


def read_ecos_csv(path: Path, variables: list[str], step_size: float, start_time: float = 0.0) -> Result:
    """Read the CSV of ``ecos simulate`` (columns ``instance::variable[REAL]``)."""
    with open(path, newline="", encoding="utf-8") as handle:
        reader = csv.reader(handle, skipinitialspace=True)
        header = [h.strip() for h in next(reader)]
        rows = [r for r in reader if r]
    index = {}
    for reference in variables:
        label = f"{_identifier(reference)}[REAL]"
        if label not in header:
            raise EcosError(f"{path}: no column {label}; columns: {', '.join(header)}")
        index[reference] = header.index(label)
    iterations = np.array([int(r[0]) for r in rows])
    values = np.array([[float(r[index[v]]) for v in variables] for r in rows])
    return Result(start_time + iterations * step_size, list(variables), values,
                  info={"tool": "ecos", "step_size": step_size, "csv": str(path)})
