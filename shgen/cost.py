"""What a variant costs, on each cost target: the mobile GPUs shgen is for, as Mesa's own
compilers count them (shgen/toolchain/mobile.py), and SPIR-V, counted here by one rule:

- a vecN operation counts N, and so does a dot product of vecN;
- a multiply whose only use is an add or subtract counts with it as one fused multiply-add
  (GPU compilers fuse them), as does a GLSL.std.450 Fma that spirv-opt made itself;
- additions, multiplications, fused multiply-adds, dot products and the rest are reported
  separately and as a total; loads, stores, swizzles and conversions cost nothing here.

A target is one record (CostTarget): its figures, which of them rank variants, how tables
show them. Mobile figures are remembered in the user's cache by the shader's digest and the
tool's identity; an entry proves its shape and range before it is used, like every cache entry.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import re
from collections import Counter
from collections.abc import Callable
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path

from shgen.errors import ShgenError
from shgen.expr import Const, Function, Node, children
from shgen.languages import LANGUAGES
from shgen.reading import read_own_text
from shgen.rendering import render
from shgen.toolchain import mobile
from shgen.toolchain.spirv import optimised_disassembly
from shgen.toolchain.tools import ToolFailure, require, tool_digest
from shgen.userdirs import cache_root, remember

_ADDS = {"OpFAdd", "OpFSub"}
_MULS = {"OpFMul", "OpVectorTimesScalar"}
_OTHER = {
    "OpFNegate",
    "OpFDiv",
    "OpFMod",
    "OpFRem",
    "OpExtInst",
    "OpMatrixTimesVector",
    "OpVectorTimesMatrix",
}
_INSTRUCTION = re.compile(r"^\s*(?:(%\S+)\s*=\s*)?(Op\w+)\s*(.*)$")


@dataclass(frozen=True)
class Cost:
    adds: int
    muls: int
    fmas: int
    dots: int
    other: int
    constant_bytes: int

    @property
    def scalar_ops(self) -> int:
        return self.adds + self.muls + self.fmas + self.dots + self.other

    def as_dict(self) -> dict[str, int]:
        return {**asdict(self), "scalar_ops": self.scalar_ops}


def count_spirv(disassembly: str) -> Counter[str]:
    """Scalar operations by kind in a disassembled SPIR-V module."""
    widths: dict[str, int] = {}
    instructions: list[tuple[str | None, str, list[str]]] = []
    uses: Counter[str] = Counter()
    for line in disassembly.splitlines():
        match = _INSTRUCTION.match(line)
        if not match:
            continue
        result, opcode, rest = match.groups()
        operands = rest.split()
        if opcode == "OpTypeFloat" and result:
            widths[result] = 1
        elif opcode == "OpTypeVector" and result:
            widths[result] = int(operands[1])
        instructions.append((result, opcode, operands))
        for operand in operands[1:] if result else operands:
            if operand.startswith("%"):
                uses[operand] += 1
    producer = {result: opcode for result, opcode, _ in instructions if result}
    fused_muls: set[str] = set()
    for result, opcode, operands in instructions:
        if opcode in _ADDS:
            for operand in operands[1:]:
                if producer.get(operand) in _MULS and uses[operand] == 1 and operand not in fused_muls:
                    fused_muls.add(operand)
                    fused_muls.add(f"fma:{result}")
                    break
    counts: Counter[str] = Counter()
    for result, opcode, operands in instructions:
        if not result or not operands:
            continue
        width = widths.get(operands[0], 1)
        if opcode in _MULS:
            if result not in fused_muls:
                counts["muls"] += width
        elif opcode in _ADDS:
            counts["fmas" if f"fma:{result}" in fused_muls else "adds"] += width
        elif opcode == "OpExtInst" and len(operands) > 2 and operands[2] == "Fma":
            counts["fmas"] += width  # spirv-opt already fused this one
        elif opcode == "OpDot":
            counts["dots"] += _operand_width(operands[1], instructions, widths)
        elif opcode in _OTHER:
            counts["other"] += width
    return counts


def _operand_width(operand: str, instructions: list[tuple[str | None, str, list[str]]], widths: dict[str, int]) -> int:
    for result, _, operands in instructions:
        if result == operand and operands:
            return widths.get(operands[0], 1)
    return 1


def constant_bytes(function: Function) -> int:
    """Literal bytes (each distinct literal once) plus run-time constant bytes (16 per vec4)."""
    literals: set[float] = set()

    def visit(node: Node) -> None:
        if isinstance(node, Const):
            literals.update(node.values)
        for child in children(node):
            visit(child)

    for let in function.lets:
        visit(let.value)
    visit(function.result)
    literals.discard(1.0)  # vec4(x, y, z, 1.0) and friends: free on every GPU
    return 4 * len(literals) + 16 * len(function.uniforms)


@lru_cache(maxsize=256)
def measure_cost(function: Function, name: str = "shgen_cost") -> Cost:
    """Compile the function's GLSL with glslang, optimise with spirv-opt -O, count."""
    counts = spirv_counts(LANGUAGES["glsl"].standalone_harness(function, name)("330"))
    return Cost(*(counts[kind] for kind in SPIRV_COUNTS), constant_bytes(function))


