"""The tileset in CesiumJS, in real headless Chromium (Debian's ``chromium``, driven by
Playwright through its ``executable_path``), served by ``vcm tiles serve``'s server."""

from __future__ import annotations

import io
import os
import shutil

import numpy as np
import pytest

from vcm_core.testing.gltf import require_node_package
from vcm_tiles.serve import TileServer, snapshot

playwright = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install playwright)")

CHROMIUM = os.environ.get("VCM_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = [pytest.mark.slow, pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed "
                                                                          "(apt install chromium)")]


def test_cesium_streams_and_shows_the_tiles(region, tmp_path):
    from PIL import Image

    require_node_package("cesium", "CesiumJS")
    shot = snapshot(region.out, width=1000, height=650, chromium=CHROMIUM, with_bare=True)
    assert not shot.errors, shot.errors
    asked = [r.split("?")[0] for r in shot.requests]
    assert "/tileset.json" in asked
    glbs = {r for r in asked if r.endswith(".glb")}
    assert len(glbs) >= 2 and all(r.startswith("/content/") for r in glbs)
    assert len(shot.shown) >= 2 and len(shot.loaded) >= len(shot.shown)
    (tmp_path / "cesium.png").write_bytes(shot.png)

    def pixels(png: bytes) -> np.ndarray:
        return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)

    drawn = np.abs(pixels(shot.png) - pixels(shot.bare_png)).sum(axis=2) > 30
    assert drawn.mean() > 0.005  # the buildings cover part of the view


def test_serving_a_folder_without_a_tileset_says_what_to_do(tmp_path):
    from vcm_core.errors import VcmError

    with pytest.raises(VcmError, match="no tileset.json; build one with `vcm tiles run"):
        TileServer(tmp_path)


def test_without_cesium_the_server_says_how_to_install_it(region, monkeypatch, tmp_path):
    from vcm_core.errors import VcmError
    from vcm_tiles import serve

    monkeypatch.setenv("VCM_CESIUM", str(tmp_path))
    with pytest.raises(VcmError, match="no Cesium.js there"):
        serve.TileServer(region.out)
