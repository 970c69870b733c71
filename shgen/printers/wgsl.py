"""WGSL (WebGPU Shading Language): `fn name(n: vec3<f32>) -> vec3<f32>`, temporaries as `let`.

Medium precision is f16 (the module then starts with `enable f16;`), its literals carry the h
suffix; full-precision literals stay abstract floats, which WGSL makes f32 where they meet
one. Run-time constants are a uniform array of vec4<f32>, converted where a medium body reads
them. WGSL has no preprocessor, so there is no include guard.
"""

from __future__ import annotations

from shgen.printers.base import ByKind, Printer


class WGSLPrinter(Printer):
    scalar_types = ByKind.with_medium("f32", "f16")
    vector_types = ByKind.with_medium("vec{}<f32>", "vec{}<f16>")
    literal_suffixes = ByKind.with_medium("", "h")
    to_body = "{type}({value})"
    to_full = "{type}({value})"
    rsqrt = "inverseSqrt({})"
    select = "select({fallback}, {value}, {condition})"
    signature = "fn {name}({parameters}) -> {type}"
    parameter_declaration = "{name}: {type}"
    declaration = "let {name}: {type} = {value};"
    uniform_elements = ByKind.with_medium("{name}_packed[{index}]", "vec4<f16>({name}_packed[{index}])")

    def uniform_declarations(self, count: int) -> list[str]:
        return [f"@group(0) @binding(0) var<uniform> {self.uniform_name()}: array<vec4<f32>, {count}>;"]
