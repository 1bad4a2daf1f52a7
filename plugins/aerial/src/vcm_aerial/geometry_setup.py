"""The sun and the sensor for an image: from the recipe, the acquisition time, the image's
metadata or, for the shadow's direction alone, the image itself."""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import numpy as np

from vcm_aerial.image import AerialImage
from vcm_aerial.viewing import Geometry
from vcm_core.errors import InputError
from vcm_core.geo import GeoFrame

#: Image metadata tags that carry the viewing angles (DigitalGlobe/Maxar IMD names and
#: common GDAL ones), and the acquisition time.
OFF_NADIR_TAGS = ("MEANOFFNADIRVIEWANGLE", "OFF_NADIR", "OFFNADIR", "VIEW_ANGLE")
VIEW_AZIMUTH_TAGS = ("MEANSATAZ", "SAT_AZIMUTH", "SATELLITE_AZIMUTH")
SUN_AZIMUTH_TAGS = ("MEANSUNAZ", "SUN_AZIMUTH")
SUN_ELEVATION_TAGS = ("MEANSUNEL", "SUN_ELEVATION")
TIME_TAGS = ("ACQUISITION_DATETIME", "FIRSTLINETIME", "TIFFTAG_DATETIME")


@dataclass
class Resolved:
    geometry: Geometry
    sun_from: str  # "recipe", "acquired", "image metadata", "estimated from the image"
    view_from: str


def parse_time(text: str, where: str) -> datetime:
    """An ISO 8601 time with its UTC offset (``Z`` allowed); TIFF's ``YYYY:MM:DD HH:MM:SS`` is UTC."""
    value = text.strip()
    if len(value) >= 19 and value[4] == ":" and value[7] == ":":  # the TIFF tag's form
        value = value[:4] + "-" + value[5:7] + "-" + value[8:10] + "T" + value[11:19] + "+00:00"
    try:
        moment = datetime.fromisoformat(value.replace("Z", "+00:00"))
    except ValueError:
        raise InputError(f"{where}: {text!r} is not an ISO 8601 time (e.g. 2009-12-22T16:20:00Z)") from None
    if moment.tzinfo is None:
        raise InputError(f"{where}: {text!r} has no UTC offset; write it as 2009-12-22T16:20:00Z or "
                         "with +hh:mm, since the sun depends on the true time")
    return moment


def _tag(tags: dict[str, str], names: tuple[str, ...]) -> str | None:
    upper = {k.upper(): v for k, v in tags.items()}
    for name in names:
        if name in upper and str(upper[name]).strip():
            return str(upper[name]).strip().strip('"').rstrip(";")
    return None


def _tag_float(tags: dict[str, str], names: tuple[str, ...], path: Path) -> float | None:
    value = _tag(tags, names)
    if value is None:
        return None
    try:
        return float(value)
    except ValueError:
        raise InputError(f"{path}: metadata {names[0]}={value!r} is not a number") from None


#: What the report says of a sun whose direction the image gave.
ESTIMATED = "estimated from the image (direction only: heights from shadows need the elevation)"


def resolve(image: AerialImage, frame: GeoFrame, sun: dict | None, acquired: str | None,
            view: dict | None, orthorectified: bool) -> Resolved:
    """The geometry, and where each part came from (for the run report). With no sun
    known, its azimuth is NaN: :func:`vcm_aerial.detect.detect` estimates it."""
    path, tags = image.path, image.tags
    if view:
        off_nadir, view_az, view_from = view["off_nadir_deg"], view["azimuth_deg"], "recipe"
    else:
        off_nadir = _tag_float(tags, OFF_NADIR_TAGS, path)
        view_az = _tag_float(tags, VIEW_AZIMUTH_TAGS, path)
        view_from = "image metadata"
        if off_nadir is None:
            off_nadir, view_az, view_from = 0.0, 0.0, "assumed nadir (no view in the recipe or metadata)"
        elif view_az is None:
            raise InputError(f"{path}: the metadata give the off-nadir angle but not the sensor's azimuth; "
                             "give view: {off_nadir_deg, azimuth_deg} in the recipe")

    if sun:
        azimuth, elevation, sun_from = sun["azimuth_deg"], sun.get("elevation_deg"), "recipe"
    elif acquired:
        azimuth, elevation = _sun_at(parse_time(acquired, "acquired"), image, frame)
        sun_from = "acquired " + acquired
    else:
        azimuth = _tag_float(tags, SUN_AZIMUTH_TAGS, path)
        elevation = _tag_float(tags, SUN_ELEVATION_TAGS, path)
        sun_from = "image metadata"
        tagged_time = _tag(tags, TIME_TAGS)
        if azimuth is None and tagged_time is not None:
            azimuth, elevation = _sun_at(parse_time(tagged_time, f"{path}: metadata acquisition time"), image, frame)
            sun_from = "acquired " + tagged_time
        if azimuth is None:  # the detector finds the direction from the image's own shadows
            azimuth, elevation = math.nan, None
            sun_from = ESTIMATED
    if elevation is not None and elevation <= 0:
        raise InputError(f"{path}: the sun is below the horizon ({elevation:.1f} deg) for this image; "
                         "no shadows can be measured: check acquired (and its UTC offset) or sun")
    geometry = Geometry(float(azimuth), None if elevation is None else float(elevation), float(off_nadir),
                        float(view_az or 0.0), orthorectified)
    return Resolved(geometry, sun_from, view_from)


def _sun_at(moment: datetime, image: AerialImage, frame: GeoFrame) -> tuple[float, float]:
    """The sun's azimuth and elevation at ``moment`` seen from the image's centre."""
    from vcm_environment.solar import solar_position

    rows, cols = image.shape
    east, north = image.to_local(np.array([(cols - 1) / 2.0]), np.array([(rows - 1) / 2.0]))
    lon, lat = frame.local_to_lonlat(east, north)
    position = solar_position(moment.timestamp(), float(lat[0]), float(lon[0]), frame.origin.height or 0.0)
    return float(position.azimuth_deg[0]), float(position.elevation_deg[0])
