"""docs/units/*.md are generated from the unit specifications and kept up to date."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from fmus import UNITS

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "unit_docs.py"


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True,
                          timeout=120, cwd=ROOT)


def test_committed_unit_docs_are_up_to_date():
    run = _run("--check")
    assert run.returncode == 0, run.stderr + "\nRegenerate with: python scripts/unit_docs.py"


@pytest.mark.parametrize("name", UNITS)
def test_unit_page_lists_every_variable_with_its_unit(fmu_paths, name):
    """The page agrees with the FMU's modelDescription (what a user of the FMU sees)."""
    from fmpy import read_model_description

    text = (ROOT / "docs" / "units" / f"{name}.md").read_text()
    md = read_model_description(str(fmu_paths[name]))
    rows = {line.split("|")[1].strip().strip("`"): line for line in text.splitlines()
            if line.startswith("| `")}
    assert set(rows) == {v.name for v in md.modelVariables}
    for v in md.modelVariables:
        cells = [c.strip() for c in rows[v.name].split("|")[1:-1]]
        assert cells[1:4] == [v.causality, v.type, v.unit or ""]
    assert "## Parameter sets" in text and "## Model" in text


def test_equations_are_on_the_pages():
    assert "m_A y_A'' = -c_A (y_A - y_R) - d (y_A' - y_R')" in (ROOT / "docs/units/quarter_car.md").read_text()
    assert "x2' = b2 x1 x2 - c2 x2 - v2 u" in (ROOT / "docs/units/predator_prey.md").read_text()


def test_check_detects_a_stale_page(tmp_path):
    assert _run("--out", str(tmp_path)).returncode == 0
    page = tmp_path / "road_profile.md"
    page.write_text(page.read_text().replace("Road height", "Road hight"))
    run = _run("--check", "--out", str(tmp_path))
    assert run.returncode == 1 and "road_profile.md" in run.stderr
