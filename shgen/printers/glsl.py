"""GLSL (after #version 330) and GLSL ES (after #version 300 es, no default precision)."""

from __future__ import annotations

from shgen.printers.base import Printer


class GLSLPrinter(Printer):
    language = "glsl"


class GLSLESPrinter(Printer):
    """Every declaration states its precision: the fragment stage has no default for float."""

    language = "glsl-es"

    def local_type(self, node_width: int) -> str:
        return "highp float" if node_width == 1 else "highp vec3"

    def signature_types(self) -> tuple[str, str]:
        return "highp vec3", "highp vec3"
