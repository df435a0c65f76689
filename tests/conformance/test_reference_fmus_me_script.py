"""scripts/reference_fmus_me.py: its row and table on the ``stair_me`` C test FMU.

The FMU is put under the name of the Reference-FMU ``Stair`` with a reference result in
``extra/org.fmi-standard.fmi-ls-ref/``: the analytic counter (one step a second), once right
and once with one row wrong by 3.
"""

from __future__ import annotations

import importlib.util
import shutil
import sys
import zipfile
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "reference_fmus_me.py"
_spec = importlib.util.spec_from_file_location("reference_fmus_me", SCRIPT)
reference_fmus_me = sys.modules["reference_fmus_me"] = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(reference_fmus_me)


def _stair_with_reference(me_fmu, folder: Path, wrong_by: int) -> Path:
    rows = ["time,counter,doubled"] + [f"{t / 4:g},{t // 4 + (wrong_by if t == 20 else 0)},{2 * (t // 4)}"
                                       for t in range(0, 41)]
    target = folder / "Stair.fmu"
    shutil.copy(me_fmu("stair_me"), target)
    with zipfile.ZipFile(target, "a") as archive:
        archive.writestr(f"{reference_fmus_me.reference_fmus3.REFERENCE_FOLDER}/Stair_out.csv", "\n".join(rows) + "\n")
    return target


# fmpy's CVode callback raises inside ctypes (the FMU refusing a time past its time event): ignored there
@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
@pytest.mark.parametrize("wrong_by", [0, 3])
def test_a_row_gives_the_difference_from_the_reference(me_fmu, tmp_path, wrong_by):
    row = reference_fmus_me.check_model(_stair_with_reference(me_fmu, tmp_path, wrong_by))
    assert (row.model, row.fmi, row.status) == ("Stair", "2.0", "completed")
    assert row.experiment == "0 to 10 s, step 0.25"
    assert row.reference == {"counter": float(wrong_by), "doubled": 0.0}
    # fmpy lets CVode pass the stair's time events, which this FMU refuses: its run may fail (noted)
    assert row.fmpy is not None or any(note.startswith("fmpy failed:") for note in row.notes)
    line = reference_fmus_me.table([row]).splitlines()[2]
    assert line.startswith(f"| Stair | 2.0 | 0 to 10 s, step 0.25 | completed | counter {wrong_by}; doubled 0 |")


def test_the_script_says_when_a_folder_holds_none_of_its_models(tmp_path, capsys):
    assert reference_fmus_me.main([str(tmp_path)]) == 2
    assert "no BouncingBall, Dahlquist, Stair, VanDerPol FMU in" in capsys.readouterr().err
