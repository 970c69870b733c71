#!/usr/bin/env bash
# The whole test suite on a fresh machine: install what is missing, lint, check that the
# checked-in sample headers match their config, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/ruff check shgen tests benchmarks
.venv/bin/ruff format --check shgen tests benchmarks
.venv/bin/shgen check --config samples/shgen.toml
# One worker per core; each test file stays on one worker, so a module's GL, WebGPU and
# browser contexts and its fixtures are made once.
.venv/bin/python -m pytest -q -n auto --dist loadfile "$@"
