"""HLSL (Shader Model 5 and later; DXC and glslang's HLSL front end)."""

from __future__ import annotations

from shgen.printers.base import Printer


class HLSLPrinter(Printer):
    language = "hlsl"
    scalar_type = "float"
    vector_type = "float3"
