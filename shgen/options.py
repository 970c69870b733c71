"""Every command-line option, declared once: it drives argparse, the banner and `validate`."""

from __future__ import annotations

import argparse
import re
from collections.abc import Callable
from dataclasses import dataclass

from shgen.forms import FORMS, PRECISIONS
from shgen.images import COLORSPACES, NONFINITE_POLICIES
from shgen.kernels import QUANTITIES
from shgen.layouts import LAYOUTS
from shgen.printers import LANGUAGES


def _positive_order(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"order must be an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"order must be at least 1, got {value}")
    return value


_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _fraction(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not 0.0 <= value < 1.0:
        raise argparse.ArgumentTypeError(f"expected a fraction from 0 up to 1, got {text}")
    return value


def _function_name(text: str) -> str:
    if not _IDENTIFIER.match(text) or text.startswith(("gl_", "__")):
        raise argparse.ArgumentTypeError(f"{text!r} is not a usable shader function name")
    return text


@dataclass(frozen=True)
class Option:
    flag: str
    help: str
    choices: tuple[str, ...] | None = None
    default: object = None
    parse: Callable[[str], object] = str
    metavar: str | None = None
    required: bool = False

    @property
    def dest(self) -> str:
        return self.flag.lstrip("-").replace("-", "_")

    def add_to(self, parser: argparse.ArgumentParser) -> None:
        parser.add_argument(
            self.flag,
            dest=self.dest,
            type=self.parse,
            choices=self.choices,
            default=self.default,
            metavar=self.metavar,
            required=self.required,
            help=self.help + (f" (default {self.default})" if self.default is not None else ""),
        )


LANG = Option("--lang", "target language", choices=LANGUAGES, required=True)
ORDER = Option(
    "--order",
    "SH order N: bands 0..N-1, N*N coefficients (default 3, or a coefficient file's order)",
    parse=_positive_order,
    metavar="N",
)
QUANTITY = Option(
    "--quantity", "what the function returns: E/pi, E, or the radiance field", QUANTITIES, "radiance"
)
NAME = Option("--name", "name of the emitted function", parse=_function_name, metavar="NAME")
FORM = Option("--form", "folded literals, packed run-time vec4 constants, or recurrences", FORMS, "folded")
PRECISION = Option(
    "--precision", "medium: mediump / min16float / half inside the function", PRECISIONS, "high"
)
PRUNE = Option(
    "--prune",
    "drop SH terms whose largest contribution is below this fraction of the maximum",
    parse=_fraction,
    default=0.0,
    metavar="TOL",
)
CONSTANTS = Option(
    "--constants", "where the packed form writes its values (default: OUTPUT.json)", metavar="FILE"
)
MAX_ERROR = Option(
    "--max-error",
    "emit the cheapest variant whose measured max error is at most E (overrides --order,"
    " --form and --precision)",
    parse=_fraction,
    metavar="E",
)
LAYOUT = Option("--layout", "image layout; auto detects it from the shape", LAYOUTS, "auto")
COLORSPACE = Option(
    "--colorspace", "encoding of 8/16-bit images; HDR files are always linear", COLORSPACES, "auto"
)
NONFINITE = Option("--nonfinite", "what to do with NaN or infinite texels", NONFINITE_POLICIES, "error")

IMAGE_OPTIONS = (LAYOUT, COLORSPACE, NONFINITE)
BAKE_OPTIONS = (ORDER, *IMAGE_OPTIONS)
# What a snippet depends on, recorded in its banner; --max-error is resolved before that.
EMIT_OPTIONS = (LANG, ORDER, FORM, PRECISION, QUANTITY, NAME, PRUNE, CONSTANTS, *IMAGE_OPTIONS)

DEFAULT_NAMES = {"radiance": "shRadiance", "irradiance": "shIrradiance", "sky": "shSky"}


def command_line(options: tuple[Option, ...], values: dict[str, object]) -> list[str]:
    """The options as arguments, every one spelled out, in declaration order."""
    words: list[str] = []
    for option in options:
        value = values.get(option.dest)
        if value is not None:
            words += [option.flag, str(value)]
    return words
