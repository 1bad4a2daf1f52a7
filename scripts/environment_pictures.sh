#!/usr/bin/env bash
# The README's four pictures of the default city under the real sun: a midsummer
# morning and noon, an autumn dusk and a winter night, in one sheet
# (docs/img/helsinki_times.png). Run after scripts/setup.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
shot() {  # name date time
  .venv/bin/vcm run recipes/default.yaml -o "$work/$1" --set "steps[4].with.date=\"$2\"" \
    --set "steps[4].with.time=\"$3\"" --set 'outputs[0].path=out/unused.glb' >/dev/null
}
shot morning 2026-06-21 07:30
shot noon 2026-06-21 13:22
shot dusk 2026-09-20 18:55
shot night 2026-12-18 21:00
.venv/bin/python - "$work" <<'PY'
import sys
from pathlib import Path

from PIL import Image, ImageDraw

work = Path(sys.argv[1])
labels = {"morning": "21 June 07:30", "noon": "21 June 13:22", "dusk": "20 September 18:55",
          "night": "18 December 21:00"}
sheet = Image.new("RGB", (1600, 1000))
for k, (name, label) in enumerate(labels.items()):
    picture = Image.open(work / name / "out" / "helsinki.png").convert("RGB").resize((800, 500), Image.LANCZOS)
    draw = ImageDraw.Draw(picture)
    draw.rectangle((10, 10, 20 + 7 * len(label), 30), fill=(255, 255, 255))
    draw.text((15, 14), label, fill=(20, 20, 20))
    sheet.paste(picture, ((k % 2) * 800, (k // 2) * 500))
sheet.save("docs/img/helsinki_times.png", optimize=True)
PY
echo "wrote docs/img/helsinki_times.png"
