"""Rules that join options live in their option set's RULES and are checked by one method,
OptionSet.consistent: each rule names only options its set declares, each one refuses what it
says and lets the rest through, and every command refuses the same way, before any work."""

from __future__ import annotations

import pytest

from shgen.commands.emit import EmitOptions
from shgen.commands.preview import PreviewOptions
from shgen.commands.profiles import ExportOptions
from shgen.commands.tradeoff import TradeoffOptions
from shgen.errors import ShgenError
from shgen.inputs import ImageOptions
from shgen.optionset import OptionSet

RULED: list[type[OptionSet]] = [EmitOptions, ExportOptions, TradeoffOptions, PreviewOptions]

# (options, the message's start) for each rule broken; each row's nearest neighbour that keeps it
# follows in KEPT.
BROKEN = [
    (EmitOptions(lang="glsl", form="folded", constants="c.json"), "--constants is for the forms"),
    (EmitOptions(lang="unity-hlsl", profile="three"), "--lang unity-hlsl takes normals in the world of --profile"),
    (EmitOptions(lang="glsl", profile="three", frame="unity"), "--profile sets the world of the normals itself"),
    (EmitOptions(lang="unity-hlsl", frame="godot"), "--lang unity-hlsl sets the world of the normals itself"),
    (EmitOptions(lang="glsl", form="zh3", order=4), "the zh3 form is built from SH order 3"),
    (EmitOptions(lang="glsl", form="zh3", order=3, prune=0.1), "--prune is not for the zh3 form"),
    (EmitOptions(lang="glsl", form="folded", order=21), "the folded form expands the SH sum"),
    (EmitOptions(lang="glsl", form="folded", lobes=8), "--lobes is for --form sg"),
    (
        EmitOptions(lang="glsl", form="folded", fit_over="latlong"),
        "--fit-over is for the fitted forms: ambient-cube, l1-geomerics, sg",
    ),
    (ExportOptions(profile="three", window="cmgen"), "--window cmgen is Filament's cmgen window"),
    (ExportOptions(profile="unity", specular_size=64), "--specular-size applies to --profile gltf only"),
    (ExportOptions(profile="filament", image=ImageOptions(lights=1)), "--profile filament stores SH only"),
    (TradeoffOptions(orders=tuple(range(1, 102))), "measuring orders 1-101"),
    (TradeoffOptions(forms=("folded",), lobes=5), "--lobes is for the sg form, which --forms leaves out"),
    (PreviewOptions(forms=("folded",), lobes=5), "--lobes is for the sg form, which --forms leaves out"),
    (
        TradeoffOptions(forms=("zh3",), fit_over="cube"),
        "--fit-over is for the fitted forms (ambient-cube, l1-geomerics, sg), which --forms leaves out",
    ),
    (PreviewOptions(forms=("packed",), fit_over="cube"), "--fit-over is for the fitted forms"),
    (
        TradeoffOptions(forms=("ambient-cube", "l1-geomerics"), clamp=True),
        "--clamp is for the forms that can go negative; ambient-cube, l1-geomerics never do",
    ),
    (PreviewOptions(forms=("ambient-cube",), clamp=True), "--clamp is for the forms that can go negative"),
    (PreviewOptions(orders=tuple(range(1, 102))), "measuring orders 1-101"),
]
KEPT = [
    EmitOptions(lang="glsl", form="packed", constants="c.json"),
    EmitOptions(lang="glsl", form="folded", constants="c.json", max_error=0.01),
    EmitOptions(lang="unity-hlsl", profile="unity"),
    EmitOptions(lang="glsl", profile="three"),
    EmitOptions(lang="glsl", frame="unity"),
    EmitOptions(lang="glsl", form="zh3", order=3),
    EmitOptions(lang="glsl", form="zh3", order=5, max_error=0.01),
    EmitOptions(lang="glsl", form="recurrence", order=21),
    EmitOptions(lang="glsl", form="folded", order=20),
    EmitOptions(lang="glsl", form="sg", lobes=8),
    EmitOptions(lang="glsl", form="ambient-cube", fit_over="latlong"),
    EmitOptions(lang="glsl", form="folded", fit_over="latlong", max_error=0.01),
    ExportOptions(profile="filament", window="cmgen"),
    ExportOptions(profile="gltf", specular_size=64),
    ExportOptions(profile="filament"),
    TradeoffOptions(orders=(1, 2, 3)),
    TradeoffOptions(forms=("folded", "sg"), lobes=5),
    TradeoffOptions(forms=("folded", "l1-geomerics"), fit_over="cube"),
    PreviewOptions(fit_over="latlong"),
    TradeoffOptions(forms=("ambient-cube", "sg"), clamp=True),
    PreviewOptions(clamp=True),
    PreviewOptions(),
]


def test_every_rule_joins_options_its_set_declares() -> None:
    for options in RULED:
        assert options.RULES, options
        flags = {declared.flag for declared in options.declared()}
        for rule in options.RULES:
            assert len(rule.joins) >= 2 and set(rule.joins) <= flags, (options, rule.joins)


@pytest.mark.parametrize(("options", "message"), BROKEN, ids=[message[:40] for _, message in BROKEN])
def test_a_broken_rule_is_refused_with_its_reason(options: OptionSet, message: str) -> None:
    with pytest.raises(ShgenError) as raised:
        options.consistent()
    assert str(raised.value).startswith(message), str(raised.value)


@pytest.mark.parametrize("options", KEPT, ids=[repr(o)[:60] for o in KEPT])
def test_options_that_keep_every_rule_pass(options: OptionSet) -> None:
    assert options.consistent() is options


def test_every_rule_is_broken_by_some_case() -> None:
    """Each rule of each set refuses one of BROKEN, so none is dead."""
    broken_rules = set()
    for options, _ in BROKEN:
        for rule in type(options).RULES:
            if rule.broken(options) is not None:
                broken_rules.add((type(options), rule.joins))
    declared = {(options, rule.joins) for options in RULED for rule in options.RULES}
    assert broken_rules == declared


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["emit", "{map}", "--lang", "glsl", "--constants", "c.json", "-o", "{out}/a.glsl"], "--constants is for"),
        (["emit", "{map}", "--lang", "glsl", "--form", "zh3", "--order", "4", "-o", "{out}/a.glsl"], "the zh3"),
        (["export", "{map}", "--profile", "three", "--window", "cmgen", "-o", "{out}/a.json"], "--window cmgen"),
        (["tradeoff", "{map}", "--orders", "1-101"], "measuring orders 1-101"),
        (["preview", "{map}", "--orders", "1-101", "-o", "{out}/p.html"], "measuring orders 1-101"),
    ],
)
def test_each_command_refuses_a_broken_rule_before_reading_the_map(cli, tmp_path, arguments, message) -> None:
    """The map does not exist: the rule is what refuses, so no work was done first."""
    words = [word.format(map=tmp_path / "missing.exr", out=tmp_path) for word in arguments]
    result = cli(*words)
    assert result.code == 2 and result.stderr.startswith("shgen: error: " + message), result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []
