"""The folded-uniform form: the folded form's Horner arrangement, its vector constants read from
run-time vec4 constants (one vec4 per distinct vec3, w unused) instead of literals.

Why a form of its own: the same arithmetic in the same order, so exactly the folded form's
error, but what a literal costs differs by GPU. Valhall (Mali-G57) cannot take a 32-bit literal
as an FMA operand: each one is first moved into a register (IADD_IMM, on the CVT pipe), while a
uniform is read for free. Mesa 22.3's compiler counts the order-3 folded form at 0.516 cycles
with literals and 0.375 with uniforms (medium: 0.422 and 0.375); Bifrost's medium body drops
from 1.00 to 0.875 cycles; Adreno's ir3 puts literals in constant registers too, so it counts
the same either way (docs/tradeoff.md). Scalar literals (1.0 in 1 - x^2 - y^2, a grey map's
coefficients) stay literals: a vec4 each would cost more than it saves.
"""

from __future__ import annotations

from dataclasses import replace

from shgen.expr import Const, Function, Let, Node, Swizzle, Uniform, rewritten


def with_runtime_constants(function: Function) -> Function:
    """Every vec3 literal of the function as an element of its uniform array (after any it has),
    in order of first appearance, equal literals sharing one."""
    uniforms = list(function.uniforms)
    labels = list(function.uniform_labels)
    index_of: dict[tuple[float, ...], int] = {}

    def lift(node: Node) -> Node | None:
        if not isinstance(node, Const) or len(node.values) != 3:
            return None
        if node.values not in index_of:
            index_of[node.values] = len(uniforms)
            uniforms.append((*node.values, 0.0))
            labels.append(f"folded constant {len(index_of)}: r g b -")
        return Swizzle(Uniform(index_of[node.values]), "xyz")

    lets = tuple(Let(let.name, rewritten(let.value, lift), let.full) for let in function.lets)
    result = rewritten(function.result, lift)
    return replace(function, lets=lets, result=result, uniforms=tuple(uniforms), uniform_labels=tuple(labels))
