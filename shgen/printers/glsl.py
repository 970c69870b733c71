"""GLSL (after #version 330) and GLSL ES (after #version 300 es, no default precision)."""

from __future__ import annotations

from shgen.expr import Function
from shgen.printers.base import Printer


class GLSLPrinter(Printer):
    """Desktop GLSL accepts precision qualifiers and ignores them; medium still writes them, so
    the same text means the same thing on a GLES driver."""

    language = "glsl"

    def _qualifier(self) -> str:
        return "mediump " if self.medium else ""

    def type_name(self, node_width: int) -> str:
        return self._qualifier() + super().type_name(node_width)

    def uniform_declarations(self, count: int) -> tuple[str, ...]:
        return (f"uniform {self.type_name(4)} {self.uniform_array()}[{count}];",)


class GLSLESPrinter(GLSLPrinter):
    """Every declaration states its precision: the fragment stage has no default for float.
    The signature is always highp; a medium body converts the normal on entry."""

    language = "glsl-es"

    def _qualifier(self) -> str:
        return "mediump " if self.medium else "highp "

    def signature(self, function: Function) -> tuple[str, str]:
        return "highp vec3", "highp vec3 n"

    def full_type(self, node_width: int) -> str:
        return "highp " + super().full_type(node_width)

    def full_vector(self, values: tuple[float, ...]) -> str:
        return f"vec{len(values)}({', '.join(self.full_literal(v) for v in values)})"
