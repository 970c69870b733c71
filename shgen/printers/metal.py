"""Metal Shading Language: float literals carry the f suffix and half ones the h suffix, so no
double-precision constant appears; half bodies convert explicitly, as Metal requires.

Metal has no global uniforms: run-time constants come in a struct passed by reference, and a
second function with the plain signature passes the baked defaults."""

from __future__ import annotations

from shgen.expr import Function
from shgen.printers.base import FULL, ByKind, Printer, float_n_types


class MetalPrinter(Printer):
    scalar_types, vector_types = float_n_types(medium="half")
    literal_suffixes = ByKind.with_medium("f", "h")
    to_body = "{type}({value})"
    to_full = "{type}({value})"
    rsqrt = "rsqrt({})"
    select = "select({fallback}, {value}, {condition})"
    function_qualifier = "inline "
    uniform_array = "{name}_Constants.packed"
    uniform_elements = ByKind.with_medium("constants.packed[{index}]", "half4(constants.packed[{index}])")

    def _struct(self) -> str:
        return f"{self.name}_Constants"

    def parameters(self, function: Function) -> str:
        plain = super().parameters(function)
        return f"{plain}, constant {self._struct()}& constants" if function.uniforms else plain

    def uniform_declarations(self, count: int) -> list[str]:
        return [f"struct {self._struct()}", "{", f"    float4 packed[{count}];", "};"]

    def wrapper(self, function: Function) -> list[str]:
        if not function.uniforms:
            return []
        rows = ",\n".join(f"    float4({', '.join(self.literal(v, FULL) for v in row)})" for row in function.uniforms)
        return [
            f"constant {self._struct()} {self.name}_defaults = {{{{\n{rows}\n}}}};",
            "",
            f"inline float3 {self.name}(float3 n)",
            "{",
            f"    return {self.name}(n, {self.name}_defaults);",
            "}",
        ]
