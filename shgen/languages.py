"""Every target language is one record: its printer, its templates, how its snippets run, and
the names it reserves. Adding a language is one record, one printer, its harness template and
its runner, and outside shgen/: its batch size in tests/test_matrix.py (PACKED_BATCH) and its
file endings in .pre-commit-hooks.yaml."""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from shgen.atomic import is_safe_text
from shgen.errors import ShgenError
from shgen.expr import Function
from shgen.printers import GLSLESPrinter, GLSLPrinter, HLSLPrinter, MetalPrinter, Printer, UnityHLSLPrinter, WGSLPrinter
from shgen.rendering import render, template_root
from shgen.toolchain import browser, gl, webgpu
from shgen.toolchain.runners import (
    Harness,
    Runner,
    run_glsl,
    run_glsl_es,
    run_glsl_es_in_browser,
    run_hlsl,
    run_metal,
    run_wgsl,
)

# Reserved words and built-in names, from the GLSL ES 3.00 and GLSL 3.30 specifications
# (keywords, reserved keywords, built-in types and functions), the HLSL reference (keywords,
# types, intrinsics) and the Metal Shading Language specification (C++14 keywords, address
# spaces, types, the functions snippets use). A function may not take any of these names.
_GLSL_WORDS = """
attribute const uniform varying layout centroid flat smooth noperspective break continue do for
while switch case default if else in out inout float int void bool true false invariant discard
return mat2 mat3 mat4 mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 vec2 vec3
vec4 ivec2 ivec3 ivec4 bvec2 bvec3 bvec4 uint uvec2 uvec3 uvec4 lowp mediump highp precision
sampler1D sampler2D sampler3D samplerCube sampler2DShadow samplerCubeShadow sampler2DArray
sampler2DArrayShadow isampler2D isampler3D isamplerCube usampler2D usampler3D usamplerCube struct
common partition active asm class union enum typedef template this goto inline noinline volatile
public static extern external interface long short double half fixed unsigned superp input output
hvec2 hvec3 hvec4 dvec2 dvec3 dvec4 fvec2 fvec3 fvec4 filter sizeof cast namespace using resource
patch sample subroutine coherent restrict readonly writeonly
radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2 log2
sqrt inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix step
smoothstep isnan isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat packSnorm2x16
unpackSnorm2x16 packUnorm2x16 unpackUnorm2x16 packHalf2x16 unpackHalf2x16 length distance dot cross
normalize faceforward reflect refract matrixCompMult outerProduct transpose determinant inverse
lessThan lessThanEqual greaterThan greaterThanEqual equal notEqual any all not texture textureSize
textureProj textureLod textureOffset texelFetch texelFetchOffset textureGrad dFdx dFdy fwidth main
"""
_HLSL_WORDS = """
AppendStructuredBuffer asm asm_fragment BlendState bool break Buffer ByteAddressBuffer case cbuffer
centroid class column_major compile compile_fragment CompileShader const continue ComputeShader
ConsumeStructuredBuffer default DepthStencilState DepthStencilView discard do double DomainShader
dword else export extern false float for fxgroup GeometryShader groupshared half HullShader if in
inline inout InputPatch int interface line lineadj linear LineStream matrix min16float min10float
min16int min12int min16uint namespace nointerpolation noperspective NULL out OutputPatch packoffset
pass pixelfragment PixelShader point PointStream precise RasterizerState RenderTargetView return
register row_major RWBuffer RWByteAddressBuffer RWStructuredBuffer RWTexture1D RWTexture2D
RWTexture3D sample sampler SamplerState SamplerComparisonState shared snorm stateblock
stateblock_state static string struct switch StructuredBuffer tbuffer technique technique10
technique11 texture Texture1D Texture1DArray Texture2D Texture2DArray Texture2DMS Texture3D
TextureCube TextureCubeArray triangle triangleadj TriangleStream uint uniform unorm unsigned vector
vertexfragment VertexShader void volatile while true float1 float2 float3 float4 float2x2 float3x3
float4x4 half2 half3 half4 int2 int3 int4 uint2 uint3 uint4 bool2 bool3 bool4 min16float2
min16float3 min16float4 abs acos all any asfloat asin asint asuint atan atan2 ceil clamp clip cos
cosh cross ddx ddy degrees determinant distance dot exp exp2 faceforward floor fmod frac frexp
fwidth isfinite isinf isnan ldexp length lerp lit log log10 log2 mad max min modf mul normalize pow
radians rcp reflect refract round rsqrt saturate sign sin sincos sinh smoothstep sqrt step tan tanh
transpose trunc main
"""
_METAL_WORDS = """
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char16_t char32_t class
compl const constexpr const_cast continue decltype default delete do double dynamic_cast else enum
explicit export extern false float for friend goto if inline int long mutable namespace new noexcept
not not_eq nullptr operator or or_eq private protected public register reinterpret_cast return
short signed sizeof static static_assert static_cast struct switch template this thread_local throw
true try typedef typeid typename union unsigned using virtual void volatile wchar_t while xor xor_eq
kernel vertex fragment device constant threadgroup thread metal half half2 half3 half4 float2
float3 float4 float2x2 float3x3 float4x4 int2 int3 int4 uint uint2 uint3 uint4 bool2 bool3 bool4
packed_float3 packed_half3 texture2d texturecube sampler select rsqrt dot sqrt abs min max clamp
mix normalize length fma saturate main
"""
_WGSL_WORDS = """
alias break case const const_assert continue continuing default diagnostic discard else enable
false fn for if let loop override requires return struct switch true var while NULL Self abstract
active alignas alignof as asm asm_fragment async attribute auto await become cast catch class
co_await co_return co_yield coherent column_major common compile compile_fragment concept const_cast
consteval constexpr constinit crate debugger decltype delete demote demote_to_helper do dynamic_cast
enum explicit export extends extern external fallthrough filter final finally friend from fxgroup
get goto groupshared highp impl implements import inline instanceof interface layout lowp macro
macro_rules match mediump meta mod module move mut mutable namespace new nil noexcept noinline
nointerpolation non_coherent noncoherent noperspective null nullptr of operator package packoffset
partition pass patch pixelfragment precise precision premerge priv protected pub public readonly ref
regardless register reinterpret_cast require resource restrict self set shared sizeof smooth snorm
static static_assert static_cast std subroutine super target template this thread_local throw trait
try type typedef typeid typename typeof union unless unorm unsafe unsized use using varying virtual
volatile wgsl where with writeonly yield bool f16 f32 i32 u32 vec2 vec3 vec4 mat2x2 mat2x3 mat2x4
mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 array atomic ptr sampler sampler_comparison texture_2d
texture_cube abs acos acosh all any arrayLength asin asinh atan atan2 atanh ceil clamp cos cosh cross
degrees determinant distance dot exp exp2 faceForward floor fma fract frexp inverseSqrt ldexp length
log log2 max min mix modf normalize pow radians reflect refract round saturate select sign sin sinh
smoothstep sqrt step tan tanh transpose trunc main shgen_main shgen_normals shgen_colours
"""
_GLSL_FILES = (".glsl", ".glslinc", ".frag", ".fs", ".fsh", ".vert", ".vs", ".vsh", ".comp", ".inc", ".h")
# Names the snippet itself uses inside the function, and the harness's entry point.
_SNIPPET_NAMES = "n u m len2 result constants"


