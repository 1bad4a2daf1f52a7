"""Each style's GLB in three.js (its default GLTFLoader set-up, no shader of vcm's) in
real headless Chromium (Debian's ``chromium`` through Playwright's
``executable_path``): the screenshot shows the bands, lines, strokes or washes."""

from __future__ import annotations

import functools
import http.server
import io
import os
import shutil
import threading
from pathlib import Path

import numpy as np
import pytest

from vcm_core.recipe.load import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe

playwright = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install playwright)")

ROOT = Path(__file__).resolve().parents[3]
THREE = ROOT / "node_modules" / "three"
CHROMIUM = os.environ.get("VCM_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed (apt install chromium)"),
    pytest.mark.skipif(not THREE.exists(), reason="three.js is not installed (npm install, as scripts/setup.sh does)"),
]
ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox", "--disable-dev-shm-usage"]
STYLES = ("plain", "cel", "line", "hatching", "watercolour")

PAGE = """<!doctype html><html><body style="margin:0;background:#fff">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js",
                                      "three/addons/": "/three/examples/jsm/"}}</script>
<script type="module">
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
renderer.setSize(640, 400);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.0));
const gltf = await new GLTFLoader().loadAsync(new URLSearchParams(location.search).get("glb"));
scene.add(gltf.scene);
const box = new THREE.Box3().setFromObject(gltf.scene);
const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
const camera = new THREE.PerspectiveCamera(35, 640 / 400, size / 100, size * 10);
camera.position.copy(centre).add(new THREE.Vector3(-0.45, 0.55, 0.75).multiplyScalar(size * 0.9));
camera.lookAt(centre);
renderer.render(scene, camera);
window.rendered = true;
</script></body></html>"""

RECIPE = """vcm: 1
scene: {name: styles, location: {lat: 60.1716, lon: 24.9443}}
steps:
  - use: building_creator.roofs
    with:
      footprints:
        - {name: a, points: [[0, 0], [20, 0], [20, 12], [0, 12]], height_m: 16, levels: 4, roof_shape: gabled}
        - {name: b, points: [[26, -4], [40, -4], [40, 14], [26, 14]], height_m: 26, levels: 7, roof_shape: hipped}
        - {name: c, points: [[4, 18], [16, 18], [16, 30], [4, 30]], height_m: 10, levels: 3, roof_shape: pyramidal}
  - use: environment.sky
    with: {date: "2026-06-21", time: "10:00", timezone: Europe/Helsinki}
outputs:
"""


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The styled GLBs and the page, served over HTTP from one folder."""
    folder = tmp_path_factory.mktemp("site")
    outputs = "  - {format: glb, path: plain.glb}\n" + "".join(
        f"  - {{format: glb, path: {s}.glb, steps: [{{use: city_shader.style, with: {{style: {s}}}}}]}}\n"
        for s in STYLES[1:])
    (folder / "r.yaml").write_text(RECIPE + outputs)
    registry = Registry()
    run_recipe(load_recipe(folder / "r.yaml", registry, []), registry, stream=io.StringIO())
    (folder / "index.html").write_text(PAGE)
    (folder / "three").symlink_to(THREE)
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()


@pytest.fixture(scope="module")
def shots(site):
    from PIL import Image

    pictures = {}
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        for style in STYLES:
            page = browser.new_page(viewport={"width": 640, "height": 400})
            errors: list[str] = []
            page.on("pageerror", lambda e, errors=errors: errors.append(str(e)))
            page.goto(f"{site}/index.html?glb={style}.glb")
            page.wait_for_function("window.rendered === true", timeout=60_000)
            png = page.locator("canvas").screenshot()
            assert not errors, errors
            pictures[style] = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
            if os.environ.get("VCM_SCREENSHOTS"):
                Image.open(io.BytesIO(png)).save(Path(os.environ["VCM_SCREENSHOTS"]) / f"style_{style}_three.png")
            page.close()
        browser.close()
    return pictures


def _drawn(picture):
    return np.abs(picture - 255).sum(axis=2) > 12  # not the white background


def _shares(picture, mask):
    colours, counts = np.unique(picture[mask].reshape(-1, 3), axis=0, return_counts=True)
    return colours, counts / counts.sum()


def test_every_style_draws_the_city(shots):
    for style, picture in shots.items():
        assert 0.05 < _drawn(picture).mean() < 0.9, style


def test_cel_shows_flat_bands_not_smooth_shading(shots):
    picture = shots["cel"]
    _, shares = _shares(picture, _drawn(picture))
    # A few flat tones hold nearly every pixel (2-4 tones per material, a few materials
    # and the outline), where smooth shading spreads over many shades.
    top = np.sort(shares)[::-1]
    assert top[:16].sum() > 0.9
    assert (shares > 0.01).sum() >= 3


def test_line_is_dark_lines_on_paper(shots):
    picture = shots["line"]
    drawn = _drawn(picture)
    dark = (picture.max(axis=2) < 90) & drawn
    paper = (np.abs(picture - np.array([245, 240, 230])).sum(axis=2) < 30) & drawn
    assert 0.02 < dark.sum() / drawn.sum() < 0.5
    assert paper.sum() > dark.sum()  # mostly paper, drawn over with lines


def test_hatching_is_strokes(shots):
    picture = shots["hatching"].mean(axis=2)
    drawn = _drawn(shots["hatching"])
    # Strokes: dark pixels beside light ones, row by row, where plain shading is smooth.
    jumps = np.abs(np.diff(picture, axis=1))[drawn[:, 1:] & drawn[:, :-1]]
    plain = shots["plain"].mean(axis=2)
    plain_jumps = np.abs(np.diff(plain, axis=1))[_drawn(shots["plain"])[:, 1:] & _drawn(shots["plain"])[:, :-1]]
    assert (jumps > 60).mean() > 5 * max((plain_jumps > 60).mean(), 1e-3)


def test_watercolour_is_washes_of_a_few_pigments(shots):
    picture = shots["watercolour"]
    drawn = _drawn(picture)
    # Washes vary within a facet (pigment, grain and pooled edges): many shades...
    colours, _ = _shares(picture, drawn)
    assert len(colours) > 200
    # ...of few hues: the palette's.
    hsv = picture[drawn].astype(float)
    hue = np.degrees(np.arctan2(np.sqrt(3) * (hsv[:, 1] - hsv[:, 2]), 2 * hsv[:, 0] - hsv[:, 1] - hsv[:, 2])) % 360
    histogram, _ = np.histogram(hue, bins=36, range=(0, 360))
    assert (histogram / histogram.sum() > 0.02).sum() <= 12
