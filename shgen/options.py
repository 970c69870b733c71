"""The options of each command, typed and declared once (see optionset.py), and the parser
that reads them from a command line: the CLI's and `validate`'s re-read of a banner."""

from __future__ import annotations

import argparse
import re
from collections.abc import Callable
from dataclasses import dataclass

from shgen.errors import ShgenError
from shgen.forms import FORMS, PRECISIONS
from shgen.inputs import ImageOptions
from shgen.kernels import QUANTITIES
from shgen.languages import LANGUAGE_NAMES, reserved_by
from shgen.model import Variant
from shgen.optionset import Option, OptionSet, nested, option
from shgen.windows import WINDOWS

DEFAULT_NAMES = {"radiance": "shRadiance", "irradiance": "shIrradiance", "sky": "shSky"}
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _positive_order(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"order must be an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"order must be at least 1, got {value}")
    return value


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
    reserving = reserved_by(text)
    if reserving:
        raise argparse.ArgumentTypeError(f"{text!r} is a reserved or built-in name in {', '.join(reserving)}")
    return text


ORDER = Option(
    "--order",
    "SH order N: bands 0..N-1, N*N coefficients (default 3, or a coefficient file's order)",
    parse=_positive_order,
    metavar="N",
)
QUANTITY = Option("--quantity", "what the function returns: E/pi, E, or the radiance field", QUANTITIES, "radiance")
WINDOW = Option(
    "--window", "band window against ringing; auto: the mildest that keeps the result non-negative", WINDOWS, "none"
)
PRUNE = Option(
    "--prune",
    "drop SH terms whose largest contribution is below this fraction of the maximum",
    parse=_fraction,
    default=0.0,
    metavar="TOL",
)


@dataclass(frozen=True)
class BakeOptions(OptionSet):
    order: int | None = option(ORDER)
    image: ImageOptions = nested(ImageOptions)


@dataclass(frozen=True)
class EmitOptions(OptionSet):
    """What a snippet depends on, in the order its banner records them."""

    lang: str | None = option(Option("--lang", "target language", choices=LANGUAGE_NAMES, required=True))
    order: int | None = option(ORDER)
    form: str = option(
        Option("--form", "folded literals, packed run-time vec4 constants, or recurrences", FORMS, "folded")
    )
    precision: str = option(
        Option("--precision", "medium: mediump / min16float / half inside the function", PRECISIONS, "high")
    )
    quantity: str = option(QUANTITY)
    name: str | None = option(Option("--name", "name of the emitted function", parse=_function_name, metavar="NAME"))
    window: str = option(WINDOW)
    normalize: bool = option(
        Option(
            "--normalize",
            "normalize the normal inside the function (a zero or NaN normal then gives the band-0 value)",
            switch=True,
        )
    )
    prune: float = option(PRUNE)
    constants: str | None = option(
        Option("--constants", "where the packed form writes its values (default: OUTPUT.json)", metavar="FILE")
    )
    image: ImageOptions = nested(ImageOptions)
    # Resolved before anything is written: the banner records the variant it chose instead.
    max_error: float | None = option(
        Option(
            "--max-error",
            "emit the cheapest variant whose measured max error is at most E (overrides --order, --form and"
            " --precision)",
            parse=_fraction,
            metavar="E",
            recorded=False,
        )
    )

    @property
    def variant(self) -> Variant:
        return Variant(self.quantity, self.form, self.precision, self.prune, self.window, self.normalize)

    def resolved(self, order: int, output: str) -> EmitOptions:
        """With the order, the function name and the constants path filled in, as recorded."""
        constants = (self.constants or f"{output}.json") if self.form == "packed" else None
        return self.with_values(order=order, name=self.name or DEFAULT_NAMES[self.quantity], constants=constants)


@dataclass(frozen=True)
class TradeoffOptions(OptionSet):
    orders: tuple[int, ...] | None = option(
        Option("--orders", "orders to measure, e.g. 1-9 or 3,5,7 (default 1-9)", parse=_order_list, metavar="LIST")
    )
    forms: tuple[str, ...] | None = option(
        Option("--forms", "forms to measure (default all)", parse=_choice_list(FORMS), metavar="LIST")
    )
    precisions: tuple[str, ...] | None = option(
        Option("--precisions", "precisions to measure (default both)", parse=_choice_list(PRECISIONS), metavar="LIST")
    )
    quantity: str = option(QUANTITY)
    window: str = option(WINDOW)
    prune: float = option(PRUNE)
    json: str | None = option(Option("--json", "also write the measurements as JSON", metavar="FILE"))
    plot: str | None = option(Option("--plot", "also draw max error against cost (PNG)", metavar="FILE.png"))
    image: ImageOptions = nested(ImageOptions)


class ArgumentParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit code 2 like every other bad input."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise ShgenError(f"{self.prog}: {message}")


def add_command_arguments(parser: argparse.ArgumentParser, options: type[OptionSet], output: bool) -> None:
    parser.add_argument("inputs", nargs="+", metavar="INPUT", help="an image, six face images, or a coefficient file")
    options.add_arguments(parser)
    if output:
        parser.add_argument("-o", "--output", required=True, metavar="FILE", help="the file to write")


def parse_emit_words(words: list[str]) -> tuple[list[str], str, EmitOptions]:
    """(inputs, output, options) from the words after `shgen emit`."""
    parser = ArgumentParser(prog="shgen emit")
    add_command_arguments(parser, EmitOptions, output=True)
    arguments = parser.parse_args(words)
    return list(arguments.inputs), str(arguments.output), EmitOptions.from_values(vars(arguments))
