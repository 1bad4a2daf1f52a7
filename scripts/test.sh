#!/usr/bin/env bash
# Lint, then run every test suite (core and plugins) with the shared configuration.
set -euo pipefail
cd "$(dirname "$0")/.."
.venv/bin/ruff check .
exec .venv/bin/python -m pytest "$@"
