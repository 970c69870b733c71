"""The printed code groups exactly as the expression tree does, with no parenthesis to spare.

Every statement of every language, form, precision and --normalize is parsed here by the C
grammar's own precedence rules (postfix, prefix cast, * /, + -, >, ?:; left-associative), a
parser that shares nothing with the printers, and the parsed function is evaluated in float64
and compared with the reference's SH sum: a missing parenthesis changes the value. A pair is
needed exactly when taking it out changes the parse; every grouping pair must be needed."""

from __future__ import annotations

import json
import operator
import re
from pathlib import Path

import numpy as np
import pytest
import reference

from shgen.languages import LANGUAGES
from shgen.model import Variant, build

NORMALS = reference.check_normals(32)
DATA = Path(__file__).resolve().parent.parent / "data"
TOKEN = re.compile(r"\s*(\d+\.\d*(?:e[+-]?\d+)?[fh]?|\d+(?:e[+-]?\d+)?[fh]?|[A-Za-z_]\w*|[-+*/>?:()\[\],.])")
BINARY = {"?": 1, ">": 5, "+": 10, "-": 10, "*": 20, "/": 20}
CAST, POSTFIX = 30, 40
OPERATORS = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv, ">": operator.gt}


class Parser:
    """A Pratt parser over tokens; groups are transparent in the tree it returns."""

    def __init__(self, tokens: list[str]) -> None:
        self.tokens, self.at = tokens, 0
        self.groups: list[tuple[int, int]] = []  # (open, close) token indices of grouping pairs

    def peek(self) -> str | None:
        return self.tokens[self.at] if self.at < len(self.tokens) else None

    def take(self, expected: str | None = None) -> str:
        token = self.peek()
        if token is None or (expected is not None and token != expected):
            raise SyntaxError(f"expected {expected}, found {token}")
        self.at += 1
        return token

    def whole(self) -> object:
        tree = self.expression(0)
        if self.peek() is not None:
            raise SyntaxError(f"left over: {self.tokens[self.at :]}")
        return tree

    def expression(self, floor: int) -> object:
        left = self.prefix()
        while (token := self.peek()) is not None:
            if token in ".[" and floor < POSTFIX:
                self.take()
                left = ("swizzle", left, self.take()) if token == "." else ("index", left, self.expression(0))
                if token == "[":
                    self.take("]")
            elif token in BINARY and BINARY[token] > floor:
                self.take()
                if token == "?":
                    value = self.expression(0)
                    self.take(":")
                    left = ("?", left, value, self.expression(BINARY["?"] - 1))  # right-associative
                else:
                    left = (token, left, self.expression(BINARY[token]))
            else:
                break
        return left

    def _at_cast(self) -> bool:
        """After "(": a type name, ")", then the start of an operand (a name, a number, "(")."""
        ahead = self.tokens[self.at : self.at + 3]
        return (
            len(ahead) == 3
            and re.fullmatch(r"[A-Za-z_]\w*", ahead[0]) is not None
            and ahead[1] == ")"
            and re.fullmatch(r"[A-Za-z_]\w*|\(|\d.*", ahead[2]) is not None
        )

    def prefix(self) -> object:
        token = self.take()
        if token == "-":
            return ("neg", self.expression(CAST))
        if token == "(":
            if self._at_cast():
                kind = self.take()
                self.take(")")
                return ("cast", kind, self.expression(CAST))
            opened = self.at - 1
            inner = self.expression(0)
            self.take(")")
            self.groups.append((opened, self.at - 1))
            return inner
        if self.peek() == "(" and re.fullmatch(r"[A-Za-z_]\w*", token):
            self.take("(")
            arguments = []
            while self.peek() != ")":
                arguments.append(self.expression(0))
                if self.peek() == ",":
                    self.take(",")
            self.take(")")
            return ("call", token, tuple(arguments))
        return token


def _parse(tokens: list[str]) -> tuple[object, list[tuple[int, int]]]:
    parser = Parser(tokens)
    return parser.whole(), parser.groups


def _expressions(code: str) -> list[str]:
    """The right-hand side of every statement in the function's body."""
    start = code.index("{", code.index("("))
    body = code[start + 1 : code.index("\n}", start)]
    found: list[str] = []
    for statement in body.split(";"):
        statement = " ".join(statement.split())
        if statement.startswith("return "):
            found.append(statement[len("return ") :])
        elif " = " in statement:
            found.append(statement.split(" = ", 1)[1])
    assert found, code
    return found


def _plain(expression: str) -> str:
    """WGSL's generic type names (vec3<f32>) as one word (vec3_f32): type syntax, not grouping."""
    return re.sub(r"\b(vec\d)<(f16|f32)>", r"\1_\2", expression)


def redundant_groups(expression: str) -> list[str]:
    expression = _plain(expression)
    tokens = TOKEN.findall(expression)
    assert "".join(tokens) == expression.replace(" ", ""), expression
    tree, groups = _parse(tokens)
    spare = []
    for opened, closed in groups:
        trimmed = [t for k, t in enumerate(tokens) if k not in (opened, closed)]
        try:
            if _parse(trimmed)[0] == tree:
                spare.append(" ".join(tokens[opened : closed + 1]))
        except SyntaxError:
            pass
    return spare


