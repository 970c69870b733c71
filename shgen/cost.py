"""Shader cost, counted from SPIR-V after `spirv-opt -O`, by one rule for every variant:

- a vecN operation counts N, and so does a dot product of vecN;
- a multiply whose only use is an add or subtract counts with it as one fused multiply-add
  (GPU compilers fuse them), as does a GLSL.std.450 Fma that spirv-opt made itself;
- additions, multiplications, fused multiply-adds, dot products and the rest are reported
  separately and as a total; loads, stores, swizzles and conversions cost nothing here.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import asdict, dataclass
from functools import lru_cache

from shgen.expr import Const, Function, Node, children
from shgen.languages import LANGUAGES
from shgen.toolchain.spirv import optimised_disassembly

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
    disassembly = optimised_disassembly(LANGUAGES["glsl"].standalone_harness(function, name)("330"))
    counts = count_spirv(disassembly)
    return Cost(
        counts["adds"],
        counts["muls"],
        counts["fmas"],
        counts["dots"],
        counts["other"],
        constant_bytes(function),
    )
