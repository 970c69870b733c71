"""Cost on mobile GPUs: Mesa's own compilers, checked against shaders whose machine code is known,
the figures read from them, their cache, and the commands that rank by them."""

from __future__ import annotations

import json
import os
import re
import runpy
import stat
from pathlib import Path

import pytest
from conftest import ROOT, SAMPLES, run_cli

import shgen
from shgen import cost
from shgen.toolchain import mobile
from shgen.toolchain.tools import ToolFailure

FOREST = SAMPLES / "forest.exr"
VERTEX = (ROOT / "templates" / "harness" / "mobile.vert.j2").read_text()
# One multiply-add: a uniform's second component times the normal's x, plus an immediate that
# differs from every uniform value. A tool that gives immediates and uniforms the same constant
# registers (Mesa 22.3.6's ir3_cmdline.c before shgen's patch) reads one for the other.
ONE_FMA = """#version 300 es
precision highp float;
uniform highp vec4 u;
in highp vec3 shgen_normal;
layout(location = 0) out highp vec4 colour;
void main() { colour = vec4(shgen_normal.x * u.y + 0.75, 0.0, 0.0, 1.0); }
"""
THREE_QUARTERS = "0x3f400000"  # 0.75 as float32 bits


def test_the_compilers_are_built() -> None:
    # setup builds them; a suite without them fails here (and at session start), never skips.
    assert mobile.missing_reason() is None
    assert mobile.compilers_folder().name == f"mesa-22.3.6-{mobile.patch_digest()}"


def test_adreno_code_for_one_fma_reads_the_uniform_and_the_immediate_from_different_registers() -> None:
    code = mobile.disassembly(mobile.GPUS["adreno-630"], VERTEX, ONE_FMA)
    # The UBO 0 range (the default-block uniforms) starts at c0; the immediates come after it.
    assert re.search(r"range\[0\]:\s*;\s*block:\s*0\s*;\s*offset:\s*c0\.x", code)
    immediates = re.findall(r"@const\(c(\d+)\.x\)\s+(0x[0-9a-f]+)", code)
    assert len(immediates) == 1 and immediates[0][1] == THREE_QUARTERS
    register = int(immediates[0][0])
    assert register >= 1  # not c0, where u lives
    arithmetic = [line for line in code.splitlines() if re.match(r"\s*(\(\w+\))*(mad|add|mul)\.", line)]
    assert arithmetic == [f"mad.f32 r0.z, c0.y, r0.x, c{register}.x"], arithmetic


def test_valhall_code_for_one_fma() -> None:
    code = mobile.disassembly(mobile.GPUS["mali-g57"], VERTEX, ONE_FMA)
    final = code.split("\n\n")[-2] if "\n\n" in code else code
    lines = [line.strip() for line in final.splitlines() if line.strip()]
    fmas = [line for line in lines if line.startswith("FMA.")]
    assert len(fmas) == 1, lines
    # u.y is the second word the shader pushes (u1); 0.75 reaches it through a register.
    match = re.fullmatch(r"FMA\.f32 r(\d+), \^r\d+, u1, \^r(\d+)", fmas[0])
    assert match, fmas[0]
    assert any(re.fullmatch(rf"IADD_IMM\.i32(\.wait\d*)? r{match.group(2)}, 0x0, #0x3F400000", line) for line in lines)


def test_bifrost_code_for_one_fma() -> None:
    code = mobile.disassembly(mobile.GPUS["mali-g52"], VERTEX, ONE_FMA)
    clauses = code.split("clause_")[1:]
    fmas = [line.strip() for clause in clauses for line in clause.splitlines() if "FMA." in line]
    assert fmas == ["*FMA.f32 r0:t0, r0, u0.w1, t1"], fmas  # word 1 of the pushed uniforms: u.y
    holding = next(clause for clause in clauses if "FMA." in clause)
    assert f"+MOV.i32 t1, {THREE_QUARTERS}" in holding


