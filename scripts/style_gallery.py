"""The README's style gallery: recipes/styles.yaml's pictures (vcm's PNG exporter) beside
screenshots of its GLBs in three.js (the default GLTFLoader set-up, in headless
Chromium, from the GLB's own "gallery" camera), one row per style.

    .venv/bin/vcm run recipes/styles.yaml && .venv/bin/python scripts/style_gallery.py
"""

from __future__ import annotations

import functools
import http.server
import io
import shutil
import sys
import threading
from pathlib import Path

from PIL import Image, ImageDraw

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "recipes" / "out" / "styles"
STYLES = ("plain", "cel", "line", "hatching", "watercolour")
WIDTH, HEIGHT = 960, 600
PAGE = """<!doctype html><html><body style="margin:0;background:#fff">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js",
                                      "three/addons/": "/three/examples/jsm/"}}</script>
<script type="module">
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setSize(WIDTH, HEIGHT);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 1.5));
const gltf = await new GLTFLoader().loadAsync(new URLSearchParams(location.search).get("glb"));
scene.add(gltf.scene);
const camera = gltf.cameras.find((c) => c.name === "gallery");
camera.aspect = WIDTH / HEIGHT;
camera.updateProjectionMatrix();
renderer.render(scene, camera);
window.rendered = true;
</script></body></html>""".replace("WIDTH", str(WIDTH)).replace("HEIGHT", str(HEIGHT))


def main() -> int:
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None or not (OUT / "plain.glb").exists():
        print("needs Debian's chromium and the outputs of recipes/styles.yaml", file=sys.stderr)
        return 1
    (OUT / "index.html").write_text(PAGE)
    three = OUT / "three"
    if not three.exists():
        three.symlink_to(ROOT / "node_modules" / "three")
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(OUT))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}"
    sheet = Image.new("RGB", (2 * 640, len(STYLES) * 400), "white")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=[
            "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox", "--disable-dev-shm-usage"])
        for row, style in enumerate(STYLES):
            page = browser.new_page(viewport={"width": WIDTH, "height": HEIGHT})
            page.goto(f"{url}/index.html?glb={style}.glb")
            page.wait_for_function("window.rendered === true", timeout=120_000)
            shot = Image.open(io.BytesIO(page.locator("canvas").screenshot())).convert("RGB")
            page.close()
            ours = Image.open(OUT / f"{style}.png").convert("RGB")
            for col, (picture, label) in enumerate(((ours, f"{style}: vcm's PNG"), (shot, f"{style}: three.js"))):
                picture = picture.resize((640, 400), Image.LANCZOS)
                draw = ImageDraw.Draw(picture)
                draw.rectangle((8, 8, 16 + 7 * len(label), 28), fill=(255, 255, 255))
                draw.text((12, 12), label, fill=(20, 20, 20))
                sheet.paste(picture, (col * 640, row * 400))
        browser.close()
    server.shutdown()
    (OUT / "three").unlink()
    sheet.save(ROOT / "docs" / "img" / "styles.png", optimize=True)
    print("wrote docs/img/styles.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
