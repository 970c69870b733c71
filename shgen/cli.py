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
    parser.add_argument("--debug", action="store_true", help="show the traceback of an internal error")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=ArgumentParser)
    for command in COMMANDS:
        sub = commands.add_parser(command.name, help=command.summary, description=command.summary)
        add_command_arguments(sub, command.options, command.writes_output)
    validate = commands.add_parser("validate", help="compile, run and check emitted snippets")
    validate.add_argument("files", nargs="+", metavar="FILE")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    words = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in words
    try:
        arguments = build_parser().parse_args([word for word in words if word != "--debug"])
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
    except MemoryError:
        diagnostics.discard()
        print("shgen: error: out of memory (a smaller image, a lower --order or --max-pixels help)", file=sys.stderr)
        return 2
    except RecursionError:
        diagnostics.discard()
        print("shgen: error: the input is nested too deeply to read", file=sys.stderr)
        return 2
    except Exception as error:  # no traceback for the user; --debug shows it
        if debug:
            raise
        diagnostics.discard()
        message = " ".join(f"{type(error).__name__}: {error}".split())[:500]
        print(f"shgen: error: internal error ({message}); run again with --debug for the traceback", file=sys.stderr)
        return 2
