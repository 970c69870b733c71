"""`bake`'s options, the declarations several commands share (--order, --quantity, --window,
--prune: emit, tradeoff and preview), and the parser that reads options from a command line.
Each command declares its own next to it (commands/emit.py ...), so a bake imports none of the
model."""

from __future__ import annotations

import argparse
from dataclasses import dataclass

from shgen.errors import ShgenError
from shgen.fitting import DEFAULT_FIT_GRID, FIT_GRIDS
from shgen.gaussians import DEFAULT_LOBES, LOBES
from shgen.inputs import ImageOptions
from shgen.kernels import QUANTITIES
from shgen.optionset import Option, OptionSet, integer_in, nested, option, positive_integer
from shgen.windows import WINDOWS

DEFAULT_NAMES = {"radiance": "shRadiance", "irradiance": "shIrradiance", "sky": "shSky"}


def fraction(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not 0.0 <= value < 1.0:
        raise argparse.ArgumentTypeError(f"expected a fraction from 0 up to 1, got {text}")
    return value


QUANTITY = Option("--quantity", "what the function returns: E/pi, E, or the radiance field", QUANTITIES, "radiance")
WINDOW = Option(
    "--window", "band window against ringing; auto: the mildest that keeps the result non-negative", WINDOWS, "none"
)
PRUNE = Option(
    "--prune",
    "drop SH terms whose largest contribution is below this fraction of the maximum",
    parse=fraction,
    default=0.0,
    metavar="TOL",
)

ORDER = Option(
    "--order",
    "SH order N: bands 0..N-1, N*N coefficients (default 3, or a coefficient file's order)",
    parse=positive_integer("order"),
    metavar="N",
)


LOBES_OPTION = Option(
    "--lobes",
    f"the sg form's number of spherical Gaussians, {LOBES[0]} to {LOBES[-1]}",
    parse=integer_in("the number of lobes", LOBES.__contains__, f"is {LOBES[0]} to {LOBES[-1]}"),
    default=DEFAULT_LOBES,
    metavar="N",
    quiet_default=True,
)

FIT_OVER_OPTION = Option(
    "--fit-over",
    "where a fitted form is fitted: sphere (equal-area: the error over the sphere, what tradeoff measures),"
    " latlong (every pixel of a 256 x 128 latitude-longitude image alike, as Probulator fits and scores; its"
    " pole is the world's up after --rotate) or cube (every texel of a cube map alike)",
    tuple(FIT_GRIDS),
    DEFAULT_FIT_GRID,
    quiet_default=True,
)

CLAMP_OPTION = Option(
    "--clamp",
    "return max(value, 0): never negative light where the function rings below zero (one max; the forms"
    " that never go negative take none)",
    switch=True,
)


@dataclass(frozen=True)
class BakeOptions(OptionSet):
    order: int | None = option(ORDER)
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
