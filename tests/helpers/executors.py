"""Every run made twice: by the compiled executor and by the Python one, compared bit for bit.

:func:`twin_runs` patches :class:`orchestrate.execution.Execution` so that a run the
compiled executor took (``execution.compiled``) is made again, from the same arguments
but with instances of its own (no ``slave_pool``), by the Python executor (the reference), and the two must agree exactly: the same
exception (type and message) or none, and the same result (times, values, columns,
units, status, message and run information but the wall time), compared as bytes, and
the same warnings (those of the compiled run reach the test, the reference's do not).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator

import numpy as np

from orchestrate.execution import Execution
from orchestrate.results import Result


def assert_same_result(result: Result | None, reference: Result | None) -> None:
    """Assert that two results (or two missing results) are the same bit for bit."""
    assert (result is None) == (reference is None)
    if result is None:
        return
    assert result.columns == reference.columns
    assert result.time.tobytes() == reference.time.tobytes(), "the times differ"
    values, expected = np.ascontiguousarray(result.values), np.ascontiguousarray(reference.values)
    assert values.shape == expected.shape
    if values.tobytes() != expected.tobytes():
        rows, columns = np.nonzero(values.view(np.uint64) != expected.view(np.uint64))
        raise AssertionError(f"{len(rows)} values differ, the first {result.columns[columns[0]]} "
                             f"at t = {result.time[rows[0]]!r}: {values[rows[0], columns[0]]!r} "
                             f"against {expected[rows[0], columns[0]]!r}")
    assert (result.units, result.status, result.message) == (
        reference.units, reference.status, reference.message)
    info, expected_info = dict(result.info), dict(reference.info)
    info.pop("wall_time_s"), expected_info.pop("wall_time_s")
    assert info == expected_info, {k: (info.get(k), expected_info.get(k)) for k in {*info, *expected_info}
                                   if info.get(k) != expected_info.get(k)}


def twin_runs(monkeypatch) -> Iterator[list[Execution]]:
    """Patch Execution for the twin runs (see the module docstring); yield the compiled runs made."""
    original_init, original_run = Execution.__init__, Execution.run
    compiled_runs: list[Execution] = []

    def init(self, *args, **kwargs):
        original_init(self, *args, **kwargs)
        self._twin_arguments = (args, kwargs)

    def run(self):
        result, error, told = _outcome_of(self)
        if self.compiled:
            compiled_runs.append(self)
            args, kwargs = self._twin_arguments
            reference = Execution.__new__(Execution)
            with warnings.catch_warnings():  # those of the set-up: told by the compiled run's
                warnings.simplefilter("ignore")
                # fresh instances: a pooled run must equal one of its own (and the pool's counts
                # stay those of the test's runs)
                original_init(reference, *args, **{**kwargs, "executor": "python", "slave_pool": None})
            expected, expected_error, expected_told = _outcome_of(reference)
            assert type(error) is type(expected_error), (error, expected_error)
            assert str(error) == str(expected_error)
            assert_same_result(result, expected)
            assert [(w.category, str(w.message)) for w in told] == [
                (w.category, str(w.message)) for w in expected_told]
        for w in told:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        if error is not None:
            raise error
        return result

    def _outcome_of(execution):
        with warnings.catch_warnings(record=True) as told:  # each run's "once" starts afresh
            try:
                return original_run(execution), None, told
            except Exception as error:  # compared with the reference's, then raised again
                return getattr(error, "result", None), error, told

    monkeypatch.setattr(Execution, "__init__", init)
    monkeypatch.setattr(Execution, "run", run)
    yield compiled_runs
