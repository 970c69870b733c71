"""One small printer per target language over the shared expression representation."""

from shgen.printers.base import Printer
from shgen.printers.glsl import GLSLESPrinter, GLSLPrinter
from shgen.printers.hlsl import HLSLPrinter, UnityHLSLPrinter
from shgen.printers.metal import MetalPrinter
from shgen.printers.wgsl import WGSLPrinter

__all__ = ["GLSLESPrinter", "GLSLPrinter", "HLSLPrinter", "MetalPrinter", "Printer", "UnityHLSLPrinter", "WGSLPrinter"]
