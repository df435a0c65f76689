"""The Experiment value: defaults from the FMUs, its checks, its time unit and who holds it."""

from __future__ import annotations

import json
import re
from pathlib import Path

import matplotlib.pyplot as plt
import pytest
from fmpy import read_model_description

from orchestrate import System, simulate
from orchestrate.errors import OrchestrateError
from orchestrate.execution import Execution
from orchestrate.experiment import Experiment, time_unit_of
from orchestrate.fmu import FMUFile
from orchestrate.results import Result
from orchestrate.case import Case
from orchestrate.ssp import export_ssp, load_ssp
from orchestrate.sweep import BaseCase
from tests.helpers.archives import edited_copy
from tests.helpers.ssp import predator_prey_system


def _counting_time_in(fmu: Path, unit: str, target: Path) -> Path:
    """A copy of one of our FMUs whose independent variable ``time`` is declared in ``unit``."""
    def declare(data: bytes) -> bytes:
        text, count = re.subn(r'(<ScalarVariable name="time"[^>]*causality="independent"'
                              r'[^>]*>\s*<Real unit=")[^"]*"', rf'\g<1>{unit}"', data.decode())
        assert count == 1
        if f'<Unit name="{unit}">' not in text:
            text = text.replace("<UnitDefinitions>", f'<UnitDefinitions>\n\t\t<Unit name="{unit}"/>', 1)
        return text.encode()

    return edited_copy(fmu, target, "modelDescription.xml", declare)


def _alone(path: Path, name: str = "unit") -> System:
    system = System()
    system.add(name, path)
    return system


def test_defaults_come_from_the_fmus_default_experiment(fmu_paths):
    described = read_model_description(str(fmu_paths["predator_prey"])).defaultExperiment
    resolved = Experiment().with_defaults({"pp": FMUFile.open(fmu_paths["predator_prey"])})
    assert resolved.start_time == float(described.startTime)
    assert resolved.stop_time == float(described.stopTime)
    assert resolved.step_size == float(described.stepSize)
    assert resolved.algorithm == "jacobi"
    assert resolved.output_interval is None


def test_given_values_win_over_the_fmus_and_the_value_is_frozen(fmu_paths):
    options = {"rtol": 1e-6}
    experiment = Experiment(1.0, 5.0, 0.5, "adaptive", options, 0.25, "month")
    options["rtol"] = 1.0  # the caller's dict changing later does not change the experiment
    resolved = experiment.with_defaults({"pp": FMUFile.open(fmu_paths["predator_prey"])})
    assert resolved == experiment
    assert resolved.algorithm_options == {"rtol": 1e-6}
    with pytest.raises(AttributeError):
        experiment.stop_time = 3.0


@pytest.mark.parametrize("start, stop", [(0.0, 0.0), (2.0, 1.0), (0.0, float("nan")),
                                         (0.0, float("inf"))])
def test_a_stop_time_not_after_the_start_is_refused(fmu_paths, start, stop):
    fmus = {"pp": FMUFile.open(fmu_paths["predator_prey"])}
    with pytest.raises(OrchestrateError, match="must be a number greater than the start time"):
        Experiment(start, stop, 0.1).with_defaults(fmus)


def test_a_missing_stop_time_names_the_keyword(fmu_paths, tmp_path):
    bare = edited_copy(fmu_paths["predator_prey"], tmp_path / "bare.fmu", "modelDescription.xml",
                       lambda data: re.sub(rb"<DefaultExperiment[^>]*/>", b"", data))
    with pytest.raises(OrchestrateError, match="no stop time given .* pass stop_time"):
        Experiment(step_size=0.1).with_defaults({"pp": FMUFile(bare)})


def test_simulate_makes_one_experiment_of_its_value_and_keywords(fmu_paths):
    system = predator_prey_system()
    by_value = simulate(system, Experiment(0.0, 1.0, 0.1, "gauss_seidel"))
    by_keywords = simulate(system, stop_time=1.0, step_size=0.1, algorithm="gauss_seidel")
    keywords_win = simulate(system, Experiment(0.0, 2.0, 0.1, "jacobi"), stop_time=1.0,
                            algorithm="gauss_seidel")
    assert (by_value.values == by_keywords.values).all()
    assert (keywords_win.values == by_value.values).all()
    assert by_value.info["algorithm"] == "gauss_seidel" and by_value.info["stop_time"] == 1.0


def test_simulate_and_execution_refuse_what_is_not_an_experiment(fmu_paths):
    system = predator_prey_system()
    with pytest.raises(OrchestrateError, match="second argument is an Experiment.*keywords"):
        simulate(system, 1.0)
    with pytest.raises(OrchestrateError, match="no setting 'stop'.*stop_time"):
        simulate(system, stop=1.0)
    with pytest.raises(OrchestrateError, match="checked system"):
        Execution(system, Experiment(stop_time=1.0))
    with pytest.raises(OrchestrateError, match="takes an Experiment"):
        Execution(system.check(), {"stop_time": 1.0})


