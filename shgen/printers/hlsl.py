"""HLSL (Shader Model 5 and later; DXC and glslang's HLSL front end).

Medium precision is min16float; every constant is written through a min16float constructor so
that no literal promotes the arithmetic back to 32 bits. Run-time constants live in a cbuffer
as float4 and are converted where they are read.
"""

from __future__ import annotations

from shgen.printers.floatn import FloatNPrinter


class HLSLPrinter(FloatNPrinter):
    language = "hlsl"
    medium_base = "min16float"

    def scalar_literal(self, value: float) -> str:
        text = self.literal(value)
        return f"min16float({text})" if self.medium else text

    def select(self, fallback: str, value: str, condition: str) -> str:
        return f"({condition}) ? {value} : {fallback}"

    def medium_entry(self, source: str) -> str:
        return f"min16float3 m = (min16float3){source};"

    def uniform_element(self, index: int) -> str:
        element = f"{self.uniform_array()}[{index}]"
        return f"((min16float4){element})" if self.medium else element

    def uniform_declarations(self, count: int) -> tuple[str, ...]:
        return (f"cbuffer {self.name}_constants", "{", f"    float4 {self.uniform_array()}[{count}];", "};")

    def result_wrap(self) -> tuple[str, str]:
        return ("(float3)(", ")") if self.medium else ("", "")
