#!/usr/bin/env bash
# The main job on a bundled sample: bake the coefficients, emit all four languages, validate them.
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
"$shgen" validate out/forest.glsl out/forest_es.glsl out/forest.hlsl out/forest.metal
echo "demo: wrote out/forest.json and the GLSL, GLSL ES, HLSL and Metal snippets in out/"
