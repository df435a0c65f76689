"""The study's notebooks: stored without outputs, and each runs from a clean kernel
with every one of its checks (the cells' asserts: the tyre's 0.909 offset, the
extinction times 67.9/106.5/273 months, ...) passing and its figures inline."""

from __future__ import annotations

import functools

import nbformat
import pytest

from tests.notebooks.kernel import execute, notebook_paths

NOTEBOOKS = {path.stem: path for path in notebook_paths()}
STUDY = ["quarter_car", "predator_prey", "sweep_fishing_map", "your_own_fmus"]
#: The notebooks that show a single run's Result (the sweep shows its table).
SHOW_A_RESULT = {"quarter_car", "predator_prey", "your_own_fmus"}


@functools.cache
def executed(name: str):
    """The notebook ``name`` run once for this module's tests: (notebook, seconds)."""
    return execute(NOTEBOOKS[name])


def test_the_study_has_its_notebooks():
    assert set(STUDY) <= set(NOTEBOOKS)


@pytest.mark.parametrize("name", sorted(NOTEBOOKS))
def test_a_notebook_is_stored_without_outputs(name):
    notebook = nbformat.read(NOTEBOOKS[name], as_version=4)
    nbformat.validate(notebook)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, cell.source[:60]


def _outputs(notebook, kind: str) -> list:
    return [output for cell in notebook.cells if cell.cell_type == "code"
            for output in cell.outputs if output.output_type == kind]


@pytest.mark.parametrize("name", STUDY)
def test_a_study_notebook_runs_its_checks_and_shows_its_figures(name, fmu_paths):
    notebook, seconds = executed(name)
    print(f"{name}.ipynb ran in {seconds:.1f} s")
    shown = [o for kind in ("display_data", "execute_result") for o in _outputs(notebook, kind)]
    assert any("image/png" in o.data for o in shown), "no figure shown inline"
    if name in SHOW_A_RESULT:
        assert any("orchestrate-result" in o.data.get("text/html", "") for o in shown), \
            "no Result shown as HTML"
    for cell in notebook.cells:
        errors = [o for o in cell.get("outputs", []) if o.output_type == "error"]
        if "raises-exception" in cell.metadata.get("tags", []):
            # a cell meant to fail shows orchestrate's message, not a traceback
            assert len(errors) == 1, cell.source[:60]
            lines = errors[0].traceback
            assert lines[0].startswith(f"{errors[0].ename}: ")
            assert not any("Traceback" in line or "File \"" in line for line in lines)
        else:
            assert errors == [], cell.source[:60]


def test_a_validation_error_in_a_notebook_is_a_list_of_its_problems(fmu_paths):
    notebook, _ = executed("your_own_fmus")
    failed = [cell for cell in notebook.cells if "raises-exception" in cell.metadata.get("tags", [])]
    assert len(failed) == 1
    error, = [o for o in failed[0].outputs if o.output_type == "error"]
    assert error.ename == "ValidationError"
    assert error.traceback[0] == "ValidationError: the system has 4 problem(s):"
    assert len(error.traceback) == 5
    assert all(line.startswith("  - probe.") for line in error.traceback[1:])
