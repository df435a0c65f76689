"""Run an SSP in libcosim (the Open Simulation Platform's C++ engine) through libcosimpy.

libcosim is a fixed-step master that steps every instance on the inputs of the
step's start and then exchanges values: orchestrate's ``jacobi``.  Its clock is
an integer number of nanoseconds, so a step size must be a whole number of
nanoseconds (1e-3 s is 1 000 000 ns).  It applies the SSP's ParameterBindings
(our exported ``.ssv`` files) at initialization.  Values are read from a
time-series observer: the sample of step ``k`` is the value at
``start + k * step``, the same label as orchestrate's row ``k``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import OrchestrateError
from ..references import split_reference
from ..results import Result

#: libcosim's time unit [s].
NANOSECOND = 1e-9


class LibcosimError(OrchestrateError):
    """libcosim could not load or run the SSP."""


def nanoseconds(seconds: float, what: str = "step size") -> int:
    """``seconds`` as an integer number of nanoseconds, the unit of libcosim's clock.

    Parameters
    ----------
    seconds : float
        A time [s].
    what : str
        What the time is, for the error message.

    Raises
    ------
    LibcosimError
        When ``seconds`` is not a whole number of nanoseconds (to 1e-6 ns).
    """
    count = round(seconds / NANOSECOND)
    if abs(count * NANOSECOND - seconds) > 1e-6 * NANOSECOND:
        raise LibcosimError(f"libcosim counts time in whole nanoseconds: the {what} {seconds!r} s is "
                            f"not one; use a multiple of 1e-9 s, e.g. {count * NANOSECOND:.9g}")
    return count


def _samples(observer, slave: int, reference: int, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Time points [ns] and values of the first ``count`` samples of one observed variable."""
    # libcosimpy 0.0.6 drops the last returned sample when the first one is
    # step 0 (it counts step numbers equal to 0 as empty), so steps 0..count-2
    # and the last step are read apart.
    first = observer.time_series_real_samples(slave, reference, 0, count)
    last = observer.time_series_real_samples(slave, reference, count - 1, 1) if count > 1 else ([], [], [])
    times = np.asarray(list(first[0][:count - 1]) + list(last[0]), dtype=np.int64)
    values = np.asarray(list(first[2][:count - 1]) + list(last[2]), dtype=float)
    if len(values) != count:
        raise LibcosimError(f"libcosim recorded {len(values)} samples of slave {slave} variable "
                            f"{reference}, expected {count}")
    return times, values


def run_libcosim(ssp: str | Path, step_size: float, stop_time: float, variables: list[str],
                 start_time: float = 0.0) -> Result:
    """Simulate ``ssp`` with libcosim at a fixed step and record Real ``variables``.

    Parameters
    ----------
    ssp : str or Path
        The SSP package (``.ssp``) or its ``SystemStructure.ssd``.
    step_size : float
        Fixed communication step [s]; a whole number of nanoseconds.
    stop_time : float
        End of the run [s].
    variables : list of str
        ``instance.variable`` Reals to record at every communication point.
    start_time : float, optional
        Start of the run [s]; must be the SSP's DefaultExperiment start (libcosim
        starts there).

    Returns
    -------
    Result
        One row per communication point from ``start_time`` to ``stop_time``.

    Raises
    ------
    LibcosimError
        When the SSP cannot be loaded, a variable is unknown, or a step fails.
    """
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    step = nanoseconds(step_size)
    steps = int(round((stop_time - start_time) / step_size))
    try:
        execution = CosimExecution.from_ssp_file(str(Path(ssp).resolve()), step_size=step)
    except AssertionError as error:
        raise LibcosimError(f"libcosim could not load {ssp}: {error}") from None
    slaves = {info.name.decode(): info.index for info in execution.slave_infos()}
    observer = CosimObserver.create_time_series(buffer_size=steps + 1)
    execution.add_observer(observer)
    targets = []
    for name in variables:
        instance, variable = split_reference(name)
        if instance not in slaves:
            raise LibcosimError(f"{ssp}: no component {instance!r} in libcosim's execution; "
                                f"components: {', '.join(sorted(slaves))}")
        references = {v.name.decode(): v.reference for v in execution.slave_variables(slaves[instance])}
        if variable not in references:
            raise LibcosimError(f"{ssp}: component {instance!r} has no variable {variable!r}")
        observer.start_time_series(slaves[instance], references[variable], CosimVariableType.REAL)
        targets.append((slaves[instance], references[variable]))
    if not execution.step(steps):
        raise LibcosimError(f"libcosim failed stepping {ssp} at t = "
                            f"{execution.status().current_time * NANOSECOND:g} s")
    samples = [_samples(observer, slave, reference, steps + 1) for slave, reference in targets]
    time = start_time + np.arange(steps + 1) * (step * NANOSECOND)
    if samples and samples[0][0][0] != nanoseconds(start_time, "start time"):
        raise LibcosimError(f"libcosim started {ssp} at {samples[0][0][0] * NANOSECOND:g} s (the SSP's "
                            f"DefaultExperiment), not at {start_time:g} s: pass that start time")
    values = np.column_stack([v for _, v in samples]) if samples else np.zeros((steps + 1, 0))
    return Result(time, list(variables), values, info={"tool": "libcosim", "step_size": step_size})
