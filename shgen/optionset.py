"""Options declared once: each is a field of a frozen dataclass that carries its command-line
declaration, so one declaration drives argparse, the banner's option list, the regenerate
command, `validate`'s re-read of it, and any other reader of option values by name."""

from __future__ import annotations

import argparse
import difflib
import functools
import os
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any, ClassVar, TypeVar

from shgen.errors import ShgenError

Self = TypeVar("Self", bound="OptionSet")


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
    recorded: bool = True  # part of what a generated file records about how it was made
    quiet_default: bool = False  # recorded only when it differs from the default (a limit, say)

    @property
    def dest(self) -> str:
        return self.flag.lstrip("-").replace("-", "_")

    @property
    def key(self) -> str:
        """The long name without dashes, as a config file or an API caller writes it."""
        return self.flag.lstrip("-")

    def add_to(self, parser: argparse._ActionsContainer, overrides: bool = False) -> None:
        """Declare it; `overrides`: not required, and absent from the namespace unless given."""
        default = argparse.SUPPRESS if overrides else (False if self.switch else self.default)
        if self.switch:
            parser.add_argument(self.flag, dest=self.dest, action="store_true", default=default, help=self.help)
            return
        parser.add_argument(
            self.flag,
            dest=self.dest,
            type=self.parse,
            choices=self.choices,
            default=default,
            metavar=self.metavar,
            required=self.required and not overrides,
            help=self.help + (f" (default {self.default})" if self.default is not None else ""),
        )

    def read(self, value: object, where: str) -> object:
        """A value given by a config file or a caller, checked as the command line would."""
        if self.switch:
            if not isinstance(value, bool):
                raise ShgenError(f"{where}: {self.key} is a switch: true or false, got {value!r}")
            return value
        if isinstance(value, bool) or value is None:
            raise ShgenError(f"{where}: {self.key} takes a value, got {value!r}")
        if isinstance(value, list | tuple):
            value = ",".join(str(item) for item in value)
        if isinstance(value, os.PathLike):
            value = os.fspath(value)
        if not isinstance(value, str | int | float):
            raise ShgenError(f"{where}: {self.key}: expected a string or a number, got {type(value).__name__}")
        try:
            parsed = self.parse(str(value))
        except (argparse.ArgumentTypeError, ValueError) as error:
            raise ShgenError(f"{where}: {self.key}: {error}") from None
        if self.choices is not None and parsed not in self.choices:
            raise ShgenError(f"{where}: {self.key}: {value!r} is not one of {', '.join(self.choices)}")
        return parsed

    def words(self, value: object) -> list[str]:
        """The value as command-line words; nothing for an unset option or an off switch."""
        if self.switch:
            return [self.flag] if value else []
        if value is None or (self.quiet_default and value == self.default):
            return []
        if isinstance(value, tuple):  # a list option (--gpu mali-g57,spirv): as it is typed
            return [self.flag, ",".join(str(item) for item in value)]
        return [self.flag, str(value)]


@dataclass(frozen=True)
class Rule:
    """A rule that joins options, declared beside them in their set's RULES: `broken` says
    why a set of values breaks it, or None. `OptionSet.consistent` checks every rule."""

    joins: tuple[str, ...]  # the flags it joins, as the reference lists them
    broken: Callable[[Any], str | None]


def integer_in(noun: str, allowed: Callable[[int], bool], rule: str) -> Callable[[str], int]:
    """A parser for a whole number that `allowed` accepts, its messages naming what it counts
    and, for a number refused, the `rule` it breaks ("must be at least 1"). A partial of
    parse_integer, not a closure made when an option is declared: each value is read by
    parse_integer itself, which mutation testing reaches."""
    return functools.partial(parse_integer, noun=noun, allowed=allowed, rule=rule)


