"""GLSL ES in a real browser: WebGL2 in headless Chromium (Debian's chromium and
chromium-driver), driven by Selenium through the system chromedriver so that nothing
downloads. ANGLE on SwiftShader renders; SwiftShader computes mediump at float32, so half
precision is still measured by emulation.

One browser is started on first use and kept for the rest of the process."""

from __future__ import annotations

import base64
import functools
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from shgen.errors import ShgenError
from shgen.rendering import template_root
from shgen.toolchain import gl
from shgen.toolchain.tools import ToolFailure, close_at_exit

INSTALL = "apt-get install chromium chromium-driver; pip install selenium"
FLAGS = (
    "--headless=new",
    "--no-sandbox",  # as root, Chromium's sandbox cannot start
    "--use-gl=angle",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",  # this machine has no network: no connections to refuse
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
)


@functools.cache
def _driver() -> Any:
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as error:
        raise ShgenError(f"selenium is not installed ({INSTALL}): {error}") from None
    binary, driver = shutil.which("chromium"), shutil.which("chromedriver")
    if binary is None or driver is None:
        raise ShgenError(f"chromium and chromedriver are needed for --browser ({INSTALL})")
    options = webdriver.ChromeOptions()
    options.binary_location = binary
    profile = tempfile.TemporaryDirectory(prefix="shgen-chromium-")
    for flag in (*FLAGS, f"--user-data-dir={profile.name}"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})  # the page's console, for checks
    try:
        browser = webdriver.Chrome(service=Service(driver), options=options)
    except Exception as error:  # selenium's WebDriverException and OS errors alike
        raise ShgenError(f"cannot start headless Chromium: {' '.join(str(error).split())[:300]}") from None
    browser.get("about:blank")

    def close() -> None:
        browser.quit()
        profile.cleanup()

    close_at_exit(close)
    return browser


@functools.cache
def _script() -> str:
    return (template_root() / "harness" / "webgl2.js").read_text(encoding="utf-8")


@functools.cache
def describe() -> str:
    version = _driver().capabilities.get("browserVersion", "?")
    return f"Chromium {version}, WebGL2 (ANGLE on SwiftShader; mediump at float32)"


def run_fragment_shader(source: str, normals: np.ndarray, uploads: list[gl.Upload]) -> list[np.ndarray]:
    """The harness over the normals in WebGL2; RGB per normal for each function."""
    count, functions = len(normals), max(len(uploads), 1)
    texels = gl.normal_texels(normals)
    uniforms = [
        [name, base64.b64encode(np.ascontiguousarray(values, dtype=np.float32).tobytes()).decode()]
        for name, values in uploads
        if values is not None
    ]
    arguments = {
        "fragment": source,
        "width": gl.GRID_WIDTH,
        "rows": gl.grid_rows(count),
        "functions": functions,
        "normals": base64.b64encode(texels.tobytes()).decode(),
        "uniforms": uniforms,
    }
    answer = _driver().execute_script(_script(), arguments)
    if "error" in answer:
        raise ToolFailure(" ".join(str(answer["error"]).split()))
    return gl.function_blocks(np.frombuffer(base64.b64decode(answer["pixels"]), dtype=np.float32), functions, count)


def open_page(path: Path, ready: str, timeout: float = 30.0) -> list[str]:
    """Load a local page and wait until the script expression `ready` is true; the console's
    warnings and errors on the way (every message for which the page would look broken)."""
    browser = _driver()
    browser.get_log("browser")  # what earlier pages said is theirs, not this page's
    browser.get(path.resolve().as_uri())
    deadline = time.monotonic() + timeout
    while not browser.execute_script(f"return Boolean({ready});"):
        if time.monotonic() > deadline:
            raise ShgenError(f"{path}: the page did not get ready in {timeout:g} s")
        time.sleep(0.05)
    return [entry["message"] for entry in browser.get_log("browser") if entry["level"] in ("WARNING", "SEVERE")]


def run_script(script: str) -> Any:
    return _driver().execute_script(script)


def screenshot(path: Path, width: int, height: int) -> None:
    browser = _driver()
    browser.set_window_size(width, height)
    browser.save_screenshot(str(path))
