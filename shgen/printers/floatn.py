"""What HLSL and Metal share: float, float3, float4 types, a medium type of their own, rsqrt."""

from __future__ import annotations

from shgen.expr import Function
from shgen.printers.base import Printer


class FloatNPrinter(Printer):
    medium_base = ""  # min16float, half

    def _base(self) -> str:
        return self.medium_base if self.medium else "float"

    def type_name(self, node_width: int) -> str:
        return self._base() + ("" if node_width == 1 else str(node_width))

    def constructor(self, node_width: int) -> str:
        return self.type_name(node_width)

    def signature(self, function: Function) -> tuple[str, str]:
        return "float3", "float3 n"

    def full_type(self, node_width: int) -> str:
        return "float" if node_width == 1 else f"float{node_width}"

    def rsqrt(self, argument: str) -> str:
        return f"rsqrt({argument})"
