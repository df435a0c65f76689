"""The explorer's web page as a student uses it, driven through selenium.

:class:`ExplorerPage` opens the page, reads what it exposes (the readout table's
``data-`` attributes: simulations, parameter values, each plotted signal's
range), drags a slider's handle with the mouse and waits for the
re-simulation, timing it inside the page from the mouse button's release to
the readout's change.
"""

from __future__ import annotations

import json
import time

from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

#: Records when the mouse button is released and when the readout next changes [ms, page clock].
WATCH_READOUT = """
window.explorerTimes = {released: null, changed: null};
document.addEventListener('mouseup', () => { window.explorerTimes.released = performance.now(); },
                          {capture: true, once: true});
const table = document.querySelector('table.explorer-readout');
const before = table.getAttribute('data-simulations');
const watcher = new MutationObserver(() => {
  const now = document.querySelector('table.explorer-readout');
  if (now && now.getAttribute('data-simulations') !== before && window.explorerTimes.changed === null) {
    window.explorerTimes.changed = performance.now();
    watcher.disconnect();
  }
});
watcher.observe(table.closest('.widget-html') || document.body, {childList: true, subtree: true,
                                                                 attributes: true});
"""

#: The readout table's data- attributes, read in one go.
READ_READOUT = """
const table = document.querySelector('table.explorer-readout');
const signals = {};
for (const row of table.querySelectorAll('tr[data-column]')) {
  signals[row.dataset.column] = {min: row.dataset.min, max: row.dataset.max, final: row.dataset.final};
}
return {simulations: table.dataset.simulations, simulate_ms: table.dataset.simulateMs,
        values: table.dataset.values, signals: signals};
"""


class ExplorerPage:
    """The explorer page open in ``driver``.

    Parameters
    ----------
    driver : selenium WebDriver
    address : str
        The page (Voila's address of the explorer notebook).
    timeout : float
        Seconds to wait for the page, and for each re-simulation.
    """

    def __init__(self, driver, address: str, timeout: float = 240.0) -> None:
        self.driver, self.timeout = driver, timeout
        began = time.perf_counter()
        driver.get(address)
        self.wait(lambda: driver.find_elements(By.CSS_SELECTOR, "table.explorer-readout"),
                  "the explorer's readout to appear")
        #: Seconds from asking for the page to its first simulation shown [s].
        self.load_seconds = time.perf_counter() - began

    def wait(self, condition, what: str):
        """Wait for ``condition()`` to be true; TimeoutError naming ``what`` if it is not."""
        try:
            return WebDriverWait(self.driver, self.timeout, poll_frequency=0.05).until(
                lambda _: condition())
        except Exception as error:  # selenium's TimeoutException, with the page state
            raise TimeoutError(f"waited {self.timeout:g} s for {what}: {error}") from None

    # -- what the page exposes ----------------------------------------------------------
    def readout(self) -> dict:
        """simulations, simulate_ms, values (``instance.name`` -> value) and signals
        (``instance.variable`` -> {min, max, final}) as the page states them (read at
        once in the page: the widget replaces the table at every re-simulation)."""
        shown = self.driver.execute_script(READ_READOUT)
        return {"simulations": int(shown["simulations"]), "simulate_ms": float(shown["simulate_ms"]),
                "values": json.loads(shown["values"]),
                "signals": {column: {key: float(v) for key, v in numbers.items()}
                            for column, numbers in shown["signals"].items()}}

    def status(self) -> tuple[str, bool]:
        """The status line and whether it reports a refused change."""
        line = self.driver.find_element(By.CSS_SELECTOR, ".explorer-status")
        return line.text, line.get_attribute("data-refused") == "true"

    # -- moving things ------------------------------------------------------------------
    def slider(self, label: str):
        """The slider widget whose label is ``label`` (``d [N.s/m]``)."""
        return self.driver.find_element(
            By.XPATH, f"//div[contains(@class, 'widget-slider')][.//*[normalize-space()='{label}']]")

    def drag(self, label: str, pixels: int) -> float:
        """Drag the handle of slider ``label`` by ``pixels`` to the right (negative: left) and
        let go; wait for the re-simulation.  Return the milliseconds from the release of
        the mouse button to the readout's change, measured by the page."""
        before = self.readout()["simulations"]
        self.driver.execute_script(WATCH_READOUT)
        handle = self.slider(label).find_element(By.CSS_SELECTOR, ".noUi-handle")
        (ActionChains(self.driver).click_and_hold(handle).pause(0.1)
         .move_by_offset(pixels // 2, 0).pause(0.1).move_by_offset(pixels - pixels // 2, 0)
         .pause(0.1).release().perform())
        self.wait(lambda: self.readout()["simulations"] > before,
                  f"a re-simulation after dragging {label!r} by {pixels} px")
        times = self.wait(lambda: self._times_if_done(), "the page's timing of the re-simulation")
        return times["changed"] - times["released"]

    def _times_if_done(self):
        times = self.driver.execute_script("return window.explorerTimes;")
        return times if times and times["released"] is not None and times["changed"] is not None else None

    def play_changes_the_drawing(self, seconds: float = 2.0) -> bool:
        """Press play, wait ``seconds``, stop; whether the figure's picture changed meanwhile."""
        canvas = self.driver.find_element(By.CSS_SELECTOR, ".jupyter-matplotlib-figure canvas")
        before = canvas.screenshot_as_png
        buttons = self.driver.find_elements(By.CSS_SELECTOR, ".widget-play button")
        buttons[0].click()  # play
        time.sleep(seconds)
        after = canvas.screenshot_as_png
        buttons[1].click()  # pause
        return after != before
