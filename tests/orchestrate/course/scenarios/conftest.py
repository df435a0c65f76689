"""The session's scenario runs, shared by the result and figure tests of this folder."""

from __future__ import annotations

import pytest

from orchestrate.course.scenarios import run_scenario, scenarios


@pytest.fixture(scope="session")
def exported(fmu_paths, tmp_path_factory) -> dict:
    """Every scenario run once with run_scenario into one folder: {"dir", "runs"}."""
    directory = tmp_path_factory.mktemp("scenario_results")
    runs = {sid: run_scenario(sid, directory, progress=False) for sid in scenarios()}
    return {"dir": directory, "runs": runs}
