"""The accuracy of Model Exchange instances on the C test FMUs of ``tests/conformance/cfmu_me``.

::

    python scripts/model_exchange_accuracy.py

Builds ``ball_me``, ``decay_me`` and ``first_order_lag`` into a temporary folder and prints
what ``tests/conformance/test_model_exchange.py`` asserts, measured: the bouncing ball's
impact times against the analytic ones (tolerance 1e-10, its DefaultExperiment's), the
decay's integration error (tolerance 1e-8), the decay's error relative to the tolerance from
1e-4 to 1e-10 (its DefaultExperiment tolerance rewritten), and the coupling error of a Model Exchange
decay fed by, or feeding, a Co-Simulation lag as the step halves, with its ratios.
"""

from __future__ import annotations

import sys
import tempfile
import zipfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from orchestrate import System, simulate  # noqa: E402
from tests.conformance import test_model_exchange as cases  # noqa: E402
from tests.conformance.cfmu.build import build_c_fmu  # noqa: E402
from tests.conformance.cfmu_me.build import build_me_fmu  # noqa: E402
from tests.helpers.analytic import bouncing_ball_height  # noqa: E402

STEPS = (0.1, 0.05, 0.025, 0.0125)


def with_tolerance(fmu: Path, tolerance: float, folder: Path) -> Path:
    """A copy of ``fmu`` whose DefaultExperiment asks for ``tolerance``."""
    target = folder / f"{fmu.stem}_{tolerance:g}.fmu"
    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(target, "w") as copy:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "modelDescription.xml":
                data = data.replace(b'tolerance="1e-8"', f'tolerance="{tolerance:g}"'.encode())
            copy.writestr(item, data)
    return target


def main() -> int:
    folder = Path(tempfile.mkdtemp(prefix="me_accuracy_"))
    c_fmu, me_fmu = (lambda name: build_c_fmu(name, folder)), (lambda name: build_me_fmu(name, folder))
    result = simulate(System().add("ball", me_fmu("ball_me")), stop_time=3.0, step_size=0.01)
    frame = result.to_pandas()
    located = np.unique(frame["ball.t_impact"].to_numpy())[1:]
    expected = np.array([time for time, _ in cases.impacts()])
    height = bouncing_ball_height(frame.index.to_numpy(), cases.H0, cases.G, cases.E, cases.V_MIN)
    print(f"ball_me: {len(located)} impacts ({len(expected)} analytic), largest impact-time error "
          f"{np.max(np.abs(located - expected)):.2g} s, largest height error "
          f"{np.max(np.abs(frame['ball.h'].to_numpy() - height)):.2g} m")
    for step_size in (0.1, 0.01):
        frame = simulate(System().add("d", me_fmu("decay_me"), parameters={"k": 2.0}), stop_time=5.0,
                         step_size=step_size).to_pandas()
        error = np.max(np.abs(frame["d.y"].to_numpy() - np.exp(-2.0 * frame.index.to_numpy())))
        print(f"decay_me alone, step {step_size:g}: largest error {error:.3g} (tolerance 1e-8)")
    for tolerance in (1e-4, 1e-6, 1e-8, 1e-10):
        ratios = []
        for step_size in (0.1, 0.01, 0.001):
            system = System().add("d", with_tolerance(me_fmu("decay_me"), tolerance, folder), parameters={"k": 2.0})
            frame = simulate(system, stop_time=5.0, step_size=step_size).to_pandas()
            error = np.max(np.abs(frame["d.y"].to_numpy() - np.exp(-2.0 * frame.index.to_numpy())))
            ratios.append(f"{error / tolerance:.3f}")
        print(f"decay_me at tolerance {tolerance:g}, steps 0.1 0.01 0.001: error / tolerance {' '.join(ratios)}")
    for label, coupled in (("Co-Simulation lag -> Model Exchange decay", cases._lag_into_decay),
                           ("Model Exchange decay -> Co-Simulation lag", cases._decay_into_lag)):
        for algorithm in ("jacobi", "gauss_seidel"):
            system, output, exact = coupled(c_fmu, me_fmu)
            errors = []
            for step_size in STEPS:
                frame = simulate(system, stop_time=5.0, step_size=step_size, algorithm=algorithm).to_pandas()
                errors.append(np.max(np.abs(frame[output].to_numpy() - exact(frame.index.to_numpy()))))
            ratios = " ".join(f"{a / b:.3f}" for a, b in zip(errors, errors[1:]))
            print(f"{label} ({algorithm}), steps "
                  f"{' '.join(f'{h:g}' for h in STEPS)}: errors {' '.join(f'{e:.4g}' for e in errors)}, "
                  f"ratios {ratios}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
