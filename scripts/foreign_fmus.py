"""The table of orchestrate on other projects' FMUs: tolerances, the last exchange, file inputs,
FMI 1.0, source-code FMUs, Integer -> Enumeration (docs/conformance.md).

    python scripts/foreign_fmus.py --reference-fmus DIR --fmpy DIR --libcosim DIR --ecos DIR --omsimulator DIR

``--reference-fmus`` is the ``fmus`` folder of a Reference-FMUs build for FMI 2.0
(``Stair.fmu``, ``Feedthrough.fmu``); ``--fmpy``, ``--libcosim``, ``--ecos`` and
``--omsimulator`` are checkouts of CATIA-Systems/FMPy, open-simulation-platform/libcosim,
Ecos-platform/ecos and OpenModelica/OMSimulator (their test FMUs are read where those
repositories keep them).  Nothing of theirs is
copied into this repository.  Each case prints one Markdown row; a case that fails prints
its error in its row and the others still run.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import warnings
import zipfile
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMU1Slave
from fmpy.fmi2 import FMU2Slave

from orchestrate import Experiment, System, simulate
from orchestrate.fmi_types import ValueRangeError

ROWS: list[tuple[str, str, str]] = []


def case(title: str):
    """Register a case: a function of the arguments returning (what orchestrate does, the figures)."""
    def register(function):
        ROWS.append((title, function.__doc__.strip().splitlines()[0], function.__name__))
        return function
    return register


def _fmu2(path: Path, name: str, folder: Path) -> FMU2Slave:
    description = read_model_description(str(path))
    slave = FMU2Slave(guid=description.guid, modelIdentifier=description.coSimulation.modelIdentifier,
                      unzipDirectory=extract(str(path), str(folder / name)), instanceName=name)
    slave.instantiate()
    return slave


def _references(description, names: list[str]) -> list[int]:
    by_name = {v.name: v.valueReference for v in description.modelVariables}
    return [by_name[n] for n in names]


@case("OMSimulator's Dymola 0001_ECS_HW.fmu (embrace test resources)")
def ecs_tolerance(args) -> str:
    """Alone, 0 to 0.02 s in one step; its DefaultExperiment states tolerance 1e-4."""
    path = Path(args.omsimulator) / "testsuite" / "tests" / "resources" / "embrace" / "resources" / "0001_ECS_HW.fmu"
    result = simulate(System().add("ecs", path), stop_time=0.02, step_size=0.02, progress=False,
                      variables=["ecs.consumerFeed.hn"])
    theirs = simulate_fmu(str(path), stop_time=0.02, output_interval=0.02, output=["consumerFeed.hn"])
    return (f"tolerances {result.info['tolerances']}; consumerFeed.hn at 0.02 s: "
            f"{result['ecs.consumerFeed.hn'][-1]:.6g} (fmpy.simulate_fmu {theirs['consumerFeed.hn'][-1]:.6g})")


def _stair_into(args, sink: str):
    """Stair's counter into the Feedthrough input ``sink``, run 0 to 10 s with h = 0.2."""
    fmus = Path(args.reference_fmus)
    system = System().add("stair", fmus / "Stair.fmu").add("feed", fmus / "Feedthrough.fmu")
    system.connect("stair.counter", f"feed.{sink}")
    return simulate(system, stop_time=10.0, step_size=0.2, progress=False)


@case("Reference-FMUs Stair -> Feedthrough (FMI 2 build)")
def stair_into_feedthrough(args) -> str:
    """Stair's counter into Feedthrough's Int32_input; Stair ends the run at 9 s."""
    result = _stair_into(args, "Int32_input")
    return (f"{result.status} at t = {result.time[-1]:g}; last row: counter {result['stair.counter'][-1]:g}, "
            f"Int32_output {result['feed.Int32_output'][-1]:g}; rows where they differ: "
            f"{int(np.sum(result['stair.counter'] != result['feed.Int32_output']))}")