SPIRV_TOOLS = ("glslangValidator", "spirv-opt", "spirv-dis")
SPIRV_COUNTS = ("adds", "muls", "fmas", "dots", "other")  # Cost's fields, in order, from the code
SPIRV_COUNT_MOST = 10_000_000  # operations: a generated function has a few thousand at most


def spirv_identity() -> str:
    """What the counts depend on besides the shader: each tool's bytes and the counting rule."""
    tools = " ".join(f"{tool} {tool_digest(Path(require(tool)))}" for tool in SPIRV_TOOLS)
    return f"{tools} {COST_RULE}"


def spirv_counts(source: str) -> dict[str, int]:
    """The scalar operations of a shader by kind, from the cache when an entry for exactly this
    shader and these tools is there and sound, compiled and counted otherwise: a trade-off
    measured again (the same map, or another with the same variants) runs no compiler."""
    key = hashlib.sha256("\0".join((spirv_identity(), source)).encode("utf-8")).hexdigest()
    entry = spirv_counts_folder() / f"{key[:40]}.json"
    stored = _read_entry(entry, key, "counts", _sound_counts)
    if stored is not None:
        return stored  # _sound_counts: exactly the five counts, each an int
    counted = count_spirv(optimised_disassembly(source))
    counts = {kind: int(counted[kind]) for kind in SPIRV_COUNTS}
    remember(entry, json.dumps({"key": key, "counts": counts}, sort_keys=True) + "\n")
    return counts


def _sound_counts(counts: dict) -> bool:
    return set(counts) == set(SPIRV_COUNTS) and all(
        type(value) is int and 0 <= value <= SPIRV_COUNT_MOST for value in counts.values()
    )


def spirv_counts_folder() -> Path:
    return cache_root() / "shgen" / "spirv-costs"


COST_RULE = "scalar ALU ops from SPIR-V after spirv-opt -O; vecN = N, dot of vecN = N, mul + add = 1 fma"
HARNESS_FUNCTION = "shgen_function"
FIGURES_ENTRY_MOST = 4096  # bytes: an entry is a key and a dozen numbers
Figures = dict[str, float]


@dataclass(frozen=True)
class Column:
    header: str
    metric: str
    spelling: str  # a format spec: "d" for counts, ".4g" for cycles

    def show(self, figures: Figures) -> str:
        value = figures[self.metric]
        return format(int(value) if self.spelling == "d" else value, self.spelling)


@dataclass(frozen=True)
class CostTarget:
    """One place a variant's cost is counted."""

    name: str  # as --gpu spells it
    short: str  # in table headers and the front column
    title: str
    rule: str  # what the figures are, one line
    metrics: tuple[str, ...]  # every figure, as JSON names them
    ranking: tuple[str, ...]  # the figures that order variants: the first, then ties
    columns: tuple[Column, ...]  # what a table shows
    figures: Callable[[Function], Figures]
    needs_mobile_compilers: bool

    @property
    def unit(self) -> str:
        return self.ranking[0].replace("_", " ")

    def rank(self, figures: Figures) -> tuple[float, ...]:
        return tuple(figures[metric] for metric in self.ranking)

    def headline(self, figures: Figures) -> str:
        """The figure that ranks, with its unit: '0.7031 cycles', '75 instructions'."""
        return f"{_number(figures[self.ranking[0]])} {self.unit}"

    def spelled(self, figures: Figures) -> str:
        """'30 instructions, 4 full registers' or '0.516 cycles': the ranking figures in words."""
        return ", ".join(f"{_number(figures[metric])} {metric.replace('_', ' ')}" for metric in self.ranking)


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else f"{value:.4g}"


def spirv_figures(function: Function) -> Figures:
    return {name: float(value) for name, value in measure_cost(function).as_dict().items()}


def mobile_sources(function: Function) -> tuple[str, str]:
    """The vertex and fragment stages the mobile compilers get: the GLSL ES snippet (packed
    constants as the uniform array it declares) called on a varying normal, as an engine calls it."""
    snippet = LANGUAGES["glsl-es"].snippet([], HARNESS_FUNCTION, function)
    fragment = render("harness/mobile.frag.j2", snippet=snippet, name=HARNESS_FUNCTION)
    return render("harness/mobile.vert.j2"), fragment


def mobile_figures(name: str, function: Function) -> Figures:
    return gpu_figures(mobile.GPUS[name], *mobile_sources(function))


