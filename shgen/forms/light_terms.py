"""Compact lights as analytic terms after any form's SH body: c_k max(0, n . d_k) each.

Folded and recurrence forms fold d_k and c_k in as literals; the packed form keeps them with
its other run-time constants (a vec4 direction and a vec4 colour per light, w unused), so an
engine can move the sun without re-emitting."""

from __future__ import annotations

from dataclasses import replace

from shgen.expr import Add, Const, Dot, Function, Max, Mul, Node, Normal, Swizzle, Uniform
from shgen.forms.prepare import LightTerm


def with_light_terms(function: Function, lights: tuple[LightTerm, ...], packed: bool) -> Function:
    if not lights:
        return function
    uniforms, labels = list(function.uniforms), list(function.uniform_labels)
    result: Node = function.result
    for number, light in enumerate(lights, start=1):
        if packed:
            uniforms += [(*light.direction, 0.0), (*light.colour, 0.0)]
            labels += [f"light {number}: direction x y z -", f"light {number}: colour r g b -"]
            direction: Node = Swizzle(Uniform(len(uniforms) - 2), "xyz")
            colour: Node = Swizzle(Uniform(len(uniforms) - 1), "xyz")
        else:
            direction, colour = Const(light.direction), Const(light.colour)
        result = Add(result, Mul(colour, Max(Dot(Normal(), direction), Const((0.0,)))))
    return replace(function, result=result, uniforms=tuple(uniforms), uniform_labels=tuple(labels))
