"""The floor of a step for the benchmarks: a Jacobi loop of FMI 2 calls written in C (floor_loop.c).

:func:`floor_run` compiles ``floor_loop.c`` once per process (the system's C compiler) and
runs it over orchestrate slaves: the same FMI calls as the raw ctypes loop of the
benchmarks, with no Python between them.
"""

from __future__ import annotations

import ctypes
import subprocess
import tempfile
from functools import cache
from pathlib import Path

import numpy as np

from orchestrate.fmu import Slave

SOURCE = Path(__file__).with_name("floor_loop.c")


class Unit(ctypes.Structure):
    """``unit`` of floor_loop.c."""

    _fields_ = [("step", ctypes.c_void_p), ("get", ctypes.c_void_p), ("set", ctypes.c_void_p),
                ("component", ctypes.c_void_p),
                ("output_vrs", ctypes.c_void_p), ("n_outputs", ctypes.c_size_t), ("outputs", ctypes.c_void_p),
                ("input_vrs", ctypes.c_void_p), ("n_inputs", ctypes.c_size_t), ("inputs", ctypes.c_void_p),
                ("sources", ctypes.c_void_p)]


@cache
def library() -> ctypes.CDLL:
    """floor_loop.c compiled (once per process) and loaded."""
    target = Path(tempfile.mkdtemp(prefix="floor_loop_")) / "floor_loop.so"
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", str(SOURCE), "-o", str(target)], check=True)
    dll = ctypes.CDLL(str(target))
    dll.floor_loop.restype = ctypes.c_int
    dll.floor_loop.argtypes = [ctypes.POINTER(Unit), ctypes.c_int, ctypes.c_int, ctypes.c_double,
                               ctypes.c_void_p, ctypes.c_int]
    return dll


def _address(function) -> int:
    return ctypes.cast(function, ctypes.c_void_p).value


def floor_run(units: list[tuple[Slave, list[str], list[tuple[str, Slave, str]]]], steps: int,
              h: float) -> np.ndarray:
    """Step initialized FMI 2 slaves ``steps`` times by ``h`` [s] from 0 in C; the rows recorded.

    Parameters
    ----------
    units : list of (Slave, outputs, inputs)
        In exchange order (sources first): each slave, the names of its Real outputs read after
        every step, and its Real inputs as (input, source slave, source output); a source
        output must be among its slave's outputs.
    steps : int
        Steps to take.
    h : float
        Communication step [s].

    Returns
    -------
    numpy.ndarray
        ``steps + 1`` rows: time, then every unit's outputs (row 0 is left empty).
    """
    keep, table = [], []
    channels = {}
    for slave, outputs, _ in units:
        channels[slave.name] = slave.channel(outputs, "Real", "get")
    for slave, outputs, inputs in units:
        get = channels[slave.name]
        put = slave.channel([name for name, _, _ in inputs], "Real", "set") if inputs else None
        sources = (ctypes.c_void_p * max(1, len(inputs)))(*[
            ctypes.addressof(channels[source.name].values) + 8 * channels[source.name].names.index(output)
            for _, source, output in inputs])
        keep += [get, put, sources]
        table.append(Unit(step=_address(slave.dll.fmi2DoStep), get=_address(slave.dll.fmi2GetReal),
                          set=_address(slave.dll.fmi2SetReal), component=slave.component,
                          output_vrs=ctypes.addressof(get.vrs), n_outputs=get.size,
                          outputs=ctypes.addressof(get.values),
                          input_vrs=ctypes.addressof(put.vrs) if put else None,
                          n_inputs=put.size if put else 0,
                          inputs=ctypes.addressof(put.values) if put else None,
                          sources=ctypes.addressof(sources)))
    width = 1 + sum(len(outputs) for _, outputs, _ in units)
    rows = np.zeros((steps + 1, width))
    array = (Unit * len(table))(*table)
    if library().floor_loop(array, len(table), steps, h, rows.ctypes.data, width):
        raise RuntimeError("an FMI call of the floor loop failed")
    return rows