def _target(name: str, short: str, ranking: tuple[str, ...], columns: tuple[Column, ...], rule: str) -> CostTarget:
    gpu = mobile.GPUS[name]
    return CostTarget(
        name, short, gpu.title, rule, gpu.metrics, ranking, columns, functools.partial(mobile_figures, name), True
    )


_MESA = f"Mesa {mobile.MESA_VERSION}"
TARGETS: dict[str, CostTarget] = {
    target.name: target
    for target in (
        _target(
            "adreno-630",
            "A630",
            ("instructions", "full_registers"),
            (
                Column("A630 instr", "instructions", "d"),
                Column("half", "half_registers", "d"),
                Column("full", "full_registers", "d"),
            ),
            f"Adreno 630: fragment-stage instructions (nops included) and vec4 registers from {_MESA} ir3",
        ),
        _target(
            "mali-g52",
            "G52",
            ("cycles", "instructions"),
            (Column("G52 cycles", "cycles", ".4g"), Column("G52 thr", "threads", "d")),
            f"Mali-G52 (Bifrost): fragment-stage cycles per the shader-db model of {_MESA} panfrost",
        ),
        _target(
            "mali-g57",
            "G57",
            ("cycles", "instructions"),
            (Column("G57 cycles", "cycles", ".4g"), Column("G57 cvt", "cvt", ".4g"), Column("G57 thr", "threads", "d")),
            f"Mali-G57 (Valhall): fragment-stage cycles per the shader-db model of {_MESA} panfrost",
        ),
        CostTarget(
            "spirv",
            "SPIR-V",
            "SPIR-V",
            COST_RULE,
            ("scalar_ops", "adds", "muls", "fmas", "dots", "other", "constant_bytes"),
            ("scalar_ops", "constant_bytes"),
            (Column("ops", "scalar_ops", "d"), Column("bytes", "constant_bytes", "d")),
            spirv_figures,
            False,
        ),
    )
}
MOBILE_TARGETS = tuple(name for name, target in TARGETS.items() if target.needs_mobile_compilers)


def gpu_figures(gpu: mobile.MobileGpu, vertex: str, fragment: str) -> Figures:
    """The fragment stage's figures on the GPU, from the cache when an entry for exactly this
    shader and this tool (its bytes' digest) is there and sound, compiled otherwise. A tool that
    rejects the shader is shgen's own failure, said in one line."""
    mobile.tool_path(gpu)  # refused in one line, naming the build command, when it is not usable
    key = hashlib.sha256("\0".join((gpu.identity(), vertex, fragment)).encode("utf-8")).hexdigest()
    try:
        return _remembered(gpu, key, vertex, fragment)
    except ToolFailure as failure:
        raise ShgenError(f"counting cost on {gpu.title}: {failure}") from None


@lru_cache(maxsize=4096)
def _remembered(gpu: mobile.MobileGpu, key: str, vertex: str, fragment: str) -> Figures:
    entry = figures_folder() / f"{key[:40]}.json"
    # Exactly the GPU's figures, in range, counts whole, cycles the largest share.
    stored = _read_entry(entry, key, "figures", lambda figures: mobile.check_figures(gpu, figures) is None)
    if stored is not None:
        return {name: float(stored[name]) for name in gpu.metrics}
    figures = mobile.fragment_figures(gpu, vertex, fragment)
    remember(entry, json.dumps({"key": key, "figures": figures}, sort_keys=True) + "\n")
    return figures


def figures_folder() -> Path:
    return cache_root() / "shgen" / "gpu-costs"


def _read_entry(entry: Path, key: str, field: str, sound: Callable[[dict], bool]) -> dict | None:
    """An entry's `field`, or None (a miss) unless it is this user's own regular file that no
    one else may write, holds exactly this key and the field, and `sound` accepts the field."""
    if not os.path.lexists(entry):
        return None
    try:
        document = json.loads(read_own_text(entry, limit=FIGURES_ENTRY_MOST, what="cost cache entry"))
    except (ShgenError, ValueError, RecursionError):
        return None
    if not isinstance(document, dict) or set(document) != {"key", field} or document["key"] != key:
        return None
    value = document[field]
    return value if isinstance(value, dict) and sound(value) else None


def parse_targets(text: str) -> tuple[str, ...]:
    """--gpu adreno-630,mali-g57[,spirv]: known names, each once, in the order given."""
    words = [word.strip() for word in text.split(",")]
    picked = tuple(dict.fromkeys(words))
    unknown = [word for word in picked if word not in TARGETS]
    if unknown or len(picked) != len(words):
        raise ValueError(f"expected some of {', '.join(TARGETS)}, got {text[:60]!r}")
    return picked


def check_targets(names: tuple[str, ...]) -> None:
    """Refuse, before any work, targets whose compilers are not built, naming the command that
    builds them."""
    why = mobile.missing_reason(tuple(mobile.GPUS[name] for name in names if TARGETS[name].needs_mobile_compilers))
    if why:
        raise ShgenError(f"--gpu {','.join(names)}: {why}")
