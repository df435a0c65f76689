"""Run orchestrate on OMSimulator's test SSPs and compare with the values its tests document.

Usage::

    python scripts/omsimulator_ssps.py RESOURCES_DIR

``RESOURCES_DIR`` is ``testsuite/tests/resources`` of an OMSimulator checkout (its test
SSPs are folders that its build zips into ``<folder>.ssp``; this script zips them the same
way into a temporary folder).  Each is imported with :func:`orchestrate.ssp.load_ssp` and
run over its DefaultExperiment; the step size comes from OMSimulator's own annotation
(``oms:FixedStepMaster stepSize``, which orchestrate does not read) when the SSP states
none.  Where OMSimulator's tests print values (``testsuite/tests/**/*.py``, and before the
Lua API was removed ``testsuite/simulation/*.lua``), :data:`DOCUMENTED` holds them and the
table gives the largest difference.  Prints one Markdown table row per case.
"""

from __future__ import annotations

import sys
import tempfile
import warnings
import zipfile
from pathlib import Path
from xml.etree.ElementTree import parse

from orchestrate import OrchestrateError, simulate
from orchestrate.fmu import FMUFile
from orchestrate.ssp import SSPWarning, load_ssp

OMS = "{https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd}"

#: Values OMSimulator's tests print: case -> (test file, {"instance.variable": (when, value)}),
#: ``when`` "start" (the value the instance starts with) or "end" (after the run).  The
#: import_export_parameters tests first set ``Input_cref = -3.7`` (it feeds addP.u1):
#: :data:`OVERRIDES` does the same.
DOCUMENTED = {
    "LinearTransformation": ("simulation/LinearTransformation1.py",
                             {"Gain1.y": ("end", 0.0), "Add1.u1": ("end", 3.0)}),
    "LinearTransformation3": ("simulation/LinearTransformation3.py",
                              {"Gain1.k": ("start", 13.0), "Gain1.u": ("start", 14.0),
                               "Gain1.y": ("end", 182.0), "Add1.u1": ("end", 182.0)}),
    **{f"import_export_parameters{k}": (f"simulation/import_export_parameters{k}.lua (removed in 3420839f)",
                                        {"addP.k1": ("start", 30.0), "addP.k2": ("start", -1.0),
                                         "addI.k2": ("start", 20.0), "addI.k3": ("start", 1.0),
                                         "addP.y": ("first", -111.0)})
       for k in (1, 2, 3)},
    "toplevelparameter1": ("simulation/toplevelparameter1.lua (removed in 3420839f)",
                           {"addP.k1": ("start", -200.0), "addP.k2": ("start", -300.0)}),
    "toplevelparameter2": ("simulation/toplevelparameter2.lua (removed in 3420839f)",
                           {"addP.k1": ("start", -200.0), "addP.k2": ("start", -400.0)}),
}
OVERRIDES = {f"import_export_parameters{k}": {"addP": {"u1": -3.7}} for k in (1, 2, 3)}


def oms_step_size(ssd: Path) -> float | None:
    """The ``stepSize`` of OMSimulator's FixedStepMaster annotation, if any."""
    for element in parse(ssd).iter(f"{OMS}FixedStepMaster"):
        if element.get("stepSize"):
            return float(element.get("stepSize"))
    return None


def pack(folder: Path, target: Path) -> Path:
    """Zip an SSP folder as OMSimulator's build does."""
    with zipfile.ZipFile(target, "w") as archive:
        for file in sorted(folder.rglob("*")):
            if file.is_file():
                archive.write(file, file.relative_to(folder).as_posix())
    return target


def start_value(system, reference: str) -> object:
    """The value an instance starts with: its bound start value, else its FMU's start."""
    instance, _, variable = reference.partition(".")
    spec = system.instances[instance]
    if variable in spec.parameters:
        return spec.parameters[variable]
    return float(FMUFile.open(spec.path).variables[variable].start)


def run_case(folder: Path, workdir: Path) -> tuple[str, str, str, str]:
    """(version, status, comparison, remark) of one case."""
    ssd = folder / "SystemStructure.ssd"
    version = parse(ssd).getroot().get("version", "?")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            system, info = load_ssp(pack(folder, workdir / f"{folder.name}.ssp"), workdir=workdir / folder.name)
            for instance, values in OVERRIDES.get(folder.name, {}).items():
                system.instances[instance].parameters.update(values)
            experiment = info.experiment
            step = experiment.step_size or oms_step_size(ssd)
            documented = DOCUMENTED.get(folder.name, (None, {}))[1]
            recorded = sorted({ref for ref, (when, _) in documented.items() if when != "start"})
            result = simulate(system, experiment, step_size=step, progress=False,
                              variables=recorded or None)
        except OrchestrateError as error:
            return version, "refused", "-", str(error).replace("|", "\\|").replace("\n", " ")
    warned = sum(issubclass(w.category, SSPWarning) for w in caught)
    remark = f"{len(result.time)} rows to t = {result.time[-1]:g}" + (f" (h = {step:g})" if step else "") + \
        (f"; {warned} import warnings" if warned else "")
    if not documented:
        return version, "runs", "no values documented", remark
    errors = []
    for reference, (when, expected) in documented.items():
        if when == "start":
            ours = start_value(system, reference)
        else:
            ours = result[reference][0 if when == "first" else -1]
        errors.append(abs(float(ours) - expected))
    return version, "runs", f"max abs difference {max(errors):.3g} on {len(errors)} values", remark


def main(resources: Path) -> None:
    print("| case | SSP | orchestrate | vs OMSimulator's documented values | remark |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory(prefix="oms_ssps_") as temp:
        for ssd in sorted(resources.glob("*/SystemStructure.ssd")):
            version, status, comparison, remark = run_case(ssd.parent, Path(temp))
            source = DOCUMENTED.get(ssd.parent.name, ("",))[0]
            comparison += f" ({source})" if source else ""
            print(f"| {ssd.parent.name} | {version} | {status} | {comparison} | {remark} |")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