# The issue's table (issue 20), measured by its filer on forest.exr with Mesa 22.3's compilers
# built apart from this project: GLSL ES snippets called on a varying normal.
PUBLISHED = [
    # order, form, precision, Adreno instructions, half and full registers, G52 and G57 cycles
    (3, "folded", "high", 30, 0, 4, 1.04, 0.516),
    (3, "folded", "medium", 34, 3, 3, 1.00, 0.422),
    (3, "packed", "high", 41, 0, 4, None, 0.516),
    (5, "folded", "high", 71, 0, 7, 2.75, 0.984),
    (5, "folded", "medium", 75, 6, 3, 2.00, 0.703),
]


def test_tradeoff_counts_what_the_published_table_counts(tmp_path) -> None:
    report = tmp_path / "t.json"
    result = run_cli(
        "tradeoff", FOREST, "--orders", "3,5", "--forms", "folded,packed", "--gpu", "mali-g57,adreno-630,mali-g52",
        "--json", report,
    )  # fmt: skip
    assert result.code == 0, result.stderr
    variants = {(v["order"], v["form"], v["precision"]): v for v in json.loads(report.read_text())["variants"]}
    assert len(variants) == 8
    for order, form, precision, instructions, half, full, g52, g57 in PUBLISHED:
        v = variants[(order, form, precision)]
        adreno = v["adreno-630"]
        assert (adreno["instructions"], adreno["half_registers"], adreno["full_registers"]) == (
            instructions,
            half,
            full,
        )
        if g52 is not None:
            assert v["mali-g52"]["cycles"] == pytest.approx(g52, abs=0.005)
        assert v["mali-g57"]["cycles"] == pytest.approx(g57, abs=0.0005)
    # What the issue asks to see: medium precision at order 5 is cheaper on both Malis.
    for gpu in ("mali-g52", "mali-g57"):
        assert variants[(5, "folded", "medium")][gpu]["cycles"] < variants[(5, "folded", "high")][gpu]["cycles"]
    for v in variants.values():  # every figure the issue names is reported
        assert set(v["adreno-630"]) >= {"instructions", "nops", "cat3", "half_registers", "full_registers", "constlen"}
        assert set(v["mali-g52"]) >= {"cycles", "arith_cycles", "instructions", "threads", "spills"}
        assert set(v["mali-g57"]) >= {"cycles", "fma", "cvt", "sfu", "v", "instructions", "threads", "spills"}


def test_max_error_with_a_gpu_picks_by_its_cycles(tmp_path) -> None:
    report, output = tmp_path / "t.json", tmp_path / "m.glsl"
    assert run_cli("tradeoff", FOREST, "--gpu", "mali-g57", "--json", report).code == 0
    variants = json.loads(report.read_text())["variants"]
    good = [v for v in variants if v["max_error"] <= 0.02]
    cheapest = min(good, key=lambda v: (v["mali-g57"]["cycles"], v["mali-g57"]["instructions"], v["max_error"]))
    result = run_cli("emit", FOREST, "--lang", "glsl-es", "--max-error", "0.02", "--gpu", "mali-g57", "-o", output)
    assert result.code == 0, result.stderr
    chose = f"order {cheapest['order']}, {cheapest['form']}, {cheapest['precision']} precision"
    assert f"chose --max-error 0.02: {chose}" in result.stderr
    assert "on Mali-G57 (Valhall)" in result.stderr
    text = output.read_text()
    assert f"Cost (GLSL ES, one fragment): Mali-G57 (Valhall) {cheapest['mali-g57']['cycles']:.4g} cycles" in text
    # SPIR-V's count calls the high-precision variant cheaper; Valhall's cycles do not.
    assert cheapest["precision"] == "medium"
    assert run_cli("validate", output).code == 0


