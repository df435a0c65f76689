"""A notebook served as a web page by Voila, and Debian's chromium driving it headless.

:func:`voila_page` serves one notebook on a free port of localhost (its kernels
see this checkout first) and yields its address once the server answers;
:func:`chromium` starts the browser through ``/usr/bin/chromedriver`` with a
fresh profile and the flags a closed network needs (no background requests,
which it would refuse), and raises :class:`BrowserError` naming what is
missing or why it did not start.  The test of the explorer's page and its
benchmark (``benchmarks/explorer_page.py``) both use them.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path

from tests.notebooks.kernel import kernel_environment

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
#: Headless, as root, and without the requests chromium makes on its own.
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--disable-dev-shm-usage")
#: Size of the browser window [px].
WINDOW = (1400, 1300)
#: Seconds for the server to answer.
SERVER_TIMEOUT = 60.0


class BrowserError(RuntimeError):
    """The browser or the page server cannot start; the message says why."""


def free_port() -> int:
    """A TCP port of localhost that is free now."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@contextlib.contextmanager
def voila_page(notebook: Path, log: Path) -> Iterator[str]:
    """Serve ``notebook`` with Voila on localhost; yield the page's address.

    The server's output goes to ``log``; it is stopped on leaving.
    """
    port = free_port()
    notebook = notebook.resolve()
    command = [sys.executable, "-m", "voila", notebook.name, "--no-browser", f"--port={port}",
               "--Voila.ip=127.0.0.1", "--show_tracebacks=True"]
    with open(log, "wb") as output:
        server = subprocess.Popen(command, stdout=output, stderr=subprocess.STDOUT,
                                  env=kernel_environment(), cwd=notebook.parent)
    address = f"http://127.0.0.1:{port}/"
    try:
        deadline = time.monotonic() + SERVER_TIMEOUT
        while True:
            if server.poll() is not None:
                raise BrowserError(f"voila ended with status {server.returncode}: "
                                   f"{log.read_text(errors='replace')[-2000:]}")
            try:
                with urllib.request.urlopen(address + "api", timeout=2):
                    break
            except urllib.error.HTTPError:  # it answers (refusing the address is an answer)
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise BrowserError(f"voila did not answer on {address} within "
                                       f"{SERVER_TIMEOUT:g} s") from None
                time.sleep(0.2)
        yield address
    finally:
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()


@contextlib.contextmanager
def chromium() -> Iterator[object]:
    """A headless chromium under selenium's control (a WebDriver); quit on leaving.

    Raises
    ------
    BrowserError
        chromium or chromedriver is missing, or the browser does not start.
    """
    for program, package in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver")):
        if not program.exists():
            raise BrowserError(f"{program} is missing: install it with "
                               f"`apt-get install {package}` (scripts/setup.sh does)")
    from selenium import webdriver
    from selenium.common.exceptions import WebDriverException
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="chromium-profile-")
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for flag in (*CHROMIUM_FLAGS, f"--user-data-dir={profile}",
                 f"--window-size={WINDOW[0]},{WINDOW[1]}"):
        options.add_argument(flag)
    try:
        driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
    except WebDriverException as error:
        shutil.rmtree(profile, ignore_errors=True)
        raise BrowserError(f"chromium did not start: {error.msg or error}") from None
    try:
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def artefact_folder() -> Path:
    """Where the browser tests keep their screenshots: ``$ORCHESTRATE_ARTEFACTS`` or
    ``test-artefacts/`` in the checkout (git-ignored)."""
    folder = Path(os.environ.get("ORCHESTRATE_ARTEFACTS",
                                 Path(__file__).resolve().parents[2] / "test-artefacts"))
    folder.mkdir(parents=True, exist_ok=True)
    return folder