@case("Reference-FMUs Stair -> Feedthrough Enumeration_input")
def stair_into_enumeration(args) -> str:
    """Stair's Integer counter into Feedthrough's Enumeration Option (items 1, 2)."""
    try:
        _stair_into(args, "Enumeration_input")
    except ValueRangeError as error:
        return f"accepted; refused when counter leaves the items: `{error}`"
    return "accepted, never refused"


def _drivetrain(args, **experiment) -> tuple[System, Path]:
    resources = Path(args.fmpy) / "tests" / "resources"
    table = Path(tempfile.mkdtemp()) / "w_ref.csv"
    rows = (resources / "ControlledDrivetrain_in.csv").read_text().splitlines()
    table.write_text("\n".join(['"time","controller.u_s"', *rows[1:]]) + "\n")
    system = System().add("controller", resources / "Controller.fmu").add("drivetrain", resources / "Drivetrain.fmu")
    system.connect("controller.y", "drivetrain.tau").connect("drivetrain.w", "controller.u_m")
    return system, table


def _textbook_drivetrain(args, h: float, stop: float, table: Path) -> np.ndarray:
    """drivetrain.w at every point of a Jacobi master on fmpy: step both, read w, set the
    controller's u_s (the table, linear) and u_m, read y, set the drivetrain's tau."""
    resources = Path(args.fmpy) / "tests" / "resources"
    times, values = np.loadtxt(table, delimiter=",", skiprows=1, unpack=True)
    folder = Path(tempfile.mkdtemp())
    controller = _fmu2(resources / "Controller.fmu", "controller", folder)
    drivetrain = _fmu2(resources / "Drivetrain.fmu", "drivetrain", folder)
    c_md, d_md = (read_model_description(str(resources / f)) for f in ("Controller.fmu", "Drivetrain.fmu"))
    u_s, u_m, y = _references(c_md, ["u_s", "u_m", "y"])
    tau, w = _references(d_md, ["tau", "w"])
    for slave, md in ((controller, c_md), (drivetrain, d_md)):
        slave.setupExperiment(tolerance=float(md.defaultExperiment.tolerance), startTime=0.0, stopTime=stop)
        slave.enterInitializationMode()
    ref = lambda t: float(np.interp(t, times, values))  # noqa: E731
    for _ in range(2):  # the initial values, as the master exchanges them before and after
        controller.setReal([u_s, u_m], [ref(0.0), drivetrain.getReal([w])[0]])
        drivetrain.setReal([tau], controller.getReal([y]))
    for slave in (controller, drivetrain):
        slave.exitInitializationMode()
    controller.setReal([u_s, u_m], [ref(0.0), drivetrain.getReal([w])[0]])
    drivetrain.setReal([tau], controller.getReal([y]))
    out = [drivetrain.getReal([w])[0]]
    n = round(stop / h)
    for k in range(n):
        controller.doStep(k * h, h)
        drivetrain.doStep(k * h, h)
        t = (k + 1) * h
        controller.setReal([u_s, u_m], [ref(t), drivetrain.getReal([w])[0]])
        drivetrain.setReal([tau], controller.getReal([y]))
        out.append(drivetrain.getReal([w])[0])
    for slave in (controller, drivetrain):
        slave.terminate()
        slave.freeInstance()
    return np.array(out)


