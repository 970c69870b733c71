"""shgen's command line. Exit codes: 0 success, 1 findings (a snippet that disagrees with its
reference, a file that drifted), 2 usage or input errors; every failure the user can fix is
one line on stderr. Each command's modules are imported when it runs, so a bake does not pay
for the printers, the toolchain or matplotlib."""

from __future__ import annotations

import argparse
import errno
import functools
import importlib
import os
import signal
import sys
from collections.abc import Callable, Sequence
from typing import NamedTuple

from shgen import diagnostics
from shgen.atomic import escaped
from shgen.errors import ShgenError, Stopped
from shgen.version import __version__


class Command(NamedTuple):
    name: str
    summary: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


def _options_class(where: str) -> type:
    """An options class named "module:Class", imported when a command needs it."""
    module, _, name = where.partition(":")
    return getattr(importlib.import_module(module), name)  # type: ignore[no-any-return]


def add_map_arguments(parser: argparse.ArgumentParser, options: str) -> None:
    from shgen.options import add_command_arguments

    add_command_arguments(parser, _options_class(options), output=True)


def run_map_command(name: str, options: str, arguments: argparse.Namespace) -> int:
    from shgen import api

    chosen = _options_class(options).from_values(vars(arguments))  # type: ignore[attr-defined]
    getattr(api, name)(arguments.inputs, output=arguments.output, options=chosen)
    return 0


def _map_command(name: str, summary: str, options: str) -> Command:
    """A command that reads INPUT... with one options class ("module:Class") and writes -o FILE
    through the API function of its name (bake, emit, export, preview); partials of the two
    functions above, not closures made when the table of commands is."""
    return Command(
        name,
        summary,
        functools.partial(add_map_arguments, options=options),
        functools.partial(run_map_command, name, options),
    )


