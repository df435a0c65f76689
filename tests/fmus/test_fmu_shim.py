"""The Linux front end of the pythonfmu binary (fmus/shim): statuses, messages, fatal errors."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest

from fmus.build import RUNTIME_DIR, build_unit
from orchestrate import FMUError, System, simulate

FMI_ERROR = 3


def test_a_refused_parameter_is_fmi2error_and_its_message_arrives_with_logging_off(fmu_paths, capfd):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    path = str(fmu_paths["quarter_car"])
    description = read_model_description(path)
    vr = {v.name: v.valueReference for v in description.modelVariables}
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=extract(path),
                    modelIdentifier="quarter_car", instanceName="car")
    fmu.instantiate(loggingOn=False)  # fmpy's default logger prints to stdout
    fmu.setupExperiment(startTime=0.0)
    fmu.setReal([vr["c_A"]], [0.0])
    fmu.enterInitializationMode()
    assert fmu.dll.fmi2ExitInitializationMode(fmu.component) == FMI_ERROR
    assert fmu.dll.fmi2DoStep(fmu.component, 0.0, 0.01, 1) == FMI_ERROR
    fmu.dll.fmi2FreeInstance(fmu.component)
    printed = capfd.readouterr().out
    assert "parameter c_A = 0.0 N/m" in printed and "> 0 N/m" in printed
    assert "cannot step, initialization was refused" in printed


def test_percent_signs_in_messages_arrive_intact(fmu_paths, tmp_path):
    missing = tmp_path / "road 50%_grade %s.csv"
    system = System().add("road_profile", fmu_paths["road_profile"],
                          parameters={"kind": "table", "table_file": str(missing)})
    with pytest.raises(FMUError) as caught:
        simulate(system, stop_time=1.0, step_size=0.1, progress=False)
    assert caught.value.call == "fmi2ExitInitializationMode" and caught.value.status == "error"
    assert any(str(missing) in m.message for m in caught.value.messages)


def test_an_instance_can_be_freed_after_a_fatal_error(tmp_path):
    """A Python exception inside the FMU is fmi2Fatal; freeing the instance must not crash."""
    runtime = tmp_path / "runtime"
    shutil.copytree(RUNTIME_DIR, runtime, ignore=shutil.ignore_patterns("__pycache__"))
    source = (runtime / "fmi_slave.py").read_text()
    anchor = "        try:\n            ok = self.model.step(current_time, step_size)"
    assert source.count(anchor) == 1
    (runtime / "fmi_slave.py").write_text(
        source.replace(anchor, "        raise RuntimeError('boom')\n" + anchor))
    fmu = build_unit("fishing_input", tmp_path / "out", runtime_dir=runtime).path
    script = f"""
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
d = read_model_description({str(fmu)!r})
s = FMU2Slave(guid=d.guid, unzipDirectory=extract({str(fmu)!r}), modelIdentifier=d.coSimulation.modelIdentifier)
s.instantiate()
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
s.exitInitializationMode()
print("step status", s.dll.fmi2DoStep(s.component, 0.0, 0.1, 1))
print("after fatal", s.dll.fmi2GetReal.__name__, s.dll.fmi2Terminate(s.component))
s.dll.fmi2FreeInstance(s.component)
print("freed")
"""
    completed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                               timeout=120)
    assert completed.returncode == 0, completed.stderr[-2000:]
    assert "step status 4" in completed.stdout  # fmi2Fatal
    assert "boom" in completed.stdout  # with the exception's message
    assert "after fatal fmi2GetReal 4" in completed.stdout  # refuses further calls
    assert "freed" in completed.stdout