@case("FMPy Dymola Controller + Drivetrain with ControlledDrivetrain_in.csv")
def controlled_drivetrain(args) -> str:
    """Controller (u_s from the table) and Drivetrain in a loop; tolerances from their DefaultExperiment."""
    system, table = _drivetrain(args)
    drivetrain = Path(args.fmpy) / "tests" / "resources" / "Drivetrain.fmu"
    figures = []
    for h in (4e-3, 2e-3, 1e-3):
        result = simulate(system, stop_time=4.0, step_size=h, inputs=table, progress=False)
        # the drivetrain alone in fmpy, fed the tau orchestrate handed it at each point
        tau = np.array(list(zip(result.time, result["controller.y"])), dtype=[("time", float), ("tau", float)])
        alone = simulate_fmu(str(drivetrain), stop_time=4.0, step_size=h, output_interval=h, input=tau,
                             output=["w"])["w"]
        textbook = _textbook_drivetrain(args, h, 4.0, table)
        figures.append(f"h = {h:g}: max |w - Drivetrain alone in fmpy.simulate_fmu on that tau| "
                       f"{np.max(np.abs(result['drivetrain.w'] - alone)):.3g}, "
                       f"- textbook Jacobi on fmpy {np.max(np.abs(result['drivetrain.w'] - textbook)):.3g}")
    tight = simulate(system, Experiment(0.0, 4.0, 1e-3, tolerance=1e-8), inputs=table, progress=False)
    return (f"tolerances {result.info['tolerances']}; " + "; ".join(figures) +
            f"; tolerance 1e-8 instead moves w by {np.max(np.abs(tight['drivetrain.w'] - result['drivetrain.w'])):.3g}")


@case("FMPy Dymola Controller without its linux64 binary")
def controller_from_sources(args) -> str:
    """Controller.fmu with binaries/linux64 removed (its sources/ kept), added with compile=True."""
    resources = Path(args.fmpy) / "tests" / "resources"
    folder = Path(tempfile.mkdtemp())
    stripped = folder / "Controller.fmu"
    with zipfile.ZipFile(resources / "Controller.fmu") as source, zipfile.ZipFile(stripped, "w") as target:
        for item in source.infolist():
            if not item.filename.startswith("binaries/linux64"):
                target.writestr(item, source.read(item))
    os.environ.setdefault("ORCHESTRATE_COMPILE_CACHE", str(folder / "cache"))
    (refusal,) = System().add("controller", stripped).validate()
    parameters = {"u_s": 1.0, "u_m": 0.25}
    ours = simulate(System().add("controller", stripped, parameters, compile=True), stop_time=1.0,
                    step_size=1e-3, progress=False)
    binary = simulate(System().add("controller", resources / "Controller.fmu", parameters), stop_time=1.0,
                      step_size=1e-3, progress=False)
    return (f"without compile: `{refusal.message}`; compiled: max |y - y of the shipped binary| "
            f"{np.max(np.abs(ours['controller.y'] - binary['controller.y'])):.3g}")


@case("libcosim / Ecos FMI 1.0 identity (the same file in both)")
def identity(args) -> str:
    """FMI 1.0 CS identity: Real, Integer, Boolean, String inputs echoed to outputs."""
    path = Path(args.libcosim) / "tests" / "data" / "fmi1" / "identity.fmu"
    starts = {"realIn": 2.5, "integerIn": 3, "booleanIn": True, "stringIn": "abc"}
    result = simulate(System().add("id", path, starts), stop_time=1.0, step_size=0.1, progress=False)
    theirs = simulate_fmu(str(path), stop_time=1.0, output_interval=0.1, start_values=starts,
                          output=["realOut", "integerOut", "booleanOut"])
    worst = max(float(np.max(np.abs(result[f"id.{n}"] - theirs[n].astype(float))))
                for n in ("realOut", "integerOut", "booleanOut"))
    pair = System().add("a", path, starts).add("b", path).connect("a.stringOut", "b.stringIn")
    strings = simulate(pair, stop_time=0.3, step_size=0.1, progress=False)
    return (f"{result.status}; max |difference to fmpy.simulate_fmu| {worst:g} over {len(result.time)} rows; "
            f"a String connection a -> b: {strings.status}")


