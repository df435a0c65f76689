"""Does every Dask worker have the Python a sweep's runs need?  Asked once, before any run.

:func:`worker_environment` runs on each worker.  It is sent by value (cloudpickle),
so it runs even where ``orchestrate`` cannot be imported, and it uses the standard
library only.  :func:`check_workers` compares each worker's answer with this
process and names every worker that lacks something, with the fix.
"""

from __future__ import annotations

import sys

#: Installed distributions whose versions must match the client's.
DISTRIBUTIONS = ("fmu-course", "fmpy")


def worker_environment() -> dict:
    """This interpreter: version, executable, versions of :data:`DISTRIBUTIONS`, import error."""
    import importlib
    import importlib.metadata
    import platform
    import sys as system

    versions = {}
    for name in DISTRIBUTIONS:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    try:
        importlib.import_module("orchestrate.sweep.runs")  # what every run of a sweep needs
        missing = ""
    except Exception as error:  # whatever keeps the runs from starting
        missing = f"{type(error).__name__}: {error}"
    return {"python": ".".join(platform.python_version_tuple()[:2]), "executable": system.executable,
            "versions": versions, "import_error": missing}


def environment_problems(mine: dict, theirs: dict) -> list[str]:
    """What a worker's environment ``theirs`` lacks against the client's ``mine``."""
    problems = []
    if theirs["import_error"]:
        problems.append(f"cannot import orchestrate ({theirs['import_error']})")
    if theirs["python"] != mine["python"]:
        problems.append(f"runs Python {theirs['python']}, the client {mine['python']}")
    for name in DISTRIBUTIONS:
        if theirs["versions"].get(name) != mine["versions"].get(name):
            problems.append(f"has {name} {theirs['versions'].get(name) or 'not installed'}, "
                            f"the client {mine['versions'].get(name) or 'not installed'}")
    return problems


def check_workers(client) -> None:
    """Raise SweepError naming every worker whose environment cannot run the sweep.

    A worker that ends (or fails) while it is asked is named too, with what to do.
    """
    import cloudpickle

    from .store import SweepError

    workers = client.scheduler_info().get("workers", {})
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    try:
        answers = client.run(worker_environment, on_error="return")
    except Exception as error:  # the scheduler itself, not one worker
        raise SweepError(f"the Dask scheduler failed while asking its workers what they have "
                         f"installed ({type(error).__name__}: {error}): check that it is running "
                         "and start the sweep again") from None
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    mine = worker_environment()
    lacking, ended = [], []
    for address, theirs in sorted(answers.items()):
        name = workers.get(address, {}).get("name", address)
        if isinstance(theirs, BaseException):
            ended.append(f"worker {name} ({address}) ended while it was asked what it has installed "
                         f"({type(theirs).__name__}: {theirs})")
            continue
        problems = environment_problems(mine, theirs)
        if problems:
            lacking.append(f"worker {name} ({address}, {theirs['executable']}): "
                           + ", ".join(problems))
    if ended:
        raise SweepError("; ".join(ended) + ": restart it (or take it out of the cluster) and start "
                         "the sweep again")
    if lacking:
        raise SweepError("Dask workers cannot run this sweep: " + "; ".join(lacking)
                         + ". Install the same version of this project in each worker's Python "
                           "(pip install 'fmu-course[sweep]==" + str(mine["versions"]["fmu-course"])
                         + "') and restart the workers")
