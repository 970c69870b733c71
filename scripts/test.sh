#!/usr/bin/env bash
# The whole test suite on a fresh machine: install what is missing, lint, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/ruff check shgen tests benchmarks
.venv/bin/python -m pytest -q "$@"
