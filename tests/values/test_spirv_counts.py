"""cost.count_spirv on a disassembly written here, instruction by instruction, with the count
each one should add by the rule in shgen/cost.py's docstring worked out by hand."""

from __future__ import annotations

from shgen.cost import count_spirv

DISASSEMBLY = """
; SPIR-V
; Version: 1.0
               OpCapability Shader
          %1 = OpExtInstImport "GLSL.std.450"
               OpMemoryModel Logical GLSL450
      %float = OpTypeFloat 32
    %v3float = OpTypeVector %float 3
    %v4float = OpTypeVector %float 4
        %lab = OpLabel
          %x = OpLoad %v3float %px
          %y = OpLoad %v3float %py
          %v = OpLoad %v4float %pv
          %s = OpLoad %float %ps
         %m1 = OpFMul %v3float %x %y
         %a1 = OpFAdd %v3float %m1 %y
         %m2 = OpVectorTimesScalar %v3float %x %s
         %a2 = OpFAdd %v3float %m2 %x
         %a3 = OpFSub %v3float %y %m2
         %m3 = OpFMul %float %s %s
         %m4 = OpFMul %float %s %s
         %a4 = OpFAdd %float %m3 %m4
         %m5 = OpFMul %float %s %s
          %r = OpFDiv %float %m5 %s
         %m6 = OpFMul %float %s %s
         %a6 = OpFAdd %float %m6 %m6
         %d3 = OpDot %float %a1 %x
         %d4 = OpDot %float %v %v
         %d1 = OpDot %float %nowhere %x
         %d0 = OpDot %float %lab %x
          %f = OpExtInst %float %1 Fma %s %s %s
          %n = OpExtInst %v3float %1 Normalize %x
          %q = OpFDiv %float %s %d3
        %neg = OpFNegate %v4float %v
          %c = OpCompositeConstruct %v4float %a2 %s
               OpStore %out %c
"""

# by instruction:
#   m1 (vec3, its one use an add) fuses into a1: 3 fmas
#   m2 (vec3, two uses) stays: 3 muls; a2 and a3: 3 adds each
#   a4 fuses its first multiply, m3: 1 fma; m4: 1 mul
#   m5, whose one use is a division: 1 mul; r: 1 other
#   m6, used twice by one add: 1 mul; a6: 1 add
#   dots: a vec3 (3), a vec4 (4), an operand nothing defines (1), one whose definition has no
#   type (1)
#   Fma from spirv-opt: 1 fma; Normalize of a vec3: 3 other; q: 1 other; a vec4 negation: 4 other
EXPECTED = {"fmas": 3 + 1 + 1, "muls": 3 + 1 + 1 + 1, "adds": 3 + 3 + 1, "other": 1 + 3 + 1 + 4, "dots": 3 + 4 + 1 + 1}


def test_each_instruction_counts_as_the_rule_says() -> None:
    assert dict(count_spirv(DISASSEMBLY)) == EXPECTED


def test_nothing_to_count_is_no_count() -> None:
    assert dict(count_spirv("; only a comment\n               OpReturn\n")) == {}
