#!/usr/bin/env bash
# The main job on a bundled sample: bake the coefficients, emit every language, validate them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p out
shgen=.venv/bin/shgen
"$shgen" bake samples/forest.exr --order 3 -o out/forest.json
"$shgen" emit samples/forest.exr --lang glsl -o out/forest.glsl
"$shgen" emit samples/forest.exr --lang glsl-es -o out/forest_es.glsl
"$shgen" emit samples/forest.exr --lang hlsl -o out/forest.hlsl
"$shgen" emit samples/forest.exr --lang metal -o out/forest.metal
"$shgen" emit samples/forest.exr --lang wgsl --precision medium -o out/forest.wgsl
"$shgen" emit samples/forest.exr --lang unity-hlsl -o out/forest_unity.hlsl
"$shgen" validate out/forest.glsl out/forest_es.glsl out/forest.hlsl out/forest.metal out/forest.wgsl out/forest_unity.hlsl
echo "demo: wrote out/forest.json and the GLSL, GLSL ES, HLSL, Metal, WGSL and Unity snippets in out/"
