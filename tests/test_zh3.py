"""ZH3 (Roughton et al., I3D 2024) against the formulas written out here from the paper, on the
reference's own projection: bands 0 and 1, plus per channel one zonal band-2 term about the
axis of the luminance's band 1, its coefficient the least-squares zonal fit of band 2 (zh3) or
L0 (0.08 r + 0.6 r^2) with r = |L1 . a| / L0 (zh3-hallucinated). Executed in every language;
a map that is zonal about its own axis loses nothing to ZH3; tradeoff lists both forms at their
order, and the cheapest variant within a bound can be an order with lights."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, world_languages, write_exr
from test_lights import PLACES, SUN, _equirect

from shgen.languages import LANGUAGES

FOREST = Path(__file__).resolve().parent.parent / "samples" / "forest.exr"
LUMINANCE = np.array([0.2126, 0.7152, 0.0722])


def _y20(t: np.ndarray) -> np.ndarray:
    return math.sqrt(5.0 / (16.0 * math.pi)) * (3.0 * t * t - 1.0)


def _zh3_irradiance(coefficients: np.ndarray, normals: np.ndarray, hallucinate: bool) -> np.ndarray:
    """E(n) of ZH3, from radiance coefficients (order 3, or 2 when hallucinating)."""
    band_one = coefficients[[3, 1, 2]]  # (x, y, z) of each channel
    axis = band_one @ LUMINANCE
    axis = axis / np.linalg.norm(axis)
    if hallucinate:
        ratio = np.abs(axis @ band_one) / coefficients[0]
        zonal = coefficients[0] * (0.08 * ratio + 0.6 * ratio**2)
    else:
        basis_at_axis = reference.real_sh(3, axis[None, :])[0, 4:9]
        zonal = math.sqrt(4.0 * math.pi / 5.0) * (basis_at_axis @ coefficients[4:9])
    linear = reference.evaluate(coefficients[:4], normals, "irradiance")
    return linear + reference.lambert(2) * _y20(normals @ axis)[:, None] * zonal[None, :]


@pytest.fixture(scope="module")
def forest_coefficients() -> np.ndarray:
    return reference.project(reference.read_image(FOREST)[..., :3], 3)


@pytest.mark.parametrize("form", ["zh3", "zh3-hallucinated"])
@pytest.mark.parametrize("lang", sorted(world_languages()))
def test_zh3_in_every_language_is_the_papers_formula(tmp_path, forest_coefficients, lang: str, form: str) -> None:
    order = 3 if form == "zh3" else 2
    snippet = tmp_path / f"zh3{LANGUAGES[lang].extensions[0]}"
    options = ["--lang", lang, "--form", form, "--order", order, "--quantity", "irradiance"]
    result = run_cli("emit", FOREST, *options, "-o", snippet)
    assert result.code == 0, result.stderr
    text = snippet.read_text()
    assert "Roughton et al. 2024" in text and "t * t" in text
    normals = reference.check_normals(512)
    expected = _zh3_irradiance(forest_coefficients[: order * order], normals, form == "zh3-hallucinated")
    output = LANGUAGES[lang].run(text, "shIrradiance", normals, None)
    assert np.abs(output - expected).max() <= 2e-5 * np.abs(expected).max()


def test_the_hallucinated_coefficient_of_a_point_light() -> None:
    """A delta light has r = sqrt(3) (Y_1 over Y_0 at the light), so z = L0 (0.08 sqrt(3) + 1.8),
    against the exact zonal coefficient Y_20(1) / Y_00 L0 = sqrt(5) L0."""
    from shgen.zh3 import hallucinated

    direction = np.array([0.0, 0.6, 0.8])
    coefficients = np.repeat(reference.real_sh(2, direction[None, :])[0][:, None], 3, axis=1)
    band_two = hallucinated(coefficients)[4:9, 0]
    zonal = math.sqrt(4.0 * math.pi / 5.0) * (reference.real_sh(3, direction[None, :])[0, 4:9] @ band_two)
    assert zonal == pytest.approx(coefficients[0, 0] * (0.08 * math.sqrt(3.0) + 1.8), rel=1e-12)


def test_a_map_zonal_about_its_axis_loses_nothing_to_zh3(tmp_path) -> None:
    """A cap's coefficients (closed form) are zonal about its centre: ZH3 is the order-3 sum."""
    centre = np.array([0.3, 0.8, -0.52]) / np.linalg.norm([0.3, 0.8, -0.52])
    cap = reference.cap_coefficients(3, centre, math.cos(math.radians(30.0)), 2.0)
    rows = [[float(v), float(0.5 * v), float(0.25 * v)] for v in cap]
    rows[0] = [v + 0.1 for v in rows[0]]  # a background: the axis stays the cap's
    path = tmp_path / "cap.json"
    path.write_text(json.dumps({"order": 3, "coefficients": rows}))
    outputs = {}
    for form in ("folded", "zh3"):
        snippet = tmp_path / f"{form}.glsl"
        assert run_cli("emit", path, "--lang", "glsl", "--form", form, "-o", snippet).code == 0
        outputs[form] = LANGUAGES["glsl"].run(snippet.read_text(), "shRadiance", reference.check_normals(256), None)
    assert np.abs(outputs["zh3"] - outputs["folded"]).max() <= 1e-6 * np.abs(outputs["folded"]).max()


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (["--form", "zh3", "--order", "4"], "the zh3 form is built from SH order 3: use --order 3"),
        (["--form", "zh3-hallucinated"], "the zh3-hallucinated form is built from SH order 2: use --order 2"),
        (["--form", "zh3", "--prune", "0.01"], "--prune is not for the zh3 form"),
    ],
)
def test_zh3_refuses_what_it_is_not(tmp_path, words: list[str], message: str) -> None:
    result = run_cli("emit", FOREST, "--lang", "glsl", *words, "-o", tmp_path / "x.glsl")
    assert result.code == 2 and message in result.stderr
    assert not (tmp_path / "x.glsl").exists()


