"""Source-code FMUs: refused with the way to compile them, compiled when asked, once per content.

The FMU is the C first-order lag packed as an FMI 2.0 source-code FMU at test time
(``cfmu/build.py``'s ``build_source_fmu``: ``sources/`` and ``<SourceFiles>``, no
binary).  Compiled by orchestrate (fmpy's CMake settings, CMake, the C compiler), it
must follow the lag's exact solution as the FMU compiled by the test suite does.
"""

from __future__ import annotations

import hashlib

import numpy as np
import pytest

from orchestrate import System, ValidationError, simulate
from orchestrate.ssp import export_ssp
from tests.helpers.cli import orchestrate

from .cfmu.build import build_source_fmu

T, X0, U = 0.5, 2.0, -1.0


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty cache of compiled FMUs, for this test and the commands it runs."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("ORCHESTRATE_COMPILE_CACHE", str(folder))
    return folder


@pytest.fixture
def source_fmu(tmp_path):
    return build_source_fmu("first_order_lag", tmp_path / "fmus", stem="lag_sources")


def _lag(path, **options) -> System:
    return System().add("lag", path, {"T": T, "x0": X0, "u": U}, **options)


def test_a_source_fmu_is_refused_saying_how_to_compile_it(source_fmu, cache):
    with pytest.raises(ValidationError) as caught:
        simulate(_lag(source_fmu), stop_time=1.0, step_size=0.1, progress=False)
    (problem,) = caught.value.problems
    assert problem.message == (
        "lag_sources.fmu has no binary for this platform (binaries/linux64/first_order_lag.so is "
        "missing; it holds source code only): compile its sources: System.add(..., compile=True) "
        "or orchestrate run --compile; or export the FMU for linux64")
    assert not cache.exists()


def test_compiled_it_runs_as_the_binary_fmu_does(source_fmu, cache, c_fmu):
    result = simulate(_lag(source_fmu, compile=True), stop_time=2.0, step_size=0.1, progress=False)
    exact = U + (X0 - U) * np.exp(-result.time / T)
    assert np.max(np.abs(result["lag.y"] - exact)) < 1e-14
    binary = simulate(_lag(c_fmu("first_order_lag")), stop_time=2.0, step_size=0.1, progress=False)
    assert np.max(np.abs(result["lag.y"] - binary["lag.y"])) < 1e-15
    assert result.info["instances"] == {"lag": str(source_fmu)}


def test_it_is_compiled_once_into_a_cache_keyed_by_its_sha256(source_fmu, cache):
    simulate(_lag(source_fmu, compile=True), stop_time=1.0, step_size=0.5, progress=False)
    (kept,) = cache.glob("*/*.fmu")
    assert kept.parent.name == hashlib.sha256(source_fmu.read_bytes()).hexdigest()
    assert kept.name == source_fmu.name
    built = kept.stat().st_mtime_ns
    simulate(_lag(source_fmu, compile=True), stop_time=1.0, step_size=0.5, progress=False)
    assert list(cache.glob("*/*.fmu")) == [kept] and kept.stat().st_mtime_ns == built


def test_sources_that_do_not_compile_are_one_problem(tmp_path, cache):
    broken = build_source_fmu("first_order_lag", tmp_path, stem="broken", broken=True)
    problems = _lag(broken, compile=True).validate()
    (problem,) = problems
    assert problem.message.startswith("broken.fmu: compiling its sources failed: ")
    assert "\n" not in problem.message and not list(cache.glob("*/*.fmu"))


def test_orchestrate_run_refuses_then_compiles_with_the_flag(source_fmu, cache, tmp_path):
    ssp = export_ssp(_lag(source_fmu), tmp_path / "lag.ssp", stop_time=1.0, step_size=0.5)
    refused = orchestrate("run", str(ssp), "-o", str(tmp_path / "out"))
    assert refused.returncode == 2
    heading, problem = refused.stderr.strip().splitlines()  # a ValidationError lists its problems
    assert heading == "orchestrate run: error: the system has 1 problem(s):"
    assert problem.startswith("  - lag: lag_sources.fmu has no binary") and "run --compile" in problem
    done = orchestrate("run", str(ssp), "-o", str(tmp_path / "out"), "--compile")
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "out" / "lag.csv").is_file()
