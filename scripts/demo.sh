#!/usr/bin/env bash
# The main job on a bundled sample: bake the coefficients, emit every language, validate them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p out
shgen=.venv/bin/shgen
# Every command reads the same sample, so each would repeat its warnings (forest.exr's few
# texels a hair below zero): the demo says each line once.
exec 2> >(awk '!seen[$0]++' >&2)
"$shgen" bake samples/forest.exr --order 3 -o out/forest.json
"$shgen" emit samples/forest.exr --lang glsl -o out/forest.glsl
"$shgen" emit samples/forest.exr --lang glsl-es -o out/forest_es.glsl
"$shgen" emit samples/forest.exr --lang hlsl -o out/forest.hlsl
"$shgen" emit samples/forest.exr --lang metal -o out/forest.metal
"$shgen" emit samples/forest.exr --lang wgsl --precision medium -o out/forest.wgsl
"$shgen" emit samples/forest.exr --lang unity-hlsl -o out/forest_unity.hlsl
# For a Mali-G57 phone: the variant within 2% that Mesa's Valhall compiler counts cheapest.
"$shgen" emit samples/forest.exr --lang glsl-es --max-error 0.02 --gpu mali-g57,adreno-630 -o out/forest_mali.glsl
"$shgen" validate out/forest.glsl out/forest_es.glsl out/forest.hlsl out/forest.metal out/forest.wgsl out/forest_unity.hlsl \
    out/forest_mali.glsl
echo "demo: wrote out/forest.json and the GLSL, GLSL ES, HLSL, Metal, WGSL and Unity snippets in out/"
echo "demo: out/forest_mali.glsl is the cheapest variant within 2% on Mali-G57 (its banner says why)"
