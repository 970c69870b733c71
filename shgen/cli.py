"""shgen's command line: bake, emit, tradeoff and validate. Every failure the user can fix is
one line on stderr and exit code 2; `validate` exits 1 when a snippet disagrees with its
reference."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from shgen import __version__, diagnostics, tradeoff
from shgen.atomic import write_all_atomic, write_text_atomic
from shgen.coefficients import CoefficientSet, coefficient_file_text
from shgen.diagnostics import warn
from shgen.errors import ShgenError
from shgen.forms import FORMS, PRECISIONS
from shgen.generate import (
    HIGH_PRECISION_TOLERANCE,
    EmitRequest,
    build_with,
    constants_text,
    negativity_warning,
    snippet_text,
)
from shgen.inputs import ImageOptions, is_coefficient_file, load_coefficients
from shgen.options import BAKE_OPTIONS, DEFAULT_NAMES, EMIT_OPTIONS, MAX_ERROR, TRADEOFF_OPTIONS, Option


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit code 2 like every other bad input."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise ShgenError(f"{self.prog}: {message}")


def _add_command(
    commands: argparse._SubParsersAction,
    name: str,
    summary: str,
    options: tuple[Option, ...],
    output: bool = True,
) -> None:
    parser = commands.add_parser(name, help=summary, description=summary)
    parser.add_argument("inputs", nargs="+", metavar="INPUT", help="an image, six face images, or a coefficient file")
    for option in options:
        option.add_to(parser)
    if output:
        parser.add_argument("-o", "--output", required=True, metavar="FILE", help="the file to write")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="shgen", description="Bake SH lighting from environment maps into shader snippets.")
    parser.add_argument("--version", action="version", version=f"shgen {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_command(commands, "bake", "project an environment map onto SH and write the coefficients", BAKE_OPTIONS)
    _add_command(commands, "emit", "write a shader function with every constant folded in", (*EMIT_OPTIONS, MAX_ERROR))
    _add_command(
        commands,
        "tradeoff",
        "measure the cost and the accuracy of every variant on this map",
        TRADEOFF_OPTIONS,
        output=False,
    )
    validate = commands.add_parser("validate", help="compile, run and check emitted snippets")
    validate.add_argument("files", nargs="+", metavar="FILE")
    return parser


def image_options(arguments: argparse.Namespace) -> ImageOptions:
    return ImageOptions.from_arguments(vars(arguments))


def resolved_emit_options(arguments: argparse.Namespace, coefficients: CoefficientSet) -> dict[str, object]:
    values = {option.dest: getattr(arguments, option.dest) for option in EMIT_OPTIONS}
    values["order"] = coefficients.order
    values["name"] = arguments.name or DEFAULT_NAMES[arguments.quantity]
    if arguments.form == "packed":
        values["constants"] = arguments.constants or f"{arguments.output}.json"
    elif arguments.constants:
        raise ShgenError("--constants is for --form packed, which has run-time constants")
    return values


def run_bake(arguments: argparse.Namespace) -> int:
    coefficients = load_coefficients(arguments.inputs, arguments.order, image_options(arguments))
    write_text_atomic(Path(arguments.output), coefficient_file_text(coefficients))
    return 0


def load_for_measuring(
    arguments: argparse.Namespace, highest_order: int
) -> tuple[CoefficientSet, tradeoff.GroundTruth]:
    """The coefficients to build variants from (a file's own order, or the image projected to
    `highest_order`) and the ground truth to measure them against."""
    options = image_options(arguments)
    order = None if is_coefficient_file(arguments.inputs[0]) else highest_order
    coefficients = load_coefficients(arguments.inputs, order, options)
    return coefficients, tradeoff.ground_truth(arguments.inputs, options, arguments.quantity)


def choose_variant(arguments: argparse.Namespace) -> str:
    """--max-error: measure every variant on the map, keep the cheapest that is good enough.
    Sets the order, form and precision on `arguments`; returns the banner's account of it."""
    coefficients, truth = load_for_measuring(arguments, max(tradeoff.DEFAULT_ORDERS))
    orders = tuple(order for order in tradeoff.DEFAULT_ORDERS if order <= coefficients.order)
    measured = tradeoff.measure(
        coefficients, truth, arguments.quantity, orders, prune=arguments.prune, window=arguments.window
    )
    best = tradeoff.cheapest_within(measured, arguments.max_error)
    if best is None:
        closest = min(measured, key=lambda m: m.max_error)
        raise ShgenError(
            f"no variant reaches --max-error {arguments.max_error:g}: the best measured is"
            f" {closest.max_error:.3g} (order {closest.order}, {closest.form}, {closest.precision} precision)"
        )
    arguments.order, arguments.form, arguments.precision = best.order, best.form, best.precision
    qualifying = sum(m.max_error <= arguments.max_error for m in measured)
    account = (
        f"--max-error {arguments.max_error:g}: order {best.order}, {best.form}, {best.precision} precision,"
        f" {best.cost.scalar_ops} scalar ops, measured max error {best.max_error:.3g} against"
        f" {truth.description}; the cheapest of {qualifying} of {len(measured)} variants within it"
    )
    diagnostics.note(f"chose {account}")
    return account