def test_tradeoff_lists_zh3_and_light_variants_and_max_error_picks_a_light(tmp_path) -> None:
    sun = write_exr(tmp_path / "sun.exr", _equirect([(PLACES["generic"], SUN)]))
    report = tmp_path / "t.json"
    result = run_cli(
        "tradeoff", sun, "--lights", "1", "--orders", "2,3", "--precisions", "high", "--quantity", "irradiance",
        "--json", report,
    )  # fmt: skip
    assert result.code == 0, result.stderr
    assert result.stdout.splitlines()[0].split()[:3] == ["order", "lights", "form"]
    variants = json.loads(report.read_text())["variants"]
    kinds = {(v["order"], v["form"], v["lights"]) for v in variants}
    assert (3, "zh3", 0) in kinds and (2, "zh3-hallucinated", 1) in kinds and (3, "zh3-hallucinated", 0) not in kinds
    # 0 and 1 light; four forms at two orders, ZH3 and its estimate, and the three fitted forms
    # once each (fitted to the highest order)
    assert len(variants) == 2 * (4 * 2 + 2 + 3)
    plain = min(v["max_error"] for v in variants if v["order"] == 3 and v["lights"] == 0)
    lit = min(v["max_error"] for v in variants if v["order"] == 3 and v["lights"] == 1)
    assert lit < 0.2 * plain
    # the cheapest variant within a bound only a light reaches is an order with the light
    bound = 2.0 * lit
    output = tmp_path / "m.glsl"
    chosen = run_cli("emit", sun, "--lang", "glsl", "--quantity", "irradiance", "--lights", "auto",
                     "--max-error", f"{bound:.3g}", "-o", output)  # fmt: skip
    assert chosen.code == 0, chosen.stderr
    assert "+ 1 light," in chosen.stderr and " --lights 1 " in output.read_text()
    assert run_cli("validate", output).code == 0
