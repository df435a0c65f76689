"""String and Enumeration connections between C FMUs.

``typed_echo`` echoes its String input ``s_in`` to the String output ``s_out``
and reports its length (``s_length``) and first byte (``s_first``).  A sender
fed from a table passes its text to a receiver through a String connection; the
receiver's length and first byte must be those of the table's text at every
communication point (held between rows), whatever the algorithm.  The gear
selector's Enumeration outputs feed ``typed_echo``'s Enumeration input ``mode``,
echoed as the Integer ``mode_out``.
"""

from __future__ import annotations

import numpy as np
import pytest

from orchestrate import System, simulate
from orchestrate.errors import ValidationError
from orchestrate.fmi_types import ValueRangeError

STOP, STEP = 1.0, 0.125
#: the sender's text: held from each row time on
ROWS = [(0.0, "ab"), (0.25, "hello"), (0.25, "x"), (0.5, "a longer text, with a comma"), (0.75, "")]


def _text_at(t: float) -> str:
    """The text of the last row at or before ``t`` (the later of two rows at one time)."""
    return [text for time, text in ROWS if time <= t + 1e-12][-1]


@pytest.fixture
def text_table(tmp_path):
    path = tmp_path / "text.csv"
    lines = ["time,sender.s_in"] + [f'{time},"{text}"' for time, text in ROWS]
    path.write_text("\n".join(lines) + "\n")
    return path


def _echo_pair(c_fmu) -> System:
    path = c_fmu("typed_echo")
    return System().add("sender", path).add("receiver", path).connect("sender.s_out", "receiver.s_in")


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel", "adaptive"])
def test_a_string_connection_passes_the_text(c_fmu, text_table, algorithm):
    system = _echo_pair(c_fmu)
    assert system.validate() == []
    result = simulate(system, stop_time=STOP, step_size=STEP, algorithm=algorithm, inputs=text_table, progress=False,
                      variables=["receiver.s_length", "receiver.s_first", "sender.s_length"])
    assert result.status == "completed" and result.time[-1] == STOP
    texts = [_text_at(t).encode() for t in result.time]
    assert list(result["receiver.s_length"]) == [len(text) for text in texts]
    assert list(result["receiver.s_first"]) == [text[0] if text else 0 for text in texts]
    assert np.array_equal(result["receiver.s_length"], result["sender.s_length"])


def test_a_string_start_value_reaches_the_receiver(c_fmu):
    system = _echo_pair(c_fmu).set("sender.s_in", "héllo")  # 6 bytes in UTF-8
    result = simulate(system, stop_time=STOP, step_size=STEP, progress=False, variables=["receiver.s_length"])
    assert np.all(result["receiver.s_length"] == len("héllo".encode()))


def test_a_string_connection_to_a_number_is_refused(c_fmu):
    system = _echo_pair(c_fmu).connect("sender.s_out", "receiver.i_in")
    with pytest.raises(ValidationError) as caught:
        simulate(system, stop_time=STOP, step_size=STEP, progress=False)
    (problem,) = caught.value.problems
    assert problem.where == "sender.s_out -> receiver.i_in"
    assert "type mismatch" in problem.message and "String" in problem.message
    assert "Integer" in problem.message


def test_enumeration_connections_pass_the_value(c_fmu):
    system = (System().add("box", c_fmu("gear_selector"), {"demand": 3})
              .add("cyclic", c_fmu("typed_echo")).add("held", c_fmu("typed_echo"))
              .connect("box.cycle", "cyclic.mode").connect("box.gear", "held.mode"))
    result = simulate(system, stop_time=STOP, step_size=0.1, progress=False,
                      variables=["box.cycle", "cyclic.mode_out", "held.mode_out"])
    steps = np.arange(len(result.time))
    assert np.array_equal(result["box.cycle"], steps % 3 + 1)  # low, mid, high, low ...
    assert np.array_equal(result["cyclic.mode_out"], result["box.cycle"])
    assert np.all(result["held.mode_out"] == 3)


def _integer_into_enumeration(c_fmu, tmp_path, values: list[int]):
    """typed_echo's Integer ``i_out`` (its ``i_in``, from a table) into the selector's Enumeration
    ``demand`` (items low 1, mid 2, high 3)."""
    table = tmp_path / "demand.csv"
    table.write_text("time,echo.i_in\n" + "".join(f"{0.1 * k:.1f},{v}\n" for k, v in enumerate(values)))
    system = (System().add("echo", c_fmu("typed_echo"), {"i_in": values[0]})
              .add("box", c_fmu("gear_selector")).connect("echo.i_out", "box.demand"))
    return simulate(system, stop_time=0.1 * (len(values) - 1), step_size=0.1, inputs=table,
                    progress=False, variables=["echo.i_out", "box.gear", "box.ratio"])


def test_an_integer_feeds_an_enumeration_with_the_items_values(c_fmu, tmp_path):
    result = _integer_into_enumeration(c_fmu, tmp_path, [1, 3, 2, 2, 1])
    assert np.array_equal(result["echo.i_out"], [1, 3, 2, 2, 1])
    assert np.array_equal(result["box.gear"], result["echo.i_out"])
    assert np.array_equal(result["box.ratio"], 3.0 / result["echo.i_out"])


def test_an_integer_that_is_no_item_of_the_enumeration_is_an_error_naming_it(c_fmu, tmp_path):
    with pytest.raises(ValueRangeError) as caught:
        _integer_into_enumeration(c_fmu, tmp_path, [1, 2, 4])
    assert str(caught.value) == ("echo.i_out -> box.demand: the value 4 is not an item of the sink's "
                                 "enumeration Gear (1, 2, 3) at t = 0.2: feed it one of the items' values")
