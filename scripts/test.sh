#!/usr/bin/env bash
# The whole test suite on a fresh machine: install what is missing, lint, check that the
# checked-in sample headers match their config, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/ruff check shgen tests benchmarks
.venv/bin/ruff format --check shgen tests benchmarks
.venv/bin/shgen check --config samples/shgen.toml
source scripts/test_env.sh
.venv/bin/python -m pytest -q "${PARALLEL[@]}" "$@"
