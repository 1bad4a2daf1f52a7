"""The detector on rendered cities with known answers: footprints, heights, fallbacks."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import shapely

from vcm_aerial import detect, heights, scoring, shadows, synthetic
from vcm_aerial.find import find_buildings
from vcm_aerial.geometry_setup import resolve
from vcm_aerial.image import image_centre, read_aerial
from vcm_aerial.viewing import Geometry
from vcm_core.geo import GeoFrame

from .conftest import NADIR, OFF_NADIR, render_to


def run(rendered, geometry: Geometry | None = None, gis=None):
    frame = GeoFrame(image_centre(rendered.path))
    image = read_aerial(rendered.path, frame)
    result = find_buildings(image, geometry or rendered.geometry, shadows.shadow_mask(image), gis=gis)
    return frame, result.detection, [shapely.Polygon(f) for f in result.footprints], result.heights


def evaluate(rendered, **kw):
    frame, found, footprints, measured = run(rendered, **kw)
    truth = rendered.truth(frame)
    scores = scoring.score(footprints, [t[0] for t in truth])
    errors = [abs(measured[d].height_m - truth[t][1]) / truth[t][1] for d, t, _ in scores.pairs
              if measured[d].source == "shadow"]
    return scores, errors, measured, found


@pytest.fixture(scope="module")
def city() -> synthetic.City:
    return synthetic.random_city(400.0, 30, seed=3)


@pytest.mark.parametrize("geometry", [NADIR, OFF_NADIR], ids=["nadir", "off-nadir-15"])
def test_footprints_and_heights_of_a_known_city(tmp_path: Path, city, geometry):
    scores, errors, measured, _ = evaluate(render_to(tmp_path / "city.tif", city, geometry))
    assert scores.f1 >= 0.8, scores
    assert scores.median_iou >= 0.75, scores
    # Heights where the shadow falls on flat ground: within 5% (median), and most from shadows.
    assert len(errors) >= 0.8 * scores.matched
    assert np.median(errors) < 0.05, sorted(errors)


def test_an_l_shaped_roof_is_one_building(tmp_path: Path):
    ell = synthetic.Building([(40.0, 40.0, 70.0, 55.0), (40.0, 55.0, 52.0, 75.0)], 12.0, 0.8)
    box = synthetic.Building([(100.0, 30.0, 120.0, 45.0)], 8.0, 0.7)
    rendered = render_to(tmp_path / "ell.tif", synthetic.City([ell, box], 160.0), NADIR)
    scores, _, _, found = evaluate(rendered)
    assert scores.matched == 2 and scores.detections == 2, scores
    iou_of_ell = [iou for d, t, iou in scores.pairs if t == 0][0]
    assert iou_of_ell >= 0.8
    assert len(found.roofs[[d for d, t, _ in scores.pairs if t == 0][0]].parts) >= 2


def test_a_shadow_on_another_building_falls_back(tmp_path: Path):
    # A 24 m tower south of a 10 m hall: the tower's shadow (a 40 degree sun from the
    # south) crosses 7 m of ground and ends on the hall's roof, 17 m further north.
    tower = synthetic.Building([(60.0, 40.0, 75.0, 55.0)], 24.0, 0.8)
    shed = synthetic.Building([(50.0, 62.0, 85.0, 100.0)], 10.0, 0.7)
    lone = synthetic.Building([(120.0, 20.0, 135.0, 32.0)], 10.0, 0.75)
    city = synthetic.City([tower, shed, lone], 160.0)
    rendered = render_to(tmp_path / "tower.tif", city, Geometry(180.0, 40.0))
    frame = GeoFrame(image_centre(rendered.path))
    truth = rendered.truth(frame)
    gis = [heights.GisFootprint(f"g{i}", t[0], t[1]) for i, t in enumerate(truth)]
    _, found, footprints, measured = run(rendered, gis=gis)
    scores = scoring.score(footprints, [t[0] for t in truth])
    by_label = {t: measured[d] for d, t, _ in scores.pairs}
    assert set(by_label) == {0, 1, 2}, scores
    assert by_label[0].source == "gis:g0", by_label[0]  # the tower: its shadow is on the shed
    assert "another building" in by_label[0].note
    assert by_label[2].source == "shadow" and by_label[2].height_m == pytest.approx(10.0, rel=0.05)


def test_the_shadow_direction_from_the_image(tmp_path: Path, city):
    rendered = render_to(tmp_path / "city.tif", city, NADIR)
    unknown = dataclasses.replace(NADIR, sun_azimuth_deg=math.nan, sun_elevation_deg=None)
    _, found, _, measured = run(rendered, geometry=unknown)
    turn = (found.geometry.sun_azimuth_deg - NADIR.sun_azimuth_deg + 180.0) % 360.0 - 180.0
    assert abs(turn) <= 25.0, found.geometry
    assert measured and all(h.source == "default" for h in measured)  # no elevation, no height


def test_no_shadows_no_sun(tmp_path: Path):
    # A featureless image cannot tell which way shadows fall.
    flat = np.full((300, 300), 0.5, dtype=np.float32) + np.random.default_rng(0).normal(0, 0.02, (300, 300))
    path = tmp_path / "flat.tif"
    synthetic.write_geotiff(path, np.clip(flat, 0, 1), 0.5)
    frame = GeoFrame(image_centre(path))
    image = read_aerial(path, frame)
    resolved = resolve(image, frame, None, None, None, True)
    from vcm_core.errors import InputError

    with pytest.raises(InputError, match=r"flat.tif: the sun is unknown"):
        detect.detect(image, resolved.geometry, shadows.shadow_mask(image))


def test_raw_images_use_formula_1(tmp_path: Path):
    """A raw (not orthorectified) image foreshortens the ground along the view's azimuth:
    roofs are parallelograms, and hypotheses grown on formula 1's directions find them."""
    import cv2

    g = Geometry(180.0, 40.0, off_nadir_deg=45.0, view_azimuth_deg=45.0)
    boxes = [synthetic.Building([(30.0 + 50 * i, 30.0 + 50 * j, 52.0 + 50 * i, 46.0 + 50 * j)], 5.0, 0.8)
             for i in range(3) for j in range(3)]
    city = synthetic.City(boxes, 190.0)
    image = synthetic.render(city, Geometry(180.0, 40.0), 0.5, seed=2)
    # Foreshorten by cos 45 along azimuth 45 (image axes: col east, row south), about the centre.
    c = math.cos(math.radians(45.0))
    u = np.array([math.sin(math.radians(45.0)), -math.cos(math.radians(45.0))])
    affine = np.eye(2) - (1.0 - c) * np.outer(u, u)
    centre = np.array(image.shape[::-1], dtype=np.float64) / 2.0
    matrix = np.column_stack([affine, centre - affine @ centre]).astype(np.float32)
    raw = cv2.warpAffine(image, matrix, image.shape[::-1], flags=cv2.INTER_LINEAR, borderValue=0.45 * 0.73)
    path = tmp_path / "raw.tif"
    # On a UTM zone's central meridian the image's grid is the scene's, pixel for pixel, so
    # the truth can stay in the source's pixels.
    synthetic.write_geotiff(path, raw, 0.5, "EPSG:32633", (500_000.0, 6_000_000.0))
    frame = GeoFrame(image_centre(path))
    img = read_aerial(path, frame)
    mask = shadows.shadow_mask(img)
    truth = []
    for b in boxes:
        xy = np.asarray(b.footprint().exterior.coords)
        px = np.column_stack([xy[:, 0] / 0.5 - 0.5, image.shape[0] - xy[:, 1] / 0.5 - 0.5])
        truth.append(shapely.Polygon((px - centre) @ affine.T + centre))
    found = {}
    for name, ortho in (("raw", False), ("orthorectified", True)):
        detection = detect.detect(img, dataclasses.replace(g, orthorectified=ortho), mask)
        found[name] = scoring.score([r.outline for r in detection.roofs], truth, iou_at=0.5)
    # The 71.6 degree corners are met; rectangles fit them less well.
    assert found["raw"].matched >= 6 and found["raw"].median_iou >= 0.9, found["raw"]
    assert found["raw"].median_iou > found["orthorectified"].median_iou + 0.05, found
