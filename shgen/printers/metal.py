"""Metal Shading Language: float literals carry the f suffix and half ones the h suffix, so no
double-precision constant appears; half bodies convert explicitly, as Metal requires.

Metal has no global uniforms: run-time constants come in a struct passed by reference, and a
second function with the plain signature passes the baked defaults."""

from __future__ import annotations

from shgen.expr import Function
from shgen.literals import float_literal
from shgen.printers.floatn import FloatNPrinter


class MetalPrinter(FloatNPrinter):
    language = "metal"
    medium_base = "half"

    @property
    def literal_suffix(self) -> str:  # type: ignore[override]
        return "h" if self.medium else "f"

    def _struct(self) -> str:
        return f"{self.name}_Constants"

    def signature(self, function: Function) -> tuple[str, str]:
        if function.uniforms:
            return "float3", f"float3 n, constant {self._struct()}& constants"
        return super().signature(function)

    def full_literal(self, value: float) -> str:
        return float_literal(value) + "f"

    def select(self, fallback: str, value: str, condition: str) -> str:
        return f"select({fallback}, {value}, {condition})"

    def medium_entry(self, source: str) -> str:
        return f"half3 m = half3({source});"

    def uniform_element(self, index: int) -> str:
        element = f"constants.packed[{index}]"
        return f"half4({element})" if self.medium else element

    def uniform_declarations(self, count: int) -> tuple[str, ...]:
        return (f"struct {self._struct()}", "{", f"    float4 packed[{count}];", "};")

    def result_wrap(self) -> tuple[str, str]:
        return ("float3(", ")") if self.medium else ("", "")

    def wrapper(self, function: Function) -> tuple[str, ...]:
        if not function.uniforms:
            return ()
        rows = ",\n".join(f"    {self.full_vector(row)}" for row in function.uniforms)
        return (
            f"constant {self._struct()} {self.name}_defaults = {{{{\n{rows}\n}}}};",
            "",
            f"inline float3 {self.name}(float3 n)",
            "{",
            f"    return {self.name}(n, {self.name}_defaults);",
            "}",
        )