def _textbook_msd(args, h: float, stop: float) -> dict[str, np.ndarray]:
    """Ecos' own mass-spring-damper test loop (tests/proxyfmu/test_mass_spring_damper.cpp) on fmpy."""
    folder = Path(args.ecos) / "data" / "fmus" / "1.0" / "mass_spring_damper"
    work = Path(tempfile.mkdtemp())
    slaves, mds = {}, {}
    for name in ("damper", "mass", "spring"):
        path = folder / f"{name.capitalize()}.fmu"
        md = read_model_description(str(path))
        slave = FMU1Slave(guid=md.guid, modelIdentifier=md.coSimulation.modelIdentifier,
                          unzipDirectory=extract(str(path), str(work / name)), instanceName=name)
        slave.instantiate()
        slaves[name], mds[name] = slave, md
    vr = {name: {v.name: v.valueReference for v in md.modelVariables} for name, md in mds.items()}
    for name, values in MSD_PARAMETERS.items():
        slaves[name].setReal([vr[name][k] for k in values], list(values.values()))
    for slave in slaves.values():
        slave.initialize(tStart=0.0, stopTime=stop)
    get = lambda name, names: slaves[name].getReal([vr[name][n] for n in names])  # noqa: E731

    def exchange():
        values = {(src, a): v for (src, names) in MSD_SOURCES for a, v in zip(names, get(src, names))}
        for (src, a), (dst, b) in MSD_CONNECTIONS:
            slaves[dst].setReal([vr[dst][b]], [values[(src, a)]])
    for _ in range(3):
        exchange()
    rows = [get("mass", ["out_l_u"])[0]]
    for k in range(round(stop / h)):
        for slave in slaves.values():
            slave.doStep(k * h, h)
        exchange()
        rows.append(get("mass", ["out_l_u"])[0])
    return np.array(rows)


MSD_PARAMETERS = {"spring": {"springStiffness": 5.0, "zeroForceLength": 5.0},
                  "damper": {"dampingCoefficient": 2.0},
                  "mass": {"initialPositionX": 5.0, "mediumDensity": 1.0}}
MSD_CONNECTIONS = [(("spring", "for_xx"), ("mass", "in_l_u")), (("spring", "for_yx"), ("mass", "in_l_w")),
                   (("damper", "df_0"), ("mass", "in_f_u")), (("damper", "df_1"), ("mass", "in_f_w")),
                   (("mass", "out_l_u"), ("spring", "dis_xx")), (("mass", "out_l_w"), ("spring", "dis_yx")),
                   (("mass", "out_f_u"), ("damper", "lv_0")), (("mass", "out_f_w"), ("damper", "lv_1"))]
MSD_SOURCES = [("spring", ["for_xx", "for_yx"]), ("damper", ["df_0", "df_1"]),
               ("mass", ["out_l_u", "out_l_w", "out_f_u", "out_f_w"])]


@case("Ecos FMI 1.0 mass-spring-damper (Mass, Spring, Damper)")
def mass_spring_damper(args) -> str:
    """The three FMI 1.0 CS FMUs coupled as Ecos' own test couples them, 0 to 5 s."""
    folder = Path(args.ecos) / "data" / "fmus" / "1.0" / "mass_spring_damper"
    system = System()
    for name, values in MSD_PARAMETERS.items():
        system.add(name, folder / f"{name.capitalize()}.fmu", dict(values))
    for (src, a), (dst, b) in MSD_CONNECTIONS:
        system.connect(f"{src}.{a}", f"{dst}.{b}")
    figures = []
    for h in (0.01, 0.005):
        result = simulate(system, stop_time=5.0, step_size=h, progress=False,
                          variables=["mass.out_l_u"])
        textbook = _textbook_msd(args, h, 5.0)
        figures.append(f"h = {h:g}: max |x - Ecos' loop on fmpy| {np.max(np.abs(result['mass.out_l_u'] - textbook)):.3g}")
    loops = len(result.info["algebraic_loops"])
    return f"{result.status}; {loops} algebraic loop(s) named (FMI 1.0 states no dependencies); " + "; ".join(figures)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    for option in ("--reference-fmus", "--fmpy", "--libcosim", "--ecos", "--omsimulator"):
        parser.add_argument(option, required=True)
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    print("| material | case | orchestrate |")
    print("|---|---|---|")
    for title, what, name in ROWS:
        try:
            outcome = globals()[name](args)
        except Exception as error:  # a failing case is reported in its row
            outcome = f"failed: {type(error).__name__}: {str(error).splitlines()[0]}"
        cells = (cell.replace("|", "\\|").replace("\n", " ") for cell in (title, what, outcome))
        print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
