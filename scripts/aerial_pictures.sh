#!/usr/bin/env bash
# The README's two aerial pictures: each recipe's debug picture beside its buildings in
# 3D on the image (docs/img/aerial_rendered.png, docs/img/aerial_atlanta.png). Run after
# scripts/setup.sh; the Atlanta one needs ../shared/data beside the checkout.
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
.venv/bin/vcm run recipes/aerial_rendered.yaml -o "$work/rendered" >/dev/null
.venv/bin/vcm run recipes/aerial.yaml -o "$work/atlanta" >/dev/null
.venv/bin/python - "$work" <<'PY'
import sys
from pathlib import Path

from PIL import Image

work = Path(sys.argv[1])
for name, stem, debug in (("rendered", "aerial_rendered", "aerial_rendered_debug"), ("atlanta", "aerial", "aerial_debug")):
    left = Image.open(work / name / "out" / f"{debug}.png").convert("RGB")
    left = left.resize((760, 760), Image.LANCZOS)
    right = Image.open(work / name / "out" / f"{stem}.png").convert("RGB")
    right = right.resize((1216, 760), Image.LANCZOS)
    sheet = Image.new("RGB", (760 + 1216, 760), (255, 255, 255))
    sheet.paste(left, (0, 0))
    sheet.paste(right, (760, 0))
    sheet.save(f"docs/img/aerial_{name}.png", optimize=True)
    print(f"docs/img/aerial_{name}.png")
PY
