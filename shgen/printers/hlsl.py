"""HLSL (Shader Model 5 and later; DXC and glslang's HLSL front end).

Medium precision is min16float; every constant is written through a min16float constructor so
that no literal promotes the arithmetic back to 32 bits. Run-time constants live in a cbuffer
as float4 and are converted where they are read.
"""

from __future__ import annotations

from shgen.printers.base import ByKind, Printer, float_n_types


class HLSLPrinter(Printer):
    scalar_types, vector_types = float_n_types(medium="min16float")
    scalar_literals = ByKind.with_medium("{}", "min16float({})")
    to_body = "({type}){value}"
    to_full = "({type})({value})"
    rsqrt = "rsqrt({})"
    select = "{condition} ? {value} : {fallback}"
    uniform_elements = ByKind.with_medium("{name}_packed[{index}]", "(min16float4){name}_packed[{index}]")

    def uniform_declarations(self, count: int) -> list[str]:
        return [f"cbuffer {self.name}_constants", "{", f"    float4 {self.uniform_name()}[{count}];", "};"]


class UnityHLSLPrinter(HLSLPrinter):
    """Unity's HLSL include style: `half` for medium precision (Unity compiles it to a 16-bit
    type where the platform has one, as its own shader library does), the normal named as
    Unity's world-space normals are (`normalWS`)."""

    scalar_types, vector_types = float_n_types(medium="half")
    scalar_literals = ByKind.with_medium("{}", "half({})")
    uniform_elements = ByKind.with_medium("{name}_packed[{index}]", "(half4){name}_packed[{index}]")
    parameter = "normalWS"
