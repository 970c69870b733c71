"""The folded-uniform form: the folded form's Horner arrangement, its vector constants read from
run-time vec4 constants (one vec4 per vec3 literal, w unused) instead of literals.

Why a form of its own: the same arithmetic in the same order, so exactly the folded form's
error, but what a literal costs differs by GPU. Valhall (Mali-G57) cannot take a 32-bit literal
as an FMA operand: each one is first moved into a register (IADD_IMM, on the CVT pipe), while a
uniform is read for free. Mesa 22.3's compiler counts the order-3 folded form at 0.516 cycles
with literals and 0.375 with uniforms (medium: 0.422 and 0.375); Bifrost's medium body drops
from 1.00 to 0.875 cycles; Adreno's ir3 puts literals in constant registers too, so it counts
the same either way (docs/tradeoff.md). Scalar literals (1.0 in 1 - x^2 - y^2, a grey map's
coefficients) stay literals: a vec4 each would cost more than it saves. Compact lights keep
their direction and colour as run-time vec4s, labelled, as in the packed form; the band-0 term a
medium body leaves out is added at full precision as a literal, outside the body.
"""

from __future__ import annotations

from dataclasses import replace

from shgen.expr import Const, Function, Let, Node, Swizzle, Uniform, rewritten


def with_runtime_constants(function: Function) -> Function:
    """Every vec3 literal of the function as the next element of its uniform array, one each, in
    order of appearance: the layout then depends only on which terms the map has, as the folded
    form's text does, never on two of its values happening to be equal."""
    uniforms = list(function.uniforms)
    labels = list(function.uniform_labels)

    def lift(node: Node) -> Node | None:
        if not isinstance(node, Const) or len(node.values) != 3:
            return None
        uniforms.append((*node.values, 0.0))
        labels.append(f"folded constant {len(labels) + 1}: r g b -")
        return Swizzle(Uniform(len(uniforms) - 1), "xyz")

    lets = tuple(Let(let.name, rewritten(let.value, lift), let.full) for let in function.lets)
    result = rewritten(function.result, lift)
    return replace(function, lets=lets, result=result, uniforms=tuple(uniforms), uniform_labels=tuple(labels))