def run_tradeoff(arguments: argparse.Namespace) -> int:
    orders = arguments.orders or tradeoff.DEFAULT_ORDERS
    coefficients, truth = load_for_measuring(arguments, max(orders))
    measured = tradeoff.measure(
        coefficients,
        truth,
        arguments.quantity,
        orders,
        arguments.forms or FORMS,
        arguments.precisions or PRECISIONS,
        arguments.prune,
        arguments.window,
    )
    sys.stdout.write(tradeoff.format_table(measured, truth))
    outputs = []
    if arguments.json:
        document = {
            "inputs": list(arguments.inputs),
            "quantity": arguments.quantity,
            "ground_truth": truth.description,
            "cost_rule": tradeoff.COST_RULE,
            "variants": [m.as_dict() for m in measured],
        }
        outputs.append((Path(arguments.json), json.dumps(document, indent=2) + "\n"))
    write_all_atomic(outputs)
    if arguments.plot:
        tradeoff.plot(measured, Path(arguments.plot), " ".join(Path(p).name for p in arguments.inputs))
    return 0


def run_emit(arguments: argparse.Namespace) -> int:
    chosen_by = choose_variant(arguments) if arguments.max_error is not None else ""
    # Projected again at the chosen order, as the regenerate command will: the same bytes.
    coefficients = load_coefficients(arguments.inputs, arguments.order, image_options(arguments))
    request = EmitRequest(
        tuple(arguments.inputs), arguments.output, resolved_emit_options(arguments, coefficients), chosen_by
    )
    options = request.options
    built = build_with(coefficients.values, options)
    warning = negativity_warning(built.prepared, str(options["quantity"]))
    if warning:
        warn(warning)
    if options["precision"] == "high" and built.max_error > HIGH_PRECISION_TOLERANCE:
        warn(
            f"the {options['form']} form at order {options['order']} loses digits to"
            f" cancellation: measured max error {built.max_error:.2e} of the maximum; --form recurrence"
            " stays accurate at high orders"
        )
    outputs = [(Path(arguments.output), snippet_text(request, coefficients, built))]
    if options["form"] == "packed":
        outputs.append((Path(str(options["constants"])), constants_text(request, built)))
    write_all_atomic(outputs)
    return 0


def run_validate(arguments: argparse.Namespace) -> int:
    from shgen.validation.report import validate_files

    return validate_files([Path(f) for f in arguments.files], sys.stdout)


def main(argv: Sequence[str] | None = None) -> int:
    try:
        arguments = build_parser().parse_args(argv)
        runners = {"bake": run_bake, "emit": run_emit, "tradeoff": run_tradeoff, "validate": run_validate}
        runner = runners[arguments.command]
        code = runner(arguments)
        diagnostics.flush()
        return code
    except ShgenError as error:
        diagnostics.discard()
        print(f"shgen: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        diagnostics.discard()
        return 130
