"""The tuning page served by ``frictionlab app`` and a real headless Chromium.

The browser is Debian's ``chromium`` (``/usr/bin/chromium``) driven by Playwright's
Python package; nothing downloads a browser. Without Chromium or Playwright the browser
tests skip with the reason on a developer's machine and fail under ``CI=true``
(``.ci/run`` installs Chromium first).
"""

from __future__ import annotations

import os
import queue
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
# The first start may compile the kernel (about 10 s on one core, then cached on disk).
SERVER_START_TIMEOUT = 180.0


def _missing(what: str) -> None:
    reason = f"{what}; install it with `apt-get install -y chromium` (CI does, in .ci/run)"
    if os.environ.get("CI"):
        pytest.fail(f"CI: the browser tests need {reason}")
    pytest.skip(reason)


_TIMINGS: dict[str, tuple[float, ...]] = {}


@pytest.fixture(scope="session")
def timings() -> dict[str, tuple[float, ...]]:
    """What the browser tests measured (seconds), printed at the end of the run."""
    return _TIMINGS


def pytest_terminal_summary(terminalreporter) -> None:
    if _TIMINGS:
        terminalreporter.section("tuning page timings (measured, not asserted)")
        for what, values in _TIMINGS.items():
            terminalreporter.write_line(f"{what}: " + " / ".join(f"{v:.3f}" for v in values))


@pytest.fixture(scope="session")
def playwright_api():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _missing("Playwright's Python package (the test extra)")
    if not CHROMIUM.is_file():
        _missing(f"Debian's Chromium at {CHROMIUM}")
    with sync_playwright() as api:
        yield api


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def app_url():
    """``frictionlab app`` in a subprocess, as a user starts it; its URL once it listens."""
    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "frictionlab", "app", "--port", str(port), "--no-browser"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    lines: queue.Queue[str] = queue.Queue()
    log: list[str] = []

    def read() -> None:
        for line in proc.stdout:
            log.append(line)
            lines.put(line)

    threading.Thread(target=read, daemon=True).start()
    deadline = time.monotonic() + SERVER_START_TIMEOUT
    url = None
    while url is None and time.monotonic() < deadline and proc.poll() is None:
        try:
            line = lines.get(timeout=0.5)
        except queue.Empty:
            continue
        if "serving http://" in line:
            url = line.split("serving ", 1)[1].split()[0]
    if url is None:
        proc.kill()
        pytest.fail("frictionlab app did not start:\n" + "".join(log))
    assert url == f"http://127.0.0.1:{port}/"  # bound to the loopback interface only
    yield url
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
    errors = [line for line in log if "Traceback" in line or "internal error" in line]
    assert not errors, "the page logged an internal error:\n" + "".join(log)


@pytest.fixture
def browser_page(playwright_api, tmp_path):
    """A new page in a fresh headless Chromium profile."""
    context = playwright_api.chromium.launch_persistent_context(
        str(tmp_path / "profile"),
        executable_path=str(CHROMIUM),
        headless=True,
        args=CHROMIUM_ARGS,
        viewport={"width": 1400, "height": 1300},
        accept_downloads=True,
    )
    page = context.new_page()
    yield page
    context.close()
