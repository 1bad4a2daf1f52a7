"""An outside judgement of the expressions: a photo-trained facial-expression classifier.

The classifier is face-api's (npm ``@vladmandic/face-api``, MIT; its weights ship in
the package): a tiny face detector, then a CNN trained on photographs of faces that
names seven expressions. It runs in headless Chromium (Debian's ``chromium``, driven
by Playwright) on heads rendered here, so nothing of vcm's is in the loop but the
pictures. A face the detector misses is classified whole, and said to be missed.
"""

from __future__ import annotations

import base64
import functools
import http.server
import io
import os
import shutil
import tempfile
import threading
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from vcm_core.components import EMOTIONS

PACKAGE = "@vladmandic/face-api"
#: the classifier's names for the six expressions (and its seventh, neutral)
CLASSES = ("neutral", "happy", "sad", "angry", "fearful", "disgusted", "surprised")
OURS = {"neutral": "neutral", "happy": "happy", "sad": "sad", "anger": "angry", "fear": "fearful",
        "disgust": "disgusted", "surprise": "surprised"}
CHROMIUM_ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox", "--disable-dev-shm-usage"]
#: the views a head is judged from: turned this far left and right of frontal (degrees)
VIEWS_DEG = (-20.0, -10.0, 0.0, 10.0, 20.0)

_PAGE = """<!doctype html><html><body><script type="module">
import * as faceapi from './face-api/dist/face-api.esm.js';
await faceapi.tf.setBackend('webgl');
await faceapi.tf.ready();
await faceapi.nets.tinyFaceDetector.loadFromUri('./face-api/model');
await faceapi.nets.faceExpressionNet.loadFromUri('./face-api/model');
window.classify = async (src) => {
  const img = new Image(); img.src = src; await img.decode();
  const found = await faceapi.detectSingleFace(img, new faceapi.TinyFaceDetectorOptions({inputSize: 320,
    scoreThreshold: 0.2})).withFaceExpressions();
  if (found) return {found: true, expressions: found.expressions};
  return {found: false, expressions: await faceapi.nets.faceExpressionNet.predictExpressions(img)};
};
window.ready = true;
</script></body></html>"""


def chromium() -> str | None:
    return os.environ.get("VCM_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")


def classify(images: Iterable[np.ndarray], node_modules: Path) -> list[dict]:
    """For each RGB image, ``{"found": bool, "expressions": {class: probability}}``."""
    from PIL import Image
    from playwright.sync_api import sync_playwright

    browser_path = chromium()
    if browser_path is None:
        raise RuntimeError("Debian's chromium is needed to run the classifier")
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        (root / "index.html").write_text(_PAGE)
        (root / "face-api").symlink_to(node_modules / PACKAGE)

        class Quiet(http.server.SimpleHTTPRequestHandler):
            def log_message(self, *args) -> None:
                pass

        server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=tmp))
        threading.Thread(target=server.serve_forever, daemon=True).start()
        out = []
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=browser_path, args=CHROMIUM_ARGS)
                page = browser.new_page()
                page.goto(f"http://127.0.0.1:{server.server_address[1]}/index.html")
                page.wait_for_function("window.ready === true", timeout=120_000)
                for image in images:
                    buffer = io.BytesIO()
                    Image.fromarray(image).save(buffer, format="PNG")
                    url = "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode()
                    out.append(page.evaluate("(src) => window.classify(src)", url))
                browser.close()
        finally:
            server.shutdown()
    return out


def judge_expressions(head, levels: Iterable[int], node_modules: Path,
                      views: Iterable[float] = VIEWS_DEG) -> dict[tuple[str, int], np.ndarray]:
    """The classifier's probabilities (in :data:`CLASSES` order), averaged over ``views``,
    for the neutral face (``("neutral", 0)``) and each expression at each level."""
    from vcm_face.controls import control_weights
    from vcm_face.pose import pose
    from vcm_face.render import HeadRenderer

    views = tuple(views)
    cells = [("neutral", 0)] + [(e, int(level)) for level in levels for e in EMOTIONS]
    images = []
    for yaw in views:
        renderer = HeadRenderer(head, size=(360, 420), yaw_deg=yaw)
        for emotion, level in cells:
            images.append(renderer.frame(pose(head, control_weights({emotion: level}) if level else {})))
        renderer.close()
    results = classify(images, node_modules)
    table = {}
    for k, cell in enumerate(cells):
        rows = [results[v * len(cells) + k]["expressions"] for v in range(len(views))]
        table[cell] = np.mean([[row[c] for c in CLASSES] for row in rows], axis=0)
    return table


def recognised(table: dict[tuple[str, int], np.ndarray], level: int) -> list[str]:
    """The expressions whose top class at ``level`` is their own."""
    return [e for e in EMOTIONS if CLASSES[int(np.argmax(table[(e, level)]))] == OURS[e]]
