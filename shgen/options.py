"""Every command-line option, declared once: it drives argparse, the banner and `validate`."""

from __future__ import annotations

import argparse
import re
from collections.abc import Callable
from dataclasses import dataclass

from shgen.forms import FORMS, PRECISIONS
from shgen.images import COLORSPACES, NEGATIVE_POLICIES, NONFINITE_POLICIES
from shgen.kernels import QUANTITIES
from shgen.layouts import LAYOUTS
from shgen.printers import LANGUAGES
from shgen.windows import WINDOWS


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


def _order_list(text: str) -> tuple[int, ...]:
    """'1-9', '3,5,7' or '1-3,9'."""
    orders: list[int] = []
    try:
        for part in text.split(","):
            low, _, high = part.partition("-")
            orders += range(int(low), int(high or low) + 1)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected orders like 1-9 or 3,5,7, got {text!r}") from None
    if not orders or min(orders) < 1:
        raise argparse.ArgumentTypeError(f"orders must be at least 1, got {text!r}")
    return tuple(sorted(set(orders)))


def _choice_list(choices: tuple[str, ...]) -> Callable[[str], tuple[str, ...]]:
    def parse(text: str) -> tuple[str, ...]:
        picked = tuple(dict.fromkeys(word.strip() for word in text.split(",") if word.strip()))
        unknown = [word for word in picked if word not in choices]
        if unknown or not picked:
            raise argparse.ArgumentTypeError(f"expected some of {', '.join(choices)}, got {text!r}")
        return picked

    return parse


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
    switch: bool = False  # a flag without a value, off unless given

    @property
    def dest(self) -> str:
        return self.flag.lstrip("-").replace("-", "_")

    def add_to(self, parser: argparse.ArgumentParser) -> None:
        if self.switch:
            parser.add_argument(self.flag, dest=self.dest, action="store_true", help=self.help)
            return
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
QUANTITY = Option("--quantity", "what the function returns: E/pi, E, or the radiance field", QUANTITIES, "radiance")
NAME = Option("--name", "name of the emitted function", parse=_function_name, metavar="NAME")
FORM = Option("--form", "folded literals, packed run-time vec4 constants, or recurrences", FORMS, "folded")
PRECISION = Option("--precision", "medium: mediump / min16float / half inside the function", PRECISIONS, "high")
PRUNE = Option(
    "--prune",
    "drop SH terms whose largest contribution is below this fraction of the maximum",
    parse=_fraction,
    default=0.0,
    metavar="TOL",
)
CONSTANTS = Option("--constants", "where the packed form writes its values (default: OUTPUT.json)", metavar="FILE")
MAX_ERROR = Option(
    "--max-error",
    "emit the cheapest variant whose measured max error is at most E (overrides --order, --form and --precision)",
    parse=_fraction,
    metavar="E",
)
WINDOW = Option(
    "--window", "band window against ringing; auto: the mildest that keeps the result non-negative", WINDOWS, "none"
)
NORMALIZE = Option(
    "--normalize",
    "normalize the normal inside the function (a zero or NaN normal then gives the band-0 value)",
    switch=True,
)
NEGATIVE = Option(
    "--negative", "negative texels: keep them (with a warning) or clamp them to 0", NEGATIVE_POLICIES, "keep"
)
LAYOUT = Option("--layout", "image layout; auto detects it from the shape", LAYOUTS, "auto")
COLORSPACE = Option("--colorspace", "encoding of 8/16-bit images; HDR files are always linear", COLORSPACES, "auto")
NONFINITE = Option("--nonfinite", "what to do with NaN or infinite texels", NONFINITE_POLICIES, "error")

ORDERS = Option("--orders", "orders to measure, e.g. 1-9 or 3,5,7 (default 1-9)", parse=_order_list, metavar="LIST")
FORMS_TO_MEASURE = Option("--forms", "forms to measure (default all)", parse=_choice_list(FORMS), metavar="LIST")
PRECISIONS_TO_MEASURE = Option(
    "--precisions", "precisions to measure (default both)", parse=_choice_list(PRECISIONS), metavar="LIST"
)
JSON_REPORT = Option("--json", "also write the measurements as JSON", metavar="FILE")
PLOT = Option("--plot", "also draw max error against cost (PNG)", metavar="FILE.png")

IMAGE_OPTIONS = (LAYOUT, COLORSPACE, NONFINITE, NEGATIVE)
BAKE_OPTIONS = (ORDER, *IMAGE_OPTIONS)
# What a snippet depends on, recorded in its banner; --max-error is resolved before that.
EMIT_OPTIONS = (LANG, ORDER, FORM, PRECISION, QUANTITY, NAME, WINDOW, NORMALIZE, PRUNE, CONSTANTS, *IMAGE_OPTIONS)

TRADEOFF_OPTIONS = (
    ORDERS,
    FORMS_TO_MEASURE,
    PRECISIONS_TO_MEASURE,
    QUANTITY,
    WINDOW,
    PRUNE,
    JSON_REPORT,
    PLOT,
    *IMAGE_OPTIONS,
)

DEFAULT_NAMES = {"radiance": "shRadiance", "irradiance": "shIrradiance", "sky": "shSky"}


def command_line(options: tuple[Option, ...], values: dict[str, object]) -> list[str]:
    """The options as arguments, every one spelled out, in declaration order."""
    words: list[str] = []
    for option in options:
        value = values.get(option.dest)
        if option.switch:
            words += [option.flag] if value else []
        elif value is not None:
            words += [option.flag, str(value)]
    return words
