"""browser.open_page and run_fragment_shader at their edges: the console's warnings and errors
come back and nothing else does, a page that never gets ready is given up on at its timeout
(not before, not long after) in one line naming it, and a shader WebGL2 refuses comes back as
its compiler's words, one space between each."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from shgen.errors import ShgenError
from shgen.toolchain import browser
from shgen.toolchain.tools import ToolFailure


def test_a_page_gives_back_its_warnings_and_errors_only(tmp_path: Path) -> None:
    page = tmp_path / "said.html"
    page.write_text(
        "<!doctype html><html><body><script>"
        "console.log('just information'); console.warn('a first warning');"
        " console.error('a second complaint'); window.ready = true;"
        "</script></body></html>"
    )
    said = browser.open_page(page, "window.ready")
    assert len(said) == 2, said
    assert "a first warning" in said[0] and "a second complaint" in said[1], said


def test_a_page_that_never_gets_ready_is_given_up_on_at_its_timeout(tmp_path: Path) -> None:
    page = tmp_path / "never.html"
    page.write_text("<!doctype html><html><body><script>window.ready = false;</script></body></html>")
    start = time.monotonic()
    with pytest.raises(ShgenError) as refused:
        browser.open_page(page, "window.ready", timeout=0.4)
    waited = time.monotonic() - start
    assert str(refused.value) == f"{page}: the page did not get ready in 0.4 s"
    assert 0.4 <= waited < 1.0, waited


def test_a_shader_webgl_refuses_comes_back_in_its_compilers_words() -> None:
    source = (
        "#version 300 es\nprecision highp float;\nout vec4 colour;\nvoid main() { colour = vec4(undefined_name); }\n"
    )
    with pytest.raises(ToolFailure) as refused:
        browser.run_fragment_shader(source, np.array([[0.0, 0.0, 1.0]]), [])
    message = str(refused.value)
    assert "undefined_name" in message and "undeclared identifier" in message, message
    assert "  " not in message and "\n" not in message