def _words(text: str) -> frozenset[str]:
    return frozenset(text.split()) | frozenset(_SNIPPET_NAMES.split())


@dataclass(frozen=True)
class Language:
    name: str  # as --lang spells it
    printer: type[Printer]
    harness_template: str
    runner: Runner
    # Whether the runner here really evaluates a medium body in half (or how to ask the device).
    evaluates_medium_in_half: bool | Callable[[], bool]
    extensions: tuple[str, ...]  # what a snippet file may end in, the usual one first
    reserved: frozenset[str]
    includes: tuple[str, ...] = ()
    snippet_template: str = "snippet.j2"
    backend: Callable[[], str] = gl.renderer  # what the runner executes on, in words
    profile: str | None = None  # the engine whose world the function's normals are in, if fixed
    browser: tuple[Runner, Callable[[], str]] | None = None  # validate --browser: runner, backend

    def medium_in_half(self) -> bool:
        known = self.evaluates_medium_in_half
        return known if isinstance(known, bool) else known()

    def guard(self, function_name: str) -> str:
        return f"SHGEN_{function_name.upper()}_{self.name.upper().replace('-', '_')}"

    def snippet(self, banner: list[str], function_name: str, function: Function) -> str:
        """The whole file: banner, include guard, includes, the printed function."""
        check_banner(banner)
        return render(
            self.snippet_template,
            banner=banner,
            guard=self.guard(function_name),
            includes=self.includes,
            precision=function.precision,
            code=self.printer(function_name).print_function(function),
        )

    def harness(self, snippet: str, function_name: str | list[str], normals: int = 1) -> Harness:
        """The program around a snippet (or a batch of snippets, one function each) that runs it
        over `normals` normals."""
        names = [function_name] if isinstance(function_name, str) else function_name

        def source(version: str) -> str:
            rows = gl.grid_rows(normals)
            return render(self.harness_template, snippet=snippet, names=names, rows=rows, version=version)

        return source

    def run(
        self,
        snippet: str,
        function_name: str,
        normals: np.ndarray,
        constants: np.ndarray | None,
        in_browser: bool = False,
    ) -> np.ndarray:
        """Compile and run the snippet once per normal; `constants` feed the packed form."""
        return self.run_batch([(snippet, function_name, constants)], normals, in_browser)[0]

    def backend_for(self, in_browser: bool) -> str:
        return self.browser[1]() if in_browser and self.browser else self.backend()

    def run_batch(
        self, batch: list[tuple[str, str, np.ndarray | None]], normals: np.ndarray, in_browser: bool = False
    ) -> list[np.ndarray]:
        """Several snippets (distinct function names) compiled into one program and run over the
        same normals: (snippet, function name, packed constants) in, RGB per normal out, each.
        `in_browser` runs them the browser's way where the language has one."""
        snippets = "\n".join(snippet for snippet, _, _ in batch)
        names = [name for _, name, _ in batch]
        uploads = [(name, constants) for _, name, constants in batch]
        runner = self.browser[0] if in_browser and self.browser else self.runner
        return runner(self.harness(snippets, names, len(normals)), normals, uploads)

    def standalone_harness(self, function: Function, function_name: str = "shgen_function") -> Harness:
        """A function printed without a banner inside the harness: what cost counting and GPU
        timing compile."""
        return self.harness(self.snippet([], function_name, function), function_name)


