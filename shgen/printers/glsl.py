"""GLSL (after #version 330) and GLSL ES (after #version 300 es, no default precision)."""

from __future__ import annotations

from shgen.printers.base import ByKind, Printer


class GLSLPrinter(Printer):
    """Desktop GLSL accepts precision qualifiers and ignores them; medium still writes them, so
    the same text means the same thing on a GLES driver."""

    qualifiers = ByKind.with_medium("", "mediump ")


class GLSLESPrinter(Printer):
    """Every declaration states its precision: the fragment stage has no default for float.
    The signature is always highp; a medium body converts the normal on entry."""

    qualifiers = ByKind.with_medium("highp ", "mediump ")