@pytest.mark.parametrize("name", ["quarter_car", "road_profile", "predator_prey", "fishing_input"])
def test_a_plain_simulate_labels_time_in_the_unit_the_fmu_declares(fmu_paths, tmp_path, name):
    described = read_model_description(str(fmu_paths[name]))
    (declared,) = [v.unit for v in described.modelVariables if v.causality == "independent"]
    assert time_unit_of({name: FMUFile.open(fmu_paths[name])}) == declared
    result = simulate(_alone(fmu_paths[name], name), stop_time=0.5, step_size=0.1)
    assert result.info["time_unit"] == declared
    assert "time" not in result.columns and f"{name}.time" not in result.columns
    csv = result.to_csv(tmp_path / f"{name}.csv")
    sidecar = json.loads(csv.with_suffix(".json").read_text())
    assert sidecar["units"]["time"] == declared
    assert sidecar["columns"] == ["time", *result.columns]
    assert Result.read_csv(csv).info["time_unit"] == declared
    figure = result.plot()
    assert figure.axes[0].get_xlabel() == f"time [{declared}]"
    plt.close(figure)


def test_predator_prey_counts_months_without_being_told(fmu_paths):
    assert simulate(predator_prey_system(), stop_time=1.0, step_size=0.1).info["time_unit"] == "month"


def test_fmus_that_disagree_on_time_need_the_experiment_to_say(fmu_paths, tmp_path):
    seconds = _counting_time_in(fmu_paths["fishing_input"], "s", tmp_path / "fi_s.fmu")
    fmus = {"predator_prey": FMUFile(fmu_paths["predator_prey"]), "fishing_input": FMUFile(seconds)}
    with pytest.raises(OrchestrateError, match=r"different units \(predator_prey in month, "
                                               r"fishing_input in s\): pass time_unit"):
        Experiment(0.0, 1.0, 0.1).with_defaults(fmus)
    assert Experiment(0.0, 1.0, 0.1, time_unit="month").with_defaults(fmus).time_unit == "month"


def test_a_given_time_unit_wins_over_the_declared_one(fmu_paths):
    result = simulate(predator_prey_system(), experiment=Experiment(0.0, 1.0, 0.1, time_unit="day"))
    assert result.info["time_unit"] == "day"


def test_the_experiment_survives_ssp_export_and_import(fmu_paths, tmp_path):
    experiment = Experiment(0.5, 6.0, 0.02, "gauss_seidel", output_interval=0.1)
    path = export_ssp(predator_prey_system(), tmp_path / "pp.ssp", experiment=experiment)
    _, info = load_ssp(path)
    assert info.experiment == experiment


def test_a_sweep_base_case_holds_the_scenario_case_experiment(fmu_paths):
    case = Case(predator_prey_system(), Experiment(0.0, 3.0, 0.05, "jacobi", output_interval=0.5),
                name="c")
    base = BaseCase.from_case(case)
    assert base.experiment is case.experiment
    assert (base.stop_time, base.step_size, base.time_unit) == (3.0, 0.05, None)
    assert case.run().info["time_unit"] == "month"


def test_the_explorer_model_holds_its_experiment_and_checks_it_the_same_way(fmu_paths):
    from orchestrate.course.explore import ExploreError, ExplorerModel

    model = ExplorerModel("predator_prey", experiment=Experiment(stop_time=5.0, step_size=0.1),
                          simulate_now=False)
    assert model.experiment == Experiment(0.0, 5.0, 0.1, model.experiment.algorithm, time_unit="month")
    with pytest.raises(ExploreError, match="stop time -1.0 must be a number greater than the "
                                           "start time 0.0"):
        ExplorerModel("predator_prey", experiment=Experiment(stop_time=-1.0), simulate_now=False)
    assert model.simulate().info["time_unit"] == "month"


@pytest.mark.parametrize("settings, message", [
    ({"step_size": 0.0}, "step size 0.0 must be a positive number"),
    ({"step_size": float("nan")}, "step size nan must be a positive number"),
    ({"output_interval": -1.0}, "output interval -1.0 must be a positive number"),
    ({"start_time": float("nan")}, "start time nan must be a finite number"),
    ({"stop_time": "10"}, "stop time '10' must be a number greater than the start time None"),
])
def test_each_bad_setting_is_named(settings, message):
    with pytest.raises(OrchestrateError, match=re.escape(message)):
        Experiment(**settings).validate()


def test_export_and_import_refuse_a_bad_experiment_with_the_same_check(fmu_paths, tmp_path):
    from orchestrate.ssp import SSPError

    with pytest.raises(SSPError, match="step size 0 must be a positive number"):
        export_ssp(predator_prey_system(), tmp_path / "bad.ssp", 0.0, 1.0, 0)
    assert not (tmp_path / "bad.ssp").exists()
    good = export_ssp(predator_prey_system(), tmp_path / "good.ssp", 0.0, 4.0, 0.1)
    edited = edited_copy(good, tmp_path / "edited.ssp", "SystemStructure.ssd",
                         lambda data: data.replace(b'stopTime="4.0"', b'stopTime="-4.0"'))
    with pytest.raises(SSPError, match=r"ssd:DefaultExperiment: stop time -4.0 must be a number "
                                       r"greater than the start time 0.0"):
        load_ssp(edited)


def test_a_text_is_refused_not_read_as_a_number(fmu_paths):
    with pytest.raises(OrchestrateError, match="step size '0.1' must be a positive number"):
        simulate(predator_prey_system(), stop_time=1.0, step_size="0.1")
