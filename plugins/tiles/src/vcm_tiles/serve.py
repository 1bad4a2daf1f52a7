"""``vcm tiles serve OUT``: a tiled run's tileset in CesiumJS, served by this process.

The page and CesiumJS (the npm ``cesium`` package's built files, found in the
``node_modules`` the project's set-up installs, or at ``$VCM_CESIUM``) come from the
same server as the tiles, so nothing is fetched from elsewhere: the globe has no
imagery layer and no terrain, only the tiles.
"""

from __future__ import annotations

import functools
import os
import threading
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
