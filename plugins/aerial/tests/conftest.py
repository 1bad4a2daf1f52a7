"""Rendered aerial images with known answers, for the detector's and the step's tests."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pytest
import shapely

from vcm_aerial import synthetic
from vcm_aerial.viewing import Geometry
from vcm_core.geo import GeoFrame
from vcm_core.registry import Registry

UTM, ORIGIN = synthetic.CRS, synthetic.ORIGIN


@dataclass
class Rendered:
    path: Path
    city: synthetic.City
    geometry: Geometry

    def truth(self, frame: GeoFrame) -> list[tuple[shapely.Polygon, float]]:
        """Footprints in the scene frame, with heights."""
        return synthetic.footprints_in(self.city, frame)


def render_to(path: Path, city: synthetic.City, geometry: Geometry, *, tags: dict | None = None,
              crs: str = UTM, seed: int = 0) -> Rendered:
    image = synthetic.render(city, geometry, 0.5, seed=seed)
    synthetic.write_geotiff(path, image, 0.5, crs, ORIGIN, tags)
    return Rendered(path, city, geometry)


def sun_tags(g: Geometry) -> dict:
    return {"MEANSUNAZ": str(g.sun_azimuth_deg), "MEANSUNEL": str(g.sun_elevation_deg),
            "MEANOFFNADIRVIEWANGLE": str(g.off_nadir_deg), "MEANSATAZ": str(g.view_azimuth_deg)}


NADIR = Geometry(150.0, 40.0)
OFF_NADIR = Geometry(150.0, 40.0, off_nadir_deg=15.0, view_azimuth_deg=100.0)


@pytest.fixture(scope="session")
def registry() -> Registry:
    return Registry()


@pytest.fixture(scope="session")
def small_city() -> synthetic.City:
    return synthetic.random_city(200.0, 8, seed=5)


def rise(a: float, b: float) -> float:
    return math.degrees(math.atan2(a, b))