def test_the_figures_cache_is_used_only_when_sound(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    gpu = mobile.GPUS["mali-g57"]
    fragment = ONE_FMA.replace("0.75", "0.625")  # a shader no other test compiles
    cost._remembered.cache_clear()
    monkeypatch.setattr(mobile, "missing_reason", lambda *_: None)  # the tools are not under tmp_path
    monkeypatch.setattr(mobile, "compilers_folder", lambda: Path.home() / ".cache" / "shgen" / _folder_name())
    key = cost.hashlib.sha256("\0".join((gpu.identity(), VERTEX, fragment)).encode()).hexdigest()
    entry = cost.figures_folder() / f"{key[:40]}.json"
    planted = dict.fromkeys(gpu.metrics, 7.0)
    entry.parent.mkdir(parents=True)
    bad_entries = [
        {"key": key, "figures": {**planted, "cycles": "7"}},
        {"key": key, "figures": {**planted, "cycles": -1}},
        {"key": key, "figures": {**planted, "cycles": 1e300}},
        {"key": key, "figures": {**planted, "extra": 1}},
        {"key": key, "figures": {**planted, "instructions": 7.5}},  # counts are whole
        {"key": key, "figures": {**planted, "cycles": 1e-6}},  # cycles are the largest share
        {"key": key, "figures": {**planted, "cycles": 7, "fma": True}},
        {"key": "0" * 64, "figures": planted},
        {"key": key, "figures": planted, "note": "<script>"},
    ]
    for document in bad_entries:
        entry.write_text(json.dumps(document))
        cost._remembered.cache_clear()
        figures = cost.gpu_figures(gpu, VERTEX, fragment)
        assert figures["cycles"] != 7.0 and figures == mobile.fragment_figures(gpu, VERTEX, fragment)
        assert json.loads(entry.read_text())["figures"] == figures  # replaced by the compiled figures
    entry.write_text(json.dumps({"key": key, "figures": planted}))
    os.chmod(entry, 0o666)
    cost._remembered.cache_clear()
    assert cost.gpu_figures(gpu, VERTEX, fragment)["cycles"] != 7.0  # others may write it: not trusted
    entry.write_text(json.dumps({"key": key, "figures": planted}))
    os.chmod(entry, 0o600)
    cost._remembered.cache_clear()
    assert cost.gpu_figures(gpu, VERTEX, fragment) == planted  # a sound entry is what a hit returns


def _folder_name() -> str:
    return f"mesa-{mobile.MESA_VERSION}-{mobile.patch_digest()}"


def test_figures_are_read_exactly_or_refused() -> None:
    valhall = mobile.GPUS["mali-g57"]
    line = (
        "SHADER-DB: MESA_SHADER_FRAGMENT shader: 88 inst, 0.703125 cycles, 0.703125 fma, 0.625000 cvt,"
        " 0.000000 sfu, 0.375000 v, 0.000000 t, 0.015625 ls, 14 quadwords, 2 threads, 0 loops, 1:2 spills:fills"
    )
    figures = mobile.parse_figures(valhall, "", "SHADER-DB: MESA_SHADER_VERTEX shader: 1 inst\n" + line + "\n")
    assert figures == {
        "cycles": 0.703125, "fma": 0.703125, "cvt": 0.625, "sfu": 0.0, "v": 0.375, "t": 0.0, "ls": 0.015625,
        "instructions": 88, "threads": 2, "spills": 3,
    }  # fmt: skip
    for broken in (
        line.replace("0.703125 cycles", "nan cycles"),
        line.replace("FRAGMENT", "VERTEX"),
        line.replace("0.703125 cycles", "0.9 cycles"),  # not the largest share: not what Mesa computes
        "",
    ):
        with pytest.raises(ToolFailure):
            mobile.parse_figures(valhall, "", broken)
    bifrost = mobile.GPUS["mali-g52"]
    line = (
        "SHADER-DB: MESA_SHADER_FRAGMENT shader: 57 inst, 40 tuples, 9 clauses, 2.000000 cycles, 2.000000 arith,"
        " 0.000000 texture, 0.187500 vary, 0.000000 ldst, 20 quadwords, 2 threads, 6 preloads, 0 loops,"
        " 0:0 spills:fills"
    )
    assert mobile.parse_figures(bifrost, "", line) == {
        "cycles": 2.0, "arith_cycles": 2.0, "texture": 0.0, "vary": 0.1875, "ldst": 0.0,
        "instructions": 57, "threads": 2, "spills": 0,
    }  # fmt: skip
    adreno = mobile.GPUS["adreno-630"]
    summary = (
        "; FRAG prog 0/0: 30 instr, 3 nops, 27 non-nops, 1 mov, 0 cov, 64 dwords\n"
        "; FRAG prog 0/0: 2 last-baryf, 0 half, 4 full, 12 constlen\n"
        "; FRAG prog 0/0: 1 cat0, 1 cat1, 4 cat2, 20 cat3, 0 cat4, 0 cat5, 0 cat6, 0 cat7, \n"
    )
    assert mobile.parse_figures(adreno, summary, "") == {
        "instructions": 30, "nops": 3, "cat3": 20, "half_registers": 0, "full_registers": 4, "constlen": 12,
    }  # fmt: skip
    with pytest.raises(ToolFailure):
        mobile.parse_figures(adreno, summary.replace("; FRAG prog 0/0: 2 last", "; VERT prog 0/0: 2 last"), "")


def _stub_compilers(cache: Path, script: str, only: str | None = None) -> Path:
    """Stand-ins for Mesa's tools in a cache folder of their own, modes as setup leaves them."""
    folder = cache / "shgen" / f"mesa-{mobile.MESA_VERSION}-{mobile.patch_digest()}"
    folder.mkdir(parents=True)
    for tool in ("ir3_compiler", "bifrost_compiler"):
        if only in (None, tool):
            (folder / tool).write_text(script)
            os.chmod(folder / tool, 0o755)
    return folder


def test_a_compiler_that_fails_is_one_line_and_writes_nothing(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    _stub_compilers(tmp_path / "cache", "#!/bin/sh\necho 'compile error: boom'\nexit 1\n")
    cost._remembered.cache_clear()
    output = tmp_path / "a.glsl"
    for command in (
        ("emit", FOREST, "--lang", "glsl", "--gpu", "mali-g57", "-o", output),
        ("tradeoff", FOREST, "--orders", "2", "--forms", "folded", "--gpu", "adreno-630"),
    ):
        result = run_cli(*command)
        assert result.code == 2 and result.stderr.count("\n") == 1, result.stderr
        assert "counting cost on" in result.stderr and "boom" in result.stderr and "internal" not in result.stderr
    assert not output.exists()
    with pytest.raises(shgen.ShgenError, match="boom"):
        shgen.emit(str(FOREST), lang="glsl", gpu="mali-g52")


def test_a_gpu_needs_only_its_own_compiler(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    real = Path.home() / ".cache" / "shgen" / f"mesa-{mobile.MESA_VERSION}-{mobile.patch_digest()}"
    folder = _stub_compilers(tmp_path / "cache", "", only="none")
    (folder / "ir3_compiler").write_bytes((real / "ir3_compiler").read_bytes())
    os.chmod(folder / "ir3_compiler", 0o755)
    cost._remembered.cache_clear()
    report = tmp_path / "t.json"
    adreno = run_cli("tradeoff", FOREST, "--orders", "2", "--forms", "folded", "--gpu", "adreno-630", "--json", report)
    assert adreno.code == 0, adreno.stderr
    mali = run_cli("tradeoff", FOREST, "--orders", "2", "--gpu", "mali-g57")
    assert mali.code == 2 and "bifrost_compiler" in mali.stderr
    default = run_cli("tradeoff", FOREST, "--orders", "2", "--forms", "folded", "--json", report)
    assert default.code == 0 and "some GPUs left out" in default.stderr
    assert json.loads(report.read_text())["targets"] == ["adreno-630"]


def test_a_relative_cache_home_is_ignored(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("XDG_CACHE_HOME", "cache")  # as the XDG specification says: not a base folder
    _stub_compilers(tmp_path / "cache", "#!/bin/sh\ntouch planted\n")
    assert mobile.compilers_folder() == Path.home() / ".cache" / "shgen" / mobile.compilers_folder().name
    assert cost.figures_folder().is_absolute()
    cost._remembered.cache_clear()
    result = run_cli("emit", FOREST, "--lang", "glsl-es", "--gpu", "adreno-630", "-o", tmp_path / "a.glsl")
    assert result.code == 0, result.stderr
    assert not (tmp_path / "planted").exists() and not list(tmp_path.glob("**/planted"))


def test_without_the_compilers_tradeoff_says_so_once_and_gpu_names_the_build_command(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "empty"))
    report = tmp_path / "t.json"
    result = run_cli("tradeoff", FOREST, "--orders", "2", "--forms", "folded", "--json", report)
    assert result.code == 0, result.stderr
    assert result.stderr.count("costs are SPIR-V counts only") == 1
    assert "bash scripts/setup.sh --mobile-compilers" in result.stderr
    assert json.loads(report.read_text())["targets"] == ["spirv"]
    for command in (
        ("tradeoff", FOREST, "--gpu", "mali-g57"),
        ("emit", FOREST, "--lang", "glsl-es", "--gpu", "adreno-630", "-o", tmp_path / "e.glsl"),
        ("emit", FOREST, "--lang", "glsl-es", "--max-error", "0.05", "--gpu", "mali-g52", "-o", tmp_path / "e.glsl"),
    ):
        refused = run_cli(*command)
        assert refused.code == 2 and refused.stderr.count("\n") == 1, refused.stderr
        assert "bash scripts/setup.sh --mobile-compilers" in refused.stderr
    assert not (tmp_path / "e.glsl").exists()


def test_a_tool_others_may_write_is_not_run(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    folder = mobile.compilers_folder()
    folder.mkdir(parents=True)
    for tool in ("ir3_compiler", "bifrost_compiler"):
        (folder / tool).write_text("#!/bin/sh\necho planted\n")
        os.chmod(folder / tool, 0o755)
    assert mobile.missing_reason() is None
    os.chmod(folder / "bifrost_compiler", 0o777)
    assert "may be written by another user" in str(mobile.missing_reason())
    os.chmod(folder / "bifrost_compiler", 0o755)
    os.chmod(folder, 0o777)
    assert "may be written by another user" in str(mobile.missing_reason())
    os.chmod(folder, 0o755)
    (folder / "ir3_compiler").unlink()
    (folder / "ir3_compiler").symlink_to(folder / "bifrost_compiler")
    assert "not an executable file" in str(mobile.missing_reason())
    assert stat.S_ISLNK(os.lstat(folder / "ir3_compiler").st_mode)


def test_gpu_names_are_checked() -> None:
    for words in ("nvidia", "mali-g57,", ",", "mali-g57,mali-g99"):
        result = run_cli("tradeoff", FOREST, "--gpu", words)
        assert result.code == 2 and "--gpu" in result.stderr, words


APT_SOURCES = """Types: deb
# a comment
URIs: http://mirror.invalid/debian
Suites: bookworm bookworm-updates
Components: main contrib
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: https://third.party.invalid/apt
Suites: nodistro
Components: main

Types: deb
Enabled: No
URIs: http://disabled.invalid/debian
Suites: bookworm
Components: main

types: deb
uris: http://lower.invalid/debian-security
suites: bookworm-security
components: main

Types: deb
URIs: http://inline-key.invalid/debian
Suites: bookworm
Components: main
Signed-By:
 -----BEGIN PGP PUBLIC KEY BLOCK-----
 .
 mDMEY...
 -----END PGP PUBLIC KEY BLOCK-----
"""
ONE_LINE = """deb [signed-by=/usr/share/keyrings/docker.gpg] https://docker.invalid/linux/debian bookworm stable
deb http://plain.invalid/debian bookworm main # a trailing comment
"""


def test_the_deb_src_entry_is_derived_from_the_machines_own_debian_sources(tmp_path, capsys) -> None:
    apt = tmp_path / "apt"
    (apt / "sources.list.d").mkdir(parents=True)
    (apt / "sources.list.d" / "debian.sources").write_text(APT_SOURCES)
    (apt / "sources.list").write_text(ONE_LINE)
    script = runpy.run_path(str(ROOT / "scripts" / "deb_src_entries.py"))
    assert script["main"](apt) == 0
    # Debian's archive only: not a third party's suite, not a disabled entry, not an archive pinned
    # to another key (docker's, or one given inline), whatever the field names' case.
    assert capsys.readouterr().out == (
        "Types: deb-src\nURIs: http://mirror.invalid/debian\nSuites: bookworm bookworm-updates\n"
        "Components: main contrib\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n\n"
        "Types: deb-src\nURIs: http://lower.invalid/debian-security\nSuites: bookworm-security\n"
        "Components: main\n\n"
        "Types: deb-src\nURIs: http://plain.invalid/debian\nSuites: bookworm\nComponents: main\n"
    )
    assert script["main"](tmp_path / "nothing") == 1
    # No mirror is named anywhere in what builds the compilers.
    for path in ("scripts/mobile_compilers.sh", "scripts/deb_src_entries.py", "scripts/setup.sh"):
        assert not re.search(r"https?://", (ROOT / path).read_text()), path


def test_the_spirv_counts_cache_is_used_only_when_sound(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    source = "#version 330\nlayout(location = 0) out vec4 c;\nuniform vec4 u;\nvoid main() { c = u * u.x + 0.375; }\n"
    compiled = cost.count_spirv(cost.optimised_disassembly(source))
    counted = {kind: int(compiled[kind]) for kind in cost.SPIRV_COUNTS}
    assert cost.spirv_counts(source) == counted  # a miss: compiled, counted and kept
    key = cost.hashlib.sha256("\0".join((cost.spirv_identity(), source)).encode()).hexdigest()
    entry = cost.spirv_counts_folder() / f"{key[:40]}.json"
    assert json.loads(entry.read_text()) == {"key": key, "counts": counted}
    assert entry.stat().st_mode & 0o777 == 0o600
    planted = dict.fromkeys(cost.SPIRV_COUNTS, 7)
    bad_entries = [
        {"key": key, "counts": {**planted, "adds": "7"}},
        {"key": key, "counts": {**planted, "adds": -1}},
        {"key": key, "counts": {**planted, "adds": 10**12}},
        {"key": key, "counts": {**planted, "adds": 7.0}},  # counts are integers in JSON
        {"key": key, "counts": {**planted, "adds": True}},
        {"key": key, "counts": {**planted, "extra": 1}},
        {"key": key, "counts": {kind: 7 for kind in cost.SPIRV_COUNTS[1:]}},
        {"key": "0" * 64, "counts": planted},
        {"key": key, "counts": planted, "note": "<script>"},
        [key, planted],
    ]
    for document in bad_entries:
        entry.write_text(json.dumps(document))
        assert cost.spirv_counts(source) == counted, document
        assert json.loads(entry.read_text())["counts"] == counted  # replaced by the counted figures
    entry.write_text(json.dumps({"key": key, "counts": planted}))
    os.chmod(entry, 0o666)
    assert cost.spirv_counts(source) == counted  # others may write it: not trusted
    entry.write_text(json.dumps({"key": key, "counts": planted}))
    os.chmod(entry, 0o600)
    monkeypatch.setattr(cost, "optimised_disassembly", lambda _: pytest.fail("a sound entry compiled again"))
    assert cost.spirv_counts(source) == planted  # a sound entry is what a hit returns, with no compiler run
