"""Metal Shading Language: literals carry the f suffix so no double-precision constant appears."""

from __future__ import annotations

from shgen.printers.base import Printer


class MetalPrinter(Printer):
    language = "metal"
    scalar_type = "float"
    vector_type = "float3"
    literal_suffix = "f"