def _formats(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--format", choices=("text", "json"), default="text", help="report as text or JSON")


def _config_arguments(parser: argparse.ArgumentParser) -> None:
    from shgen.commands.emit import EmitOptions

    parser.add_argument("--config", metavar="FILE", help="the project config (default: shgen.toml or pyproject.toml)")
    _formats(parser)
    overrides = parser.add_argument_group("options that override the config file")
    EmitOptions.add_arguments(overrides, overrides=True)


def _overrides(arguments: argparse.Namespace) -> dict[str, object]:
    from shgen.commands.emit import EmitOptions

    return {o.dest: getattr(arguments, o.dest) for o in EmitOptions.declared() if hasattr(arguments, o.dest)}


def _import_arguments(parser: argparse.ArgumentParser) -> None:
    from shgen.commands.profiles import ImportOptions

    parser.add_argument("file", metavar="FILE", help="an engine's file (see --profile)")
    ImportOptions.add_arguments(parser)
    parser.add_argument("-o", "--output", required=True, metavar="FILE", help="the coefficient file to write")


def _run_import(arguments: argparse.Namespace) -> int:
    from shgen import api
    from shgen.commands.profiles import ImportOptions

    api.import_coefficients(arguments.file, output=arguments.output, options=ImportOptions.from_values(vars(arguments)))
    return 0


def _tradeoff_arguments(parser: argparse.ArgumentParser) -> None:
    from shgen.commands.tradeoff import TradeoffOptions
    from shgen.options import add_command_arguments

    add_command_arguments(parser, TradeoffOptions, output=False)


def _run_tradeoff(arguments: argparse.Namespace) -> int:
    from shgen import api
    from shgen.commands.tradeoff import TradeoffOptions

    result = api.tradeoff(arguments.inputs, options=TradeoffOptions.from_values(vars(arguments)))
    sys.stdout.write(result.table())
    return 0


def _validate_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE")
    parser.add_argument(
        "--browser", action="store_true", help="run GLSL ES snippets in WebGL2 in headless Chromium (selenium)"
    )
    _formats(parser)


def _run_validate(arguments: argparse.Namespace) -> int:
    from shgen import api
    from shgen.commands.validate import report

    outcomes = api.validate_all(arguments.files, browser=arguments.browser)
    sys.stdout.write(report(outcomes, arguments.format))
    return 0 if all(outcome.ok for outcome in outcomes) else 1


def _build_arguments(parser: argparse.ArgumentParser) -> None:
    from shgen.optionset import positive_integer

    parser.add_argument(
        "--jobs",
        type=positive_integer("the number of jobs"),
        default=1,
        metavar="N",
        help="probes built at once (processes)",
    )
    parser.add_argument("--scheduler", metavar="ADDRESS", help="a dask.distributed scheduler to build on")
    parser.add_argument(
        "--scheduler-timeout",
        type=float,
        default=60.0,
        metavar="S",
        help="fail the probes a cluster has when it has had no worker for S seconds (default 60)",
    )
    parser.add_argument("--no-cache", action="store_true", help="project every input again")
    parser.add_argument("--quiet", action="store_true", help="no progress")
    _config_arguments(parser)


def _run_build(arguments: argparse.Namespace) -> int:
    from shgen.commands.build import run_build

    return run_build(
        arguments.config,
        _overrides(arguments),
        jobs=arguments.jobs,
        scheduler=arguments.scheduler,
        scheduler_timeout=arguments.scheduler_timeout,
        use_cache=not arguments.no_cache,
        output_format=arguments.format,
        quiet=arguments.quiet,
    )


def _run_check(arguments: argparse.Namespace) -> int:
    from shgen.commands.build import run_check

    return run_check(arguments.config, _overrides(arguments), output_format=arguments.format)


COMMANDS = (
    _map_command("bake", "project an environment map onto SH and write the coefficients", "shgen.options:BakeOptions"),
    _map_command("emit", "write a shader function with every constant folded in", "shgen.commands.emit:EmitOptions"),
    _map_command("export", "write the coefficients as an engine stores them", "shgen.commands.profiles:ExportOptions"),
    Command("import", "read an engine's coefficients into a coefficient file", _import_arguments, _run_import),
    Command(
        "tradeoff", "measure the cost and the accuracy of every variant on this map", _tradeoff_arguments, _run_tradeoff
    ),
    Command("validate", "compile, run and check emitted snippets", _validate_arguments, _run_validate),
    _map_command(
        "preview",
        "write an HTML page that shows each variant's lit sphere and error",
        "shgen.commands.preview:PreviewOptions",
    ),
    Command("build", "write every output of a project config", _build_arguments, _run_build),
    Command(
        "check", "compare a project's files with what it would build, byte for byte", _config_arguments, _run_check
    ),
)


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser; with `command`, only that command is declared (and its modules imported):
    a run needs no other, and declaring them all took most of a short command's time."""
    from shgen.options import ArgumentParser

    parser = ArgumentParser(prog="shgen", description="Bake SH lighting from environment maps into shader snippets.")
    parser.add_argument("--version", action="version", version=f"shgen {__version__}")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an internal error")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=ArgumentParser)
    for entry in COMMANDS:
        if command is None or entry.name == command:
            entry.add_arguments(commands.add_parser(entry.name, help=entry.summary, description=entry.summary))
    return parser


def command_reference() -> str:
    """docs/cli.md: `shgen --help` and every command's help, as the parser prints them (at a
    fixed width, so that the page does not depend on the terminal)."""
    os.environ["COLUMNS"] = "100"
    lines = [
        "# Command reference",
        "",
        "Generated from the argument parser by `scripts/figures.py --cli`; do not edit.",
        "tests/values/test_command_reference.py fails when this page and the parser disagree.",
        "",
        "```text",
        build_parser().format_help().rstrip(),
        "```",
    ]
    for command in COMMANDS:
        parser = build_parser(command.name)
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        lines += ["", f"## shgen {command.name}", "", command.summary[0].upper() + command.summary[1:] + ".", ""]
        lines += ["```text", sub.choices[command.name].format_help().rstrip(), "```"]
    return "\n".join(lines) + "\n"


STOP_SIGNALS = (signal.SIGTERM, signal.SIGINT)


# The stop signals that came during this main(): a stop that lands inside code which catches
# and wraps whatever it meets (numpy's import turns any error in loading its C extension into an
# ImportError) reaches main() as another error, and is still a stop.
_received: list[int] = []


def _stop(signum: int, frame: object) -> None:
    _received.append(signum)
    raise Stopped(signum)


def _catch_stop_signals() -> dict[int, object]:
    """SIGTERM and SIGINT raise Stopped; the handlers they had, to put back (none where this is
    not the main thread of an embedding host, whose signals are its own)."""
    previous: dict[int, object] = {}
    try:
        for number in STOP_SIGNALS:
            previous[number] = signal.signal(number, _stop)
    except ValueError:
        pass
    return previous


class _GuardedOutput:
    """Standard output as a command writes it: a closed descriptor, a full disk (/dev/full) or a
    closed pipe is one error line, not a traceback."""

    def __init__(self, stream: object) -> None:
        self.stream = stream

    def write(self, text: str) -> int:
        try:
            if self.stream is None:
                raise OSError(errno.EBADF, os.strerror(errno.EBADF))
            return self.stream.write(text)  # type: ignore[attr-defined]
        except (OSError, ValueError) as error:
            raise _unwritable(error) from None

    def flush(self) -> None:
        try:
            if self.stream is not None:
                self.stream.flush()  # type: ignore[attr-defined]
        except (OSError, ValueError) as error:
            raise _unwritable(error) from None

    def isatty(self) -> bool:
        return self.stream is not None and self.stream.isatty()  # type: ignore[attr-defined]

    def __getattr__(self, name: str) -> object:
        return getattr(self.stream, name)


def _unwritable(error: OSError | ValueError) -> ShgenError:
    return ShgenError(f"cannot write to standard output: {getattr(error, 'strerror', None) or error}")


def _say(line: str) -> None:
    """One line on stderr, where there is a stderr to say it on."""
    try:
        if sys.stderr is not None:
            print(escaped(line), file=sys.stderr)
    except (OSError, ValueError):
        pass  # nowhere to say it: the exit code still tells


def main(argv: Sequence[str] | None = None) -> int:
    words = list(sys.argv[1:] if argv is None else argv)
    given_stdout = sys.stdout
    sys.stdout = _GuardedOutput(given_stdout)  # type: ignore[assignment]
    debug = "--debug" in words
    named = next((w for w in words if w in {c.name for c in COMMANDS}), None)
    if {"-h", "--help"} & set(words[: words.index(named)] if named else words):
        named = None  # the tool's own help lists every command
    _received.clear()
    previous = _catch_stop_signals()
    try:
        # --debug may stand anywhere (before or after the command), like the tool's own flag.
        arguments = build_parser(named).parse_args([word for word in words if word != "--debug"])
        code = next(c for c in COMMANDS if c.name == arguments.command).run(arguments)
        sys.stdout.flush()  # a full disk shows here, while the error can still be said
        diagnostics.flush()
        return code
    except (Exception, Stopped, KeyboardInterrupt) as error:
        try:
            diagnostics.discard()
            if _received:  # whatever it became on the way, a stop (the first one's code)
                return Stopped(_received[0]).exit_code
            return _failure(error, debug)
        except Stopped as stop:  # a stop while the failure is being said
            return Stopped(_received[0]).exit_code if _received else stop.exit_code
    finally:
        sys.stdout = given_stdout  # type: ignore[assignment]
        for number, handler in previous.items():
            signal.signal(number, handler)  # type: ignore[arg-type]


def _failure(error: BaseException, debug: bool) -> int:
    """The exit code of a command that raised `error`, its one line said."""
    if isinstance(error, Stopped):
        return error.exit_code
    if isinstance(error, KeyboardInterrupt):
        return 130
    if isinstance(error, ShgenError):
        _say(f"shgen: error: {error}")
    elif isinstance(error, MemoryError):
        _say("shgen: error: out of memory (a smaller image, a lower --order or --max-pixels help)")
    elif isinstance(error, RecursionError):
        _say("shgen: error: the input is nested too deeply to read")
    elif debug:  # no traceback for the user; --debug shows it
        raise error
    else:
        message = " ".join(f"{type(error).__name__}: {error}".split())[:500]
        _say(f"shgen: error: internal error ({message}); run again with --debug for the traceback")
    return 2


def run() -> None:
    """The `shgen` program: main(), then exit at once. Every file is closed and stdout and
    stderr are flushed by then, so the interpreter's teardown of its modules (tens of ms that
    a pipeline pays per call) is skipped; the exit code is main()'s."""
    code = main()
    from shgen.toolchain.tools import close_all

    close_all()  # the browser and the WebGPU worker, which os._exit would leave running
    for stream in (sys.stdout, sys.stderr):
        try:
            if stream is not None:  # None: the descriptor was closed before shgen started
                stream.flush()
        except (OSError, ValueError):  # a closed pipe: the code still stands
            code = code or 2
    os._exit(code)
