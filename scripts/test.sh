#!/usr/bin/env bash
# Lint, type-check the modules mypyc compiles, then run every test suite (core and
# plugins) with the shared configuration, and the suites of the plugins with compiled
# modules once more on their plain Python (vcm_core/compiled.py; both must pass).
set -euo pipefail
cd "$(dirname "$0")/.."
.venv/bin/ruff check .
.venv/bin/python scripts/typecheck.py
.venv/bin/python -m pytest "$@"
VCM_PURE=1 .venv/bin/python -m pytest -q plugins/emotion/tests plugins/building_creator/tests plugins/polygon_reductor/tests
