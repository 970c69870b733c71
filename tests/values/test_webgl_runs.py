"""The WebGL2 runner (shgen.toolchain.browser.run_fragment_shader) with fragment shaders written
here: one function's block for one function, and a shader the browser rejects is a ToolFailure
carrying the browser's own log on one line."""

from __future__ import annotations

import numpy as np
import pytest

from shgen.toolchain import browser
from shgen.toolchain.tools import ToolFailure

SHADER = """#version 300 es
precision highp float;
uniform highp sampler2D shgen_normals;
layout(location = 0) out highp vec4 shgen_colour;
void main()
{
    highp vec3 n = texelFetch(shgen_normals, ivec2(gl_FragCoord.xy), 0).xyz;
    shgen_colour = vec4(n * 2.0 + vec3(0.5, 0.0, -1.0), 1.0);
}
"""


def test_one_function_without_constants_is_one_block() -> None:
    normals = np.random.default_rng(3).normal(size=(100, 3)).astype(np.float32)
    blocks = browser.run_fragment_shader(SHADER, normals, [])
    assert len(blocks) == 1
    np.testing.assert_allclose(blocks[0], normals * 2.0 + [0.5, 0.0, -1.0], rtol=1e-6, atol=1e-6)


def test_a_shader_the_browser_rejects_is_its_log_on_one_line() -> None:
    broken = SHADER.replace("n * 2.0", "n * undeclared_name")
    with pytest.raises(ToolFailure) as raised:
        browser.run_fragment_shader(broken, np.zeros((4, 3), np.float32), [])
    message = str(raised.value)
    assert "undeclared_name" in message and "\n" not in message and "  " not in message
