"""Fixtures for vcm-gis tests."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture
def write_geojson(tmp_path):
    """Write a FeatureCollection (with an optional legacy crs member) and return its path."""

    def write(features, name="b.geojson", crs=None) -> Path:
        doc = {"type": "FeatureCollection", "features": features}
        if crs:
            doc["crs"] = {"type": "name", "properties": {"name": crs}}
        path = tmp_path / name
        path.write_text(json.dumps(doc))
        return path

    return write
