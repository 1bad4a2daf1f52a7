"""``vcm tiles serve OUT``: a tiled run's tileset in CesiumJS, served by this process.

The page and CesiumJS (the npm ``cesium`` package's built files, found in the
``node_modules`` the project's set-up installs, or at ``$VCM_CESIUM``) come from the
same server as the tiles, so nothing is fetched from elsewhere: the globe has no
imagery layer and no terrain, only the tiles.
"""

from __future__ import annotations

import functools
import os
import shutil
import threading
from dataclasses import dataclass, field
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from pathlib import Path

from vcm_core.errors import VcmError

CESIUM_BUILD = Path("node_modules") / "cesium" / "Build" / "Cesium"


def find_cesium() -> Path:
    """The CesiumJS build folder: ``$VCM_CESIUM``, or ``node_modules`` in the working
    folder or above it, or above this package (an editable install in the project)."""
    given = os.environ.get("VCM_CESIUM")
    if given:
        if not (Path(given) / "Cesium.js").exists():
            raise VcmError(f"VCM_CESIUM={given}: no Cesium.js there")
        return Path(given)
    for start in (Path.cwd(), Path(__file__).resolve()):
        for folder in [start, *start.parents]:
            if (folder / CESIUM_BUILD / "Cesium.js").exists():
                return folder / CESIUM_BUILD
    raise VcmError("CesiumJS is not installed: run `npm install` in the project (its set-up does), "
                   "or point VCM_CESIUM at the npm cesium package's Build/Cesium folder")


class _Handler(SimpleHTTPRequestHandler):
    """Files of the tileset folder, the page at ``/`` and CesiumJS under ``/cesium/``."""

    extensions_map = {**SimpleHTTPRequestHandler.extensions_map, ".glb": "model/gltf-binary",
                      ".json": "application/json", ".js": "text/javascript", ".wasm": "application/wasm"}

    def __init__(self, *args, tiles: Path, cesium: Path, log: list[str], **kwargs) -> None:
        self.tiles, self.cesium, self.log = tiles, cesium, log
        super().__init__(*args, directory=str(tiles), **kwargs)

    def translate_path(self, path: str) -> str:
        clean = path.split("?", 1)[0].split("#", 1)[0]
        if clean.startswith("/cesium/"):
            target = (self.cesium / clean[len("/cesium/"):]).resolve()
            return str(target) if target.is_relative_to(self.cesium.resolve()) else str(self.cesium / "missing")
        return super().translate_path(path)

    def do_GET(self) -> None:  # noqa: N802 - the http.server API
        if self.path == "/favicon.ico":  # none: say so without an error in the console
            self.send_response(204)
            self.end_headers()
            return
        if self.path.split("?", 1)[0] in ("/", "/index.html"):
            page = resources.files("vcm_tiles").joinpath("static/index.html").read_bytes()
            self.send_response(200)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(page)))
            self.end_headers()
            self.wfile.write(page)
            return
        super().do_GET()

    def log_message(self, format: str, *args) -> None:  # noqa: A002 - the http.server API
        self.log.append(self.path)


class TileServer:
    """A running server; ``url`` is its address and ``requests`` the paths asked for."""

    def __init__(self, tiles: Path, host: str = "127.0.0.1", port: int = 0) -> None:
        tiles = Path(tiles).resolve()
        if not (tiles / "tileset.json").exists():
            raise VcmError(f"{tiles}: no tileset.json; build one with `vcm tiles run RECIPE --out {tiles}`")
        self.requests: list[str] = []
        handler = functools.partial(_Handler, tiles=tiles, cesium=find_cesium(), log=self.requests)
        self.httpd = ThreadingHTTPServer((host, port), handler)
        self.url = f"http://{host}:{self.httpd.server_address[1]}"
        self._thread: threading.Thread | None = None

    def start(self) -> TileServer:
        self._thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()

    def __enter__(self) -> TileServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()


#: Software WebGL (SwiftShader), for machines without a GPU.
CHROMIUM_ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox", "--disable-dev-shm-usage"]


@dataclass
class Snapshot:
    """What the page showed: its picture (and the same view without the tiles, when
    asked for), the tiles CesiumJS loaded and showed, the paths the server was asked
    for, and the page's errors."""

    png: bytes
    bare_png: bytes | None
    loaded: list[str]
    shown: list[str]
    requests: list[str]
    errors: list[str] = field(default_factory=list)


def snapshot(tiles: Path, *, width: int = 1200, height: int = 750, chromium: str | None = None,
             with_bare: bool = False, timeout_s: float = 120.0) -> Snapshot:
    """Serve ``tiles``, open the page in headless Chromium (Playwright, driving the
    browser at ``chromium`` or Debian's ``chromium``), wait until every tile of the view
    has loaded, and take its picture."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        raise VcmError("a picture needs Playwright (pip install playwright) and Chromium") from None
    chromium = (chromium or os.environ.get("VCM_CHROMIUM") or shutil.which("chromium")
                or shutil.which("chromium-browser"))
    if chromium is None:
        raise VcmError("a picture needs Chromium (Debian: apt install chromium), or VCM_CHROMIUM naming one")
    errors: list[str] = []
    with TileServer(tiles) as server, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": width, "height": height})
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.goto(f"{server.url}/")
            page.wait_for_function("window.vcmTiles && (window.vcmTiles.ready || window.vcmTiles.error)",
                                   timeout=timeout_s * 1000)
            state = page.evaluate("({error: window.vcmTiles.error, loaded: window.vcmTiles.loaded,"
                                  " shown: Object.keys(window.vcmTiles.shown)})")
            if state["error"]:
                errors.append(state["error"])
            png = page.screenshot()
            bare = None
            if with_bare:  # the same view with the tileset hidden: what differs is what the tiles drew
                page.evaluate("window.vcmTiles.tileset.show = false")
                page.wait_for_timeout(1000)
                bare = page.screenshot()
        finally:
            browser.close()
    return Snapshot(png, bare, state["loaded"], state["shown"], list(server.requests), errors)
