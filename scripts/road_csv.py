#!/usr/bin/env python3
"""Write a road-profile CSV (columns time, y_S, dy_S) for ``fmpy simulate --input-file``.

Examples::

    python scripts/road_csv.py step road.csv                      # report step road
    python scripts/road_csv.py sine road.csv --amplitude 0.05 --frequency 2
    fmpy simulate fmus/quarter_car.fmu --input-file road.csv --stop-time 8

A step is written as two rows with the same time (value before, then after the
jump): fmpy treats a repeated time as an input event, lands a communication point
on it and applies the value after the event.  A sine is sampled on a fine grid
with its exact slope ``dy_S`` (fmpy interpolates linearly between rows).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

#: Header of the CSV; names are the quarter_car inputs.
COLUMNS = ("time", "y_S", "dy_S")


def step_rows(amplitude: float = 0.1, t_start: float = 1.0, t_end: float = 4.0,
              stop_time: float = 8.0) -> list[tuple[float, float, float]]:
    """Rows of a rectangular step road.

    Parameters
    ----------
    amplitude : float
        Height of the step [m].
    t_start, t_end : float
        Times the road steps up and back down [s]; ``0 < t_start < t_end < stop_time``.
    stop_time : float
        Time of the last row [s].

    Returns
    -------
    list of (time [s], y_S [m], dy_S [m/s])
    """
    if not 0.0 < t_start < t_end < stop_time:
        raise ValueError(f"need 0 < t_start < t_end < stop_time, got {t_start}, {t_end}, {stop_time}")
    return [
        (0.0, 0.0, 0.0),
        (t_start, 0.0, 0.0), (t_start, amplitude, 0.0),
        (t_end, amplitude, 0.0), (t_end, 0.0, 0.0),
        (stop_time, 0.0, 0.0),
    ]


def sine_rows(amplitude: float = 0.05, frequency: float = 1.0, t_start: float = 1.0,
              stop_time: float = 8.0, dt: float = 0.001) -> list[tuple[float, float, float]]:
    """Rows of a sine road ``amplitude sin(2 pi frequency (t - t_start))`` from ``t_start``.

    Parameters
    ----------
    amplitude : float
        Amplitude [m].
    frequency : float
        Frequency [Hz].
    t_start : float
        Start of the sine [s]; the road is flat before.
    stop_time : float
        Time of the last row [s].
    dt : float
        Sample interval [s].
    """
    omega = 2.0 * math.pi * frequency
    n = int(round(stop_time / dt))
    rows = []
    for k in range(n + 1):
        t = k * dt
        if t < t_start:
            rows.append((t, 0.0, 0.0))
        else:
            phase = omega * (t - t_start)
            rows.append((t, amplitude * math.sin(phase), amplitude * omega * math.cos(phase)))
    return rows


def write_csv(rows: list[tuple[float, float, float]], path: Path) -> None:
    """Write rows with a header; numbers in shortest round-trip form."""
    lines = [",".join(COLUMNS)] + [",".join(repr(float(v)) for v in row) for row in rows]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("kind", choices=("step", "sine"), help="road shape")
    parser.add_argument("output", type=Path, help="CSV file to write")
    parser.add_argument("--amplitude", type=float, help="step height or sine amplitude [m] "
                        "(default 0.1 for step, 0.05 for sine)")
    parser.add_argument("--t-start", type=float, default=1.0, help="start of the step or sine [s]")
    parser.add_argument("--t-end", type=float, default=4.0, help="end of the step [s]")
    parser.add_argument("--frequency", type=float, default=1.0, help="sine frequency [Hz]")
    parser.add_argument("--dt", type=float, default=0.001, help="sine sample interval [s]")
    parser.add_argument("--stop-time", type=float, default=8.0, help="last row [s]")
    args = parser.parse_args(argv)
    if args.kind == "step":
        amplitude = 0.1 if args.amplitude is None else args.amplitude
        try:
            rows = step_rows(amplitude, args.t_start, args.t_end, args.stop_time)
        except ValueError as error:
            parser.error(str(error))
    else:
        amplitude = 0.05 if args.amplitude is None else args.amplitude
        rows = sine_rows(amplitude, args.frequency, args.t_start, args.stop_time, args.dt)
    write_csv(rows, args.output)
    print(f"{args.output}: {len(rows)} rows ({args.kind} road)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
