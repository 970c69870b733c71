"""shgen's command line: bake, emit, tradeoff and validate. Every failure the user can fix is
one line on stderr and exit code 2; `validate` exits 1 when a snippet disagrees with its
reference."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from shgen import diagnostics
from shgen.commands.bake import run_bake
from shgen.commands.emit import run_emit
from shgen.commands.tradeoff import run_tradeoff
from shgen.commands.validate import run_validate
from shgen.errors import ShgenError
from shgen.options import ArgumentParser, BakeOptions, EmitOptions, TradeoffOptions, add_command_arguments
from shgen.optionset import OptionSet
from shgen.version import __version__


@dataclass(frozen=True)
class Command:
    name: str
    summary: str
    options: type[OptionSet]
    writes_output: bool
    run: Callable[[argparse.Namespace], int]


def _options(arguments: argparse.Namespace, options: type[OptionSet]):
    return options.from_values(vars(arguments))


COMMANDS = (
    Command(
        "bake",
        "project an environment map onto SH and write the coefficients",
        BakeOptions,
        True,
        lambda a: run_bake(a.inputs, a.output, _options(a, BakeOptions)),
    ),
    Command(
        "emit",
        "write a shader function with every constant folded in",
        EmitOptions,
        True,
        lambda a: run_emit(a.inputs, a.output, _options(a, EmitOptions)),
    ),
    Command(
        "tradeoff",
        "measure the cost and the accuracy of every variant on this map",
        TradeoffOptions,
        False,
        lambda a: run_tradeoff(a.inputs, _options(a, TradeoffOptions)),
    ),
)


def build_parser() -> argparse.ArgumentParser:
    parser = ArgumentParser(prog="shgen", description="Bake SH lighting from environment maps into shader snippets.")
    parser.add_argument("--version", action="version", version=f"shgen {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=ArgumentParser)
    for command in COMMANDS:
        sub = commands.add_parser(command.name, help=command.summary, description=command.summary)
        add_command_arguments(sub, command.options, command.writes_output)
    validate = commands.add_parser("validate", help="compile, run and check emitted snippets")
    validate.add_argument("files", nargs="+", metavar="FILE")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:
        arguments = build_parser().parse_args(argv)
        if arguments.command == "validate":
            code = run_validate(arguments.files, sys.stdout)
        else:
            code = next(c for c in COMMANDS if c.name == arguments.command).run(arguments)
        diagnostics.flush()
        return code
    except ShgenError as error:
        diagnostics.discard()
        print(f"shgen: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        diagnostics.discard()
        return 130