def parse_integer(text: str, noun: str, allowed: Callable[[int], bool], rule: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{noun} must be an integer, got {text!r}") from None
    if not allowed(value):
        raise argparse.ArgumentTypeError(f"{noun} {rule}, got {value}")
    return value


def at_least_one(value: int) -> bool:
    return value >= 1


def positive_integer(noun: str) -> Callable[[str], int]:
    """A parser for a whole number of at least 1, its messages naming what it counts."""
    return integer_in(noun, at_least_one, "must be at least 1")


def nearest(key: str, valid: list[str]) -> str:
    """'; did you mean ...?' for the closest valid key, or nothing."""
    close = difflib.get_close_matches(key, sorted(set(valid)), n=1, cutoff=0.5)
    return (
        f"; did you mean {close[0]!r}?"
        if close
        else f"; valid keys: {', '.join(sorted({v.replace('_', '-') for v in valid}))}"
    )


def option(declared: Option) -> Any:
    """A dataclass field declared by its command-line option."""
    default = False if declared.switch else declared.default
    return field(default=default, metadata={"option": declared})


def nested(options: type[OptionSet]) -> Any:
    """A field holding another set of options, flattened on the command line after the rest."""
    return field(default_factory=options, metadata={"nested": options})


_KEYS: dict[type, dict[str, Option]] = {}


class OptionSet:
    """Base of the frozen dataclasses whose fields are options (or nested sets of them)."""

    RULES: ClassVar[tuple[Rule, ...]] = ()

    @classmethod
    def declared(cls) -> Iterator[Option]:
        """Every option, nested ones included, in declaration order."""
        for item in fields(cls):  # type: ignore[arg-type]
            if "nested" in item.metadata:
                yield from item.metadata["nested"].declared()
            else:
                yield item.metadata["option"]

    @classmethod
    def add_arguments(cls, parser: argparse._ActionsContainer, overrides: bool = False) -> None:
        for declared in cls.declared():
            declared.add_to(parser, overrides)

    @classmethod
    def keys(cls) -> dict[str, Option]:
        """Every option by the name a config file or a caller uses: 'max-error' or 'max_error'
        (worked out once per class: a config of a thousand probes asks for it every time)."""
        found = _KEYS.get(cls)
        if found is None:
            found = {}
            for declared in cls.declared():
                found[declared.key] = found[declared.dest] = declared
            _KEYS[cls] = found
        return found

    @classmethod
    def read_settings(
        cls, settings: Mapping[str, object], where: str, extra: tuple[str, ...] = ()
    ) -> dict[str, object]:
        """Destination name -> checked value, from settings keyed by option names. An unknown
        key is refused with its place and the nearest valid key; `extra` keys are skipped."""
        known = cls.keys()
        values: dict[str, object] = {}
        for key, value in settings.items():
            if key in extra:
                continue
            if key not in known:
                raise ShgenError(f"{where}: unknown key {key!r}{nearest(key, [*known, *extra])}")
            declared = known[key]
            values[declared.dest] = declared.read(value, where)
        return values

    @classmethod
    def from_values(cls: type[Self], values: Mapping[str, object]) -> Self:
        """The options from values by destination name (an argparse namespace's vars()); a
        name not given keeps its default."""
        chosen: dict[str, object] = {}
        for item in fields(cls):  # type: ignore[arg-type]
            if "nested" in item.metadata:
                chosen[item.name] = item.metadata["nested"].from_values(values)
            elif item.metadata["option"].dest in values:
                chosen[item.name] = values[item.metadata["option"].dest]
        return cls(**chosen)

    def values(self) -> dict[str, object]:
        """Destination name -> value, nested sets flattened."""
        found: dict[str, object] = {}
        for item in fields(self):  # type: ignore[arg-type]
            value = getattr(self, item.name)
            if "nested" in item.metadata:
                found.update(value.values())
            else:
                found[item.metadata["option"].dest] = value
        return found

    def words(self) -> list[str]:
        """The recorded options as command-line words, every one spelled out, in order."""
        values = self.values()
        return [
            word for declared in self.declared() if declared.recorded for word in declared.words(values[declared.dest])
        ]

    def checked(self: Self, where: str) -> Self:
        """The options themselves, when every value is one their declarations take (an options
        object built by hand, EmitOptions(gpu="spirv") say, never reached a parser): each value
        must read back from its own command-line spelling as itself."""
        values = self.values()
        for declared in self.declared():
            value = values[declared.dest]
            if value is None:
                if declared.default is not None:
                    raise ShgenError(f"{where}: {declared.key} takes a value, got None")
                continue
            if declared.switch:
                if not isinstance(value, bool):
                    raise ShgenError(f"{where}: {declared.key} is a switch: true or false, got {value!r}")
                continue
            words = declared.words(value)
            if not words:  # the default of an option recorded only when it differs
                continue
            if declared.read(words[1], where) != value:
                raise ShgenError(f"{where}: {declared.key}: {str(value)[:60]!r} is not a value it takes")
        return self

    def consistent(self: Self) -> Self:
        """The options themselves, when they keep every rule of their set and of the sets
        nested in it: the one place a rule joining options is checked."""
        for item in fields(self):  # type: ignore[arg-type]
            if "nested" in item.metadata:
                getattr(self, item.name).consistent()
        for rule in self.RULES:
            reason = rule.broken(self)
            if reason is not None:
                raise ShgenError(reason)
        return self

    def with_values(self: Self, **changes: object) -> Self:
        return replace(self, **changes)  # type: ignore[type-var]
