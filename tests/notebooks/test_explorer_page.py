"""The explorer as a web page, in a real browser: Voila serves the explorer notebook
on localhost, headless chromium opens it, the test drags the damper's slider with
the mouse, waits for the re-simulation and checks that the plotted response
changed as the model says (the page's numbers are those of an ExplorerModel with
the page's values; a larger d lowers the tyre's overshoot), that play moves the
drawing, and keeps a screenshot.  Without chromium the test fails and says why."""

from __future__ import annotations

import pytest

from orchestrate.course.explore import ExplorerModel
from tests.notebooks.browser import artefact_folder, chromium, voila_page
from tests.notebooks.explorer_page import ExplorerPage
from tests.notebooks.kernel import NOTEBOOKS

pytestmark = pytest.mark.browser
DAMPER = "d [N.s/m]"


def assert_as_the_model_says(model: ExplorerModel, shown: dict) -> None:
    """The page's signal ranges are those of ``model``'s result."""
    for column, numbers in shown["signals"].items():
        values = model.result[column]
        assert numbers["max"] == pytest.approx(float(values.max()), rel=1e-9, abs=1e-15), column
        assert numbers["min"] == pytest.approx(float(values.min()), rel=1e-9, abs=1e-15), column


def test_dragging_the_damper_re_simulates_in_the_page_as_the_model_says(fmu_paths, tmp_path, capsys):
    screenshot = artefact_folder() / "explorer_page.png"
    notes = []
    with voila_page(NOTEBOOKS / "explore_quarter_car.ipynb", tmp_path / "voila.log") as address, \
            chromium() as driver:
        try:
            page = ExplorerPage(driver, address)
            notes.append(f"the page showed its first simulation after {page.load_seconds:.1f} s")
            first = page.readout()
            assert first["simulations"] == 1
            model = ExplorerModel("quarter_car")
            assert first["values"]["quarter_car.d"] == model.value("d")
            assert_as_the_model_says(model, first)

            soft_ms = page.drag(DAMPER, -20)
            soft = page.readout()
            d_soft = soft["values"]["quarter_car.d"]
            assert 0 <= d_soft < model.value("d")
            model.update("d", d_soft)
            assert_as_the_model_says(model, soft)

            stiff_ms = page.drag(DAMPER, 60)
            stiff = page.readout()
            d_stiff = stiff["values"]["quarter_car.d"]
            assert d_stiff > d_soft
            model.update("d", d_stiff)
            assert_as_the_model_says(model, stiff)
            peak = {name: shown["signals"]["quarter_car.y_R"]["max"]
                    for name, shown in (("soft", soft), ("stiff", stiff))}
            notes.append(f"d = {d_soft:g} N.s/m: tyre peak {peak['soft']:.5f} m, re-simulated and "
                         f"shown {soft_ms:.0f} ms after the release; d = {d_stiff:g}: "
                         f"{peak['stiff']:.5f} m, {stiff_ms:.0f} ms")
            assert peak["stiff"] < peak["soft"]
            text, refused = page.status()
            assert not refused and text.startswith("re-simulated through the FMUs in")
            assert stiff["simulations"] == 3

            assert page.play_changes_the_drawing(), "play did not move the drawing"
        finally:
            driver.save_screenshot(str(screenshot))
            with capsys.disabled():  # in the test run's output even when the test passes
                print("", *notes, f"screenshot of the explorer page: {screenshot}", sep="\n")
