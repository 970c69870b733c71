"""One small printer per target language over the shared expression representation."""

from __future__ import annotations

from shgen.printers.base import PrintedFunction, Printer
from shgen.printers.glsl import GLSLESPrinter, GLSLPrinter
from shgen.printers.hlsl import HLSLPrinter
from shgen.printers.metal import MetalPrinter

PRINTERS: dict[str, type[Printer]] = {
    "glsl": GLSLPrinter,
    "glsl-es": GLSLESPrinter,
    "hlsl": HLSLPrinter,
    "metal": MetalPrinter,
}
LANGUAGES = tuple(PRINTERS)

__all__ = ["LANGUAGES", "PRINTERS", "PrintedFunction", "Printer"]
