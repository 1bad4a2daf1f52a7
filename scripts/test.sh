#!/usr/bin/env bash
# Lint, then run every test suite (core and plugins) with the shared configuration, and
# the emotion plugin's suite once more on its plain Python (its hot modules are compiled
# at install; both must pass).
set -euo pipefail
cd "$(dirname "$0")/.."
.venv/bin/ruff check .
.venv/bin/python -m pytest "$@"
VCM_EMOTION_PURE=1 .venv/bin/python -m pytest -q plugins/emotion/tests