def test_the_parser_knows_which_parentheses_matter() -> None:
    assert redundant_groups("(a + b) * c") == []
    assert redundant_groups("a + (b * c)") == ["( b * c )"]
    assert redundant_groups("a - (b - c)") == []
    assert redundant_groups("(a - b) - c") == ["( a - b )"]
    assert redundant_groups("((half4)x[0]).xyz * y") == []
    assert redundant_groups("dot(((half4)x[0]), m)") == ["( ( half4 ) x [ 0 ] )"]
    assert redundant_groups("(c > 0.0) ? a + b : d") == ["( c > 0.0 )"]
    assert redundant_groups("(float3)(a + b)") == []


def _number(token: str) -> float:
    return float(token.rstrip("fh"))


def evaluate(code: str, normals: np.ndarray, uniforms: np.ndarray) -> np.ndarray:
    """Run the function's statements on (K, 3) normals: every value a (K, width) array."""
    env: dict[str, np.ndarray] = {"n": normals, "normalWS": normals}  # the Unity include's name for it
    start = code.index("{", code.index("("))
    body = code[start + 1 : code.index("\n}", start)]
    for statement in body.split(";"):
        statement = " ".join(statement.split())
        if not statement:
            continue
        if statement.startswith("return "):
            return value_of(_parse(TOKEN.findall(_plain(statement[len("return ") :])))[0], env, uniforms)
        left, right = statement.split(" = ", 1)
        name = left.split()[1].rstrip(":") if left.startswith("let ") else left.split()[-1]  # WGSL: let name: type
        env[name] = value_of(_parse(TOKEN.findall(_plain(right)))[0], env, uniforms)
    raise AssertionError("no return")


def value_of(tree: object, env: dict[str, np.ndarray], uniforms: np.ndarray) -> np.ndarray:
    count = len(env["n"])

    def of(node: object) -> np.ndarray:
        if isinstance(node, str):
            if node in env:
                return env[node]
            return np.full((count, 1), _number(node))
        head, *rest = node  # type: ignore[misc]
        if head == "neg":
            return -of(rest[0])
        if head in "+-*/>":
            a, b = of(rest[0]), of(rest[1])
            return OPERATORS[head](a, b)
        if head == "?":
            return np.where(of(rest[0]), of(rest[1]), of(rest[2]))
        if head == "cast":  # a conversion keeps the width: (half4) of a half3 does not compile
            converted = of(rest[1])
            width = int(rest[0][-1]) if rest[0][-1].isdigit() else 1
            assert converted.shape[1] == width, f"({rest[0]}) of a value of width {converted.shape[1]}"
            return converted
        if head == "index":  # the packed array, by whatever name the language gives it
            return np.broadcast_to(uniforms[int(rest[1])], (count, 4))
        if head == "swizzle":
            if rest[0] == "constants":
                return "packed"  # type: ignore[return-value]
            base = of(rest[0])
            return base[:, ["xyzw".index(c) for c in rest[1]]]
        name, arguments = rest
        values = [of(a) for a in arguments]
        if name == "dot":
            return np.sum(values[0] * values[1], axis=1, keepdims=True)
        if name in ("inversesqrt", "rsqrt", "inverseSqrt"):
            return 1.0 / np.sqrt(values[0])
        if name == "mix":  # mix(fallback, value, condition)
            return np.where(values[2], values[1], values[0])
        if name == "select":  # select(fallback, value, condition)
            return np.where(values[2], values[1], values[0])
        generic = re.fullmatch(r"vec(\d)_f(16|32)", name)  # WGSL's vecN<fM>, made one word above
        if generic:
            width = int(generic.group(1))
        elif name in ("f16", "f32"):
            width = 1
        else:
            width = int(name[-1]) if name[-1].isdigit() else 1  # a constructor
        joined = np.concatenate([np.broadcast_to(v, (count, v.shape[1])) for v in values], axis=1)
        return np.broadcast_to(joined, (count, width)) if joined.shape[1] == 1 else joined

    return of(tree)


def _coefficients() -> dict[str, np.ndarray]:
    rgb = np.array(json.loads((DATA / "handmade.json").read_text())["coefficients"])
    grey = np.array(json.loads((DATA / "handmade_grey.json").read_text())["coefficients"])
    return {"rgb": rgb, "grey": grey, "rgb3": rgb[:9]}


@pytest.mark.parametrize("lang", LANGUAGES)
def test_every_statement_parses_and_no_parenthesis_is_spare(lang: str) -> None:
    spare = []
    for name, coefficients in _coefficients().items():
        for form in ("folded", "packed", "recurrence"):
            for precision in ("high", "medium"):
                for normalize in (False, True):
                    built = build(coefficients, Variant("irradiance", form, precision, normalize=normalize))
                    code = LANGUAGES[lang].printer("f").print_function(built.function)
                    label = f"{name} {form} {precision} {normalize}"
                    for expression in _expressions(code):
                        spare += [f"{label}: {g}" for g in redundant_groups(expression)]
                    uniforms = np.asarray(built.function.uniforms, dtype=np.float64).reshape(-1, 4)
                    order = int(np.sqrt(len(coefficients)))
                    scaled = coefficients * reference.band_factors(order, "irradiance")[:, None]
                    expected = reference.real_sh(order, NORMALS) @ scaled
                    got = evaluate(code, NORMALS, uniforms)
                    size = float(np.abs(expected).max())
                    assert np.abs(got - expected).max() <= 1e-6 * size, label
    assert not spare, "\n".join(spare[:20])
