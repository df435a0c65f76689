"""Packaging: the master runs on its core dependencies; each heavier part names its extra.

Each check runs in a fresh interpreter in which the optional modules are made
unimportable (``sys.modules[name] = None``), as in an environment where the
extra was not installed.
"""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from orchestrate.extras import EXTRA_MODULES

ROOT = Path(__file__).resolve().parents[2]
OPTIONAL = sorted({module for modules in EXTRA_MODULES.values() for module in modules})
PARTS = {"sweep": "orchestrate.sweep", "explore": "orchestrate.course.explore",
         "analysis": "orchestrate.course.analysis", "ssp": "orchestrate.ssp", "plot": "orchestrate.plotting",
         "notebook": "orchestrate.course.explore.widgets"}


def _python(blocked: list[str], code: str) -> subprocess.CompletedProcess:
    """Run ``code`` in a new interpreter in which the ``blocked`` modules cannot be imported."""
    prelude = "import sys\n" + "".join(f"sys.modules[{m!r}] = None\n" for m in blocked)
    return subprocess.run([sys.executable, "-c", prelude + code], capture_output=True, text=True,
                          cwd=ROOT, timeout=120)


def test_the_master_simulates_with_none_of_the_optional_modules(fmu_paths):
    run = _python(OPTIONAL, (
        "from orchestrate import System, simulate\n"
        "from fmus import fmu_path\n"
        "s = System()\n"
        "s.add('road_profile', fmu_path('road_profile'))\n"
        "s.add('quarter_car', fmu_path('quarter_car'), parameter_set='report')\n"
        "s.connect('road_profile.y_S', 'quarter_car.y_S')\n"
        "r = simulate(s, stop_time=0.01, step_size=1e-3, progress=False)\n"
        "print(len(r.time), r.status)\n"))
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["11", "completed"]


@pytest.mark.parametrize("extra", sorted(PARTS))
def test_a_part_without_its_extra_says_which_extra_to_install(extra):
    module = EXTRA_MODULES[extra][-1]
    run = _python([module], (
        "from orchestrate.extras import MissingExtraError\n"
        "try:\n"
        f"    import {PARTS[extra]}\n"
        "except MissingExtraError as error:\n"
        "    print(error)\n"))
    assert run.returncode == 0, run.stderr
    missing = run.stdout.partition(" needs ")[2].partition(", which")[0].split(", ")
    assert module in missing
    assert f"pip install 'fmu-course[{extra}]'" in run.stdout


def test_every_extra_named_in_errors_is_declared_and_all_holds_them():
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    assert set(EXTRA_MODULES) <= set(extras)
    (everything,) = extras["all"]
    assert set(everything.removeprefix("fmu-course[").removesuffix("]").split(",")) == set(EXTRA_MODULES)


def test_the_command_line_offers_a_missing_extras_commands_and_says_how_to_get_them():
    run = _python(["dask"], (
        "from orchestrate.cli import main\n"
        "sys.exit(main(['sweep', 'quarter_car_step', '--param', 'quarter_car.d=1000:2000:2']))\n"))
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    assert "orchestrate sweep: error: orchestrate.sweep needs dask" in run.stderr
    assert "pip install 'fmu-course[sweep]'" in run.stderr
    listing = _python(["dask"], "from orchestrate.cli import main\nsys.exit(main(['list']))\n")
    assert listing.returncode == 0, listing.stderr
    assert "quarter_car_step" in listing.stdout
