"""The structs the Linux front end shares with the runtime: one definition, checked at attach
(fmus/runtime/frontend_layout.py, fmus/frontend/layout_header.py).

The C header is generated from the runtime's ctypes Structures; the front end exports the
``sizeof``/``offsetof`` its compiler gave them, and the runtime attaches to its buffers only
if they are ctypes' own.  A front end compiled from other structs is not attached to: the
unit then runs on the pure pythonfmu path, gives the same values, and says why.
"""

from __future__ import annotations

import ctypes
import sys

import pytest

from fmus import frontend
from fmus.build import build_unit
from fmus.frontend.layout_header import c_header
from fmus.runtime import frontend_layout as layout
from tests.helpers.front_end import Unit, c_steps, direct_steps

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="the front end is the Linux binary")


def table_of(library_path) -> dict[str, int]:
    """The layout table the compiled front end ``library_path`` exports."""
    library = ctypes.CDLL(str(library_path))
    return layout.read_table(ctypes.cast(library.fmu_course_layout, ctypes.c_void_p).value)


def test_the_compiled_structs_are_the_runtimes_field_for_field(tmp_path):
    """Every struct's sizeof and every field's offsetof and sizeof as gcc made them, and every
    constant, equal ctypes' (and the table names every one of them)."""
    table = table_of(frontend.compile_front_end("quarter_car", tmp_path / "front_end.so"))
    expected = layout.expected_layout()
    assert table == expected
    fields = sum(len(struct._fields_) for struct in layout.STRUCTS)
    assert len(table) == len(layout.STRUCTS) + 2 * fields + len(layout.CONSTANTS)
    # a few values worked out by hand (x86-64: 8-byte pointers and doubles, 4-byte int32)
    assert table["sizeof Form"] == 11 * 4 + 4 + 3 * 8  # eleven int32, padding, three doubles
    assert table["offsetof Shared.linear"] == 4 * 4 + 10 * 8
    assert table["sizeof Linear.phi"] == layout.LINEAR_SLOTS * layout.LINEAR_STATES ** 2 * 8


@pytest.mark.parametrize("entry, wrong", [("offsetof Signal.pull", 8), ("sizeof Shared", 1),
                                          ("LINEAR_STATES", 9)])
def test_a_table_that_differs_in_one_entry_is_refused_naming_it(entry, wrong):
    table = layout.expected_layout()
    layout.check(table)  # the right table passes
    table[entry] += wrong
    with pytest.raises(layout.LayoutMismatch, match=f"{entry}: {table[entry]} in the front end, "
                                                    f"{table[entry] - wrong} in the runtime"):
        layout.check(table)


def test_a_table_with_an_unknown_or_a_missing_entry_is_refused():
    table = layout.expected_layout()
    assert layout.mismatches({**table, "offsetof Signal.extra": 8}) == [
        "offsetof Signal.extra: unknown to the runtime"]
    del table["sizeof Form.divisor"]
    assert layout.mismatches(table) == ["sizeof Form.divisor: missing in the front end"]
    with pytest.raises(layout.LayoutMismatch, match="exports no table"):
        layout.check({})


def _signal_with_an_extra_field() -> tuple[type[ctypes.Structure], ...]:
    """The shared structs with one more int32 in Signal (a front end out of step with the runtime)."""
    signal_fields = layout.Signal._fields_
    signal = type("Signal", (ctypes.Structure,),
                  {"_fields_": [signal_fields[0], ("extra", ctypes.c_int32), *signal_fields[1:]]})
    shared = type("Shared", (ctypes.Structure,),
                  {"_fields_": [(name, signal if name == "signal" else ctype)
                                for name, ctype in layout.Shared._fields_]})
    return layout.Form, layout.Linear, signal, shared


def test_a_front_end_compiled_from_other_structs_is_not_attached_to(tmp_path, monkeypatch, capfd,
                                                                    fmu_paths):
    """The road profile's front end built from a Signal with one more field: the unit warns
    naming the differences, steps on the pure pythonfmu path (no step in C, none called
    directly) and gives the outputs of the correct FMU bit for bit."""
    install = frontend.install_front_end
    header = c_header(_signal_with_an_extra_field())
    monkeypatch.setattr(frontend, "install_front_end",
                        lambda fmu, name: install(fmu, name, header=header))
    broken = {"road_profile": build_unit("road_profile", tmp_path / "broken", force=True).path}
    runs = {}
    for label, paths in (("broken", broken), ("correct", fmu_paths)):
        unit = Unit(paths, "road_profile")
        unit.initialize({"kind": "sine", "amplitude": 0.05, "frequency": 2.0, "t_start": 0.1})
        values = []
        for k in range(50):
            assert unit.dll.fmi2DoStep(unit.component, k * 0.01, 0.01, 1) == 0  # fmi2OK
            values.append(unit.fmu.getReal([unit.vr["y_S"], unit.vr["dy_S"]]))
        runs[label] = values, c_steps(unit.dll, unit.component), direct_steps(unit.dll, unit.component)
        unit.fmu.terminate()
        unit.fmu.freeInstance()
    output = capfd.readouterr().out
    assert "disagree on the shared structs" in output
    assert "offsetof Signal.shape" not in output  # the first field did not move
    assert "offsetof Signal.stepping: 8 in the front end, 4 in the runtime" in output
    assert "rebuild the FMU" in output
    assert runs["broken"][1:] == (0, 0)   # every step in Python, through pythonfmu
    assert runs["correct"][1] == 50       # the correct FMU makes them in C
    assert runs["broken"][0] == runs["correct"][0]