BANNER_LINE_MOST = 8192  # characters: a banner line is a few words, paths and numbers


def check_banner(banner: list[str]) -> None:
    """The last gate before a banner is written: each line stays one comment line. Every line is
    made from values shgen checked (numbers, closed names, paths refused when unsafe); a line
    that breaks this is shgen's own bug, refused here rather than written."""
    for line in banner:
        if not is_safe_text(line) or len(line) > BANNER_LINE_MOST or "*/" in line:
            raise ShgenError(f"internal check: a banner line is not safe to write ({line[:60]!a}...)")


def _cpu() -> str:
    return "g++ C++17, CPU, in a bubblewrap sandbox"


LANGUAGES: dict[str, Language] = {
    language.name: language
    for language in (
        Language("glsl", GLSLPrinter, "harness/glsl.j2", run_glsl, False, _GLSL_FILES, _words(_GLSL_WORDS)),
        Language(
            "glsl-es",
            GLSLESPrinter,
            "harness/glsl.j2",
            run_glsl_es,
            False,
            _GLSL_FILES,
            _words(_GLSL_WORDS),
            browser=(run_glsl_es_in_browser, browser.describe),
        ),
        Language(
            "hlsl",
            HLSLPrinter,
            "harness/hlsl.j2",
            run_hlsl,
            False,
            (".hlsl", ".hlsli", ".fx", ".fxh", ".inc", ".h"),
            _words(_HLSL_WORDS),
        ),
        Language(
            "unity-hlsl",  # a Unity include: Unity's world normals, half for medium precision
            UnityHLSLPrinter,
            "harness/hlsl.j2",
            run_hlsl,
            False,
            (".hlsl", ".hlsli", ".cginc"),
            _words(_HLSL_WORDS + " normalWS"),
            profile="unity",
        ),
        Language(
            "metal",
            MetalPrinter,
            "harness/metal.j2",
            functools.partial(run_metal, template_root() / "harness"),
            True,  # the stand-in's half is IEEE binary16
            (".metal", ".h", ".hpp", ".inc"),
            _words(_METAL_WORDS),
            includes=("#include <metal_stdlib>", "using namespace metal;"),
            backend=_cpu,
        ),
        Language(
            "wgsl",
            WGSLPrinter,
            "harness/wgsl.j2",
            run_wgsl,
            webgpu.has_half,  # lavapipe evaluates f16 as IEEE binary16, where it offers shader-f16
            (".wgsl",),
            _words(_WGSL_WORDS),
            snippet_template="snippet_wgsl.j2",
            backend=webgpu.adapter_name,
        ),
    )
}
LANGUAGE_NAMES = tuple(LANGUAGES)


def reserved_by(name: str) -> list[str]:
    """The languages that reserve `name`."""
    return [language.name for language in LANGUAGES.values() if name in language.reserved]
