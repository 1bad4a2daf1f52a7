"""Where the sun stands: NREL's Solar Position Algorithm, vectorised with numpy.

Reda & Andreas, "Solar position algorithm for solar radiation applications", Solar
Energy 76 (2004), NREL/TP-560-34302: the sun's topocentric azimuth and elevation,
uncertain by ±0.0003° from the year -2000 to 6000. Each function below is one
block of the paper's section 3, with its equation numbers, so that it can be read
against it. :func:`solar_position` evaluates every timestamp in full;
:func:`_geocentric_interpolated` (the speed helper) computes the slow, time-only part on
an hourly grid and interpolates it, which changes results by under 1e-5° (7e-6° measured).

Times are UTC seconds since 1970 (``datetime.timestamp()``); angles are degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import date, datetime, timedelta, timezone, tzinfo

import numpy as np

from vcm_environment import spa_terms

#: Standard atmosphere at sea level, the paper's defaults for refraction.
STANDARD_PRESSURE_HPA = 1013.25
STANDARD_TEMPERATURE_C = 12.0
#: Refraction at the horizon and the sun's angular radius (degrees), as the paper takes them.
HORIZON_REFRACTION_DEG = 0.5667
SUN_RADIUS_DEG = 0.26667
#: The geometric altitude of the sun's centre at sunrise and sunset: its upper limb on
#: the horizon, seen through the standard refraction.
SUNRISE_ALTITUDE_DEG = -0.8333
#: Grid of the interpolated time-only terms, and the count from which it pays.
INTERPOLATION_STEP_DAYS = 1.0 / 24.0
INTERPOLATE_FROM = 20_000
CHUNK = 16_384

_UNIX_EPOCH_JD = 2440587.5
_J2000 = 2451545.0
_EARTH_RADIUS_M = 6378140.0
_EARTH_FLATTENING = 0.99664719  # polar over equatorial radius


@dataclass(frozen=True)
class SunPosition:
    """The sun seen from a place: arrays, one entry per timestamp."""

    azimuth_deg: np.ndarray  # clockwise from north
    elevation_deg: np.ndarray  # apparent, refraction included
    zenith_deg: np.ndarray
    distance_au: np.ndarray


def delta_t_seconds(year: float) -> float:
    """Terrestrial minus universal time, from Espenak & Meeus's polynomials (NASA, 2006)."""
    y = year
    if 2005 <= y < 2050:
        t = y - 2000
        return 62.92 + 0.32217 * t + 0.005589 * t * t
    if 1986 <= y < 2005:
        t = y - 2000
        return 63.86 + 0.3345 * t - 0.060374 * t ** 2 + 0.0017275 * t ** 3 + 0.000651814 * t ** 4 \
            + 0.00002373599 * t ** 5
    if 1961 <= y < 1986:
        t = y - 1975
        return 45.45 + 1.067 * t - t * t / 260 - t ** 3 / 718
    if 2050 <= y < 2150:
        return -20 + 32 * ((y - 1820) / 100) ** 2 - 0.5628 * (2150 - y)
    return -20 + 32 * ((y - 1820) / 100) ** 2  # the long-term parabola elsewhere


def _series(table: tuple[tuple[tuple[float, ...], ...], ...], jme: np.ndarray) -> np.ndarray:
    """Equations 9-11: sum_i jme^i * sum_j A_j cos(B_j + C_j jme), over 1e8."""
    total = np.zeros_like(jme)
    for power, terms in enumerate(table):
        a, b, c = (np.array(col)[:, None] for col in zip(*terms))
        total += np.sum(a * np.cos(b + c * jme[None, :]), axis=0) * jme ** power
    return total / 1e8


def _nutation(jce: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Equations 15-23: nutation in longitude and in obliquity (degrees)."""
    x = np.array([
        297.85036 + 445267.111480 * jce - 0.0019142 * jce ** 2 + jce ** 3 / 189474,  # moon's elongation
        357.52772 + 35999.050340 * jce - 0.0001603 * jce ** 2 - jce ** 3 / 300000,  # sun's anomaly
        134.96298 + 477198.867398 * jce + 0.0086972 * jce ** 2 + jce ** 3 / 56250,  # moon's anomaly
        93.27191 + 483202.017538 * jce - 0.0036825 * jce ** 2 + jce ** 3 / 327270,  # moon's latitude
        125.04452 - 1934.136261 * jce + 0.0020708 * jce ** 2 + jce ** 3 / 450000,  # ascending node
    ])
    y = np.array(spa_terms.NUTATION_Y, dtype=np.float64)
    abcd = np.array(spa_terms.NUTATION_ABCD, dtype=np.float64)
    argument = np.radians(y @ x)  # (63, n)
    d_psi = np.sum((abcd[:, 0:1] + abcd[:, 1:2] * jce) * np.sin(argument), axis=0) / 36e6
    d_eps = np.sum((abcd[:, 2:3] + abcd[:, 3:4] * jce) * np.cos(argument), axis=0) / 36e6
    return d_psi, d_eps


def _obliquity(jme: np.ndarray, d_eps: np.ndarray) -> np.ndarray:
    """Equations 24-25: the true obliquity of the ecliptic (degrees)."""
    u = jme / 10.0
    coefficients = (84381.448, -4680.93, -1.55, 1999.25, -51.38, -249.67, -39.05, 7.12, 27.87, 5.79, 2.45)
    eps0 = sum(c * u ** k for k, c in enumerate(coefficients))
    return eps0 / 3600.0 + d_eps


def _geocentric(jde: np.ndarray) -> dict[str, np.ndarray]:
    """Equations 9-34 that depend on time alone: the sun's right ascension and
    declination, the nutation term of sidereal time, and the Earth-sun distance.

    Taken :data:`CHUNK` timestamps at a time: a term table times a million timestamps
    would be a 500 MB temporary."""
    if len(jde) > CHUNK:
        parts = [_geocentric_chunk(jde[i:i + CHUNK]) for i in range(0, len(jde), CHUNK)]
        return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    return _geocentric_chunk(jde)


def _geocentric_chunk(jde: np.ndarray) -> dict[str, np.ndarray]:
    jce = (jde - _J2000) / 36525.0
    jme = jce / 10.0
    helio_lon = np.degrees(_series(spa_terms.L_SERIES, jme)) % 360.0
    helio_lat = np.degrees(_series(spa_terms.B_SERIES, jme))
    radius = _series(spa_terms.R_SERIES, jme)
    theta = (helio_lon + 180.0) % 360.0  # geocentric longitude
    beta = -helio_lat
    d_psi, d_eps = _nutation(jce)
    eps = np.radians(_obliquity(jme, d_eps))
    aberration = -20.4898 / (3600.0 * radius)
    lam = np.radians(theta + d_psi + aberration)  # apparent longitude
    beta_r = np.radians(beta)
    alpha = np.degrees(np.arctan2(np.sin(lam) * np.cos(eps) - np.tan(beta_r) * np.sin(eps), np.cos(lam))) % 360.0
    delta = np.degrees(np.arcsin(np.sin(beta_r) * np.cos(eps) + np.cos(beta_r) * np.sin(eps) * np.sin(lam)))
    return {"alpha": alpha, "delta": delta, "nutation_sidereal": d_psi * np.cos(eps), "radius": radius}


def _geocentric_interpolated(jde: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`_geocentric` on an hourly grid over the timestamps, linearly interpolated.

    The time-only terms change smoothly (the fastest, the sun's right ascension, by
    about 1° a day), so the interpolation error stays below 1e-5°; the hour angle,
    which turns 361° a day, is computed exactly for every timestamp.
    """
    start = math.floor(float(jde.min()) / INTERPOLATION_STEP_DAYS) * INTERPOLATION_STEP_DAYS
    count = int(math.ceil((float(jde.max()) - start) / INTERPOLATION_STEP_DAYS)) + 2
    grid = start + np.arange(count) * INTERPOLATION_STEP_DAYS
    at_grid = _geocentric(grid)
    at_grid["alpha"] = np.degrees(np.unwrap(np.radians(at_grid["alpha"])))
    out = {key: np.interp(jde, grid, values) for key, values in at_grid.items()}
    out["alpha"] %= 360.0
    return out


def solar_position(unixtime: np.ndarray | float, lat: float, lon: float, elevation_m: float = 0.0, *,
                   pressure_hpa: float = STANDARD_PRESSURE_HPA, temperature_c: float = STANDARD_TEMPERATURE_C,
                   delta_t: float | None = None, interpolate: bool | None = None) -> SunPosition:
    """The sun's apparent position at UTC ``unixtime`` (seconds) seen from a place.

    ``delta_t`` (TT - UT, seconds) defaults to :func:`delta_t_seconds` for the first
    timestamp's year. ``interpolate`` picks the hourly-grid speed helper; by default
    it is used from :data:`INTERPOLATE_FROM` timestamps.
    """
    t = np.atleast_1d(np.asarray(unixtime, dtype=np.float64))
    if delta_t is None:
        delta_t = delta_t_seconds(datetime.fromtimestamp(float(t[0]), timezone.utc).year)
    jd = t / 86400.0 + _UNIX_EPOCH_JD
    jde = jd + delta_t / 86400.0
    if interpolate is None:
        interpolate = len(t) >= INTERPOLATE_FROM
    geo = _geocentric_interpolated(jde) if interpolate else _geocentric(jde)

    # Equations 12-14 and 28-29: apparent sidereal time at Greenwich.
    jc = (jd - _J2000) / 36525.0
    nu0 = (280.46061837 + 360.98564736629 * (jd - _J2000) + 0.000387933 * jc ** 2 - jc ** 3 / 38710000.0) % 360.0
    nu = nu0 + geo["nutation_sidereal"]
    hour_angle = np.radians((nu + lon - geo["alpha"]) % 360.0)  # equation 30
    delta = np.radians(geo["delta"])

    # Equations 31-37: parallax, for an observer on the ellipsoid rather than at its centre.
    xi = np.radians(8.794 / (3600.0 * geo["radius"]))
    phi = math.radians(lat)
    u = math.atan(_EARTH_FLATTENING * math.tan(phi))
    x = math.cos(u) + elevation_m / _EARTH_RADIUS_M * math.cos(phi)
    y = _EARTH_FLATTENING * math.sin(u) + elevation_m / _EARTH_RADIUS_M * math.sin(phi)
    denominator = np.cos(delta) - x * np.sin(xi) * np.cos(hour_angle)
    d_alpha = np.arctan2(-x * np.sin(xi) * np.sin(hour_angle), denominator)
    delta_topo = np.arctan2((np.sin(delta) - y * np.sin(xi)) * np.cos(d_alpha), denominator)
    h_topo = hour_angle - d_alpha

    # Equations 38-44: elevation (with refraction) and azimuth.
    e0 = np.degrees(np.arcsin(math.sin(phi) * np.sin(delta_topo) + math.cos(phi) * np.cos(delta_topo)
                              * np.cos(h_topo)))
    elevation = e0 + refraction_deg(e0, pressure_hpa, temperature_c)
    gamma = np.degrees(np.arctan2(np.sin(h_topo), np.cos(h_topo) * math.sin(phi) - np.tan(delta_topo)
                                  * math.cos(phi)))
    azimuth = (gamma + 180.0) % 360.0
    return SunPosition(azimuth_deg=azimuth, elevation_deg=elevation, zenith_deg=90.0 - elevation,
                       distance_au=geo["radius"])


def refraction_deg(true_elevation_deg: np.ndarray, pressure_hpa: float = STANDARD_PRESSURE_HPA,
                   temperature_c: float = STANDARD_TEMPERATURE_C) -> np.ndarray:
    """Equation 42 (Bennett's formula): how much the atmosphere lifts the sun; none
    once the whole disc is below the refracted horizon."""
    e0 = np.asarray(true_elevation_deg, dtype=np.float64)
    lift = (pressure_hpa / 1010.0) * (283.0 / (273.0 + temperature_c)) * 1.02 / (
        60.0 * np.tan(np.radians(e0 + 10.3 / (e0 + 5.11))))
    return np.where(e0 >= -(SUN_RADIUS_DEG + HORIZON_REFRACTION_DEG), lift, 0.0)


@dataclass(frozen=True)
class SolarDay:
    """Sunrise, solar noon and sunset of one local day; ``None`` where the sun does
    not cross the horizon (``polar`` says "day" or "night" then)."""

    sunrise: datetime | None
    noon: datetime
    sunset: datetime | None
    polar: str | None


def solar_day(day: date, zone: tzinfo, lat: float, lon: float, elevation_m: float = 0.0) -> SolarDay:
    """Sunrise and sunset on ``day`` in ``zone``, to about a second.

    The sun's geometric altitude is sampled every minute of the local day and each
    crossing of :data:`SUNRISE_ALTITUDE_DEG` interpolated between its two minutes.
    """
    start = datetime(day.year, day.month, day.day, tzinfo=zone)
    end = start + timedelta(days=1)
    minutes = np.arange(start.timestamp(), end.timestamp() + 1.0, 60.0)
    pos = solar_position(minutes, lat, lon, elevation_m, pressure_hpa=0.0, interpolate=False)
    altitude = pos.elevation_deg - SUNRISE_ALTITUDE_DEG  # pressure 0: no refraction, geometric
    noon = start + timedelta(seconds=float(minutes[int(np.argmax(altitude))] - minutes[0]))
    above = altitude > 0
    rising = np.flatnonzero(~above[:-1] & above[1:])
    setting = np.flatnonzero(above[:-1] & ~above[1:])

    def crossing(i: int) -> datetime:
        a0, a1 = altitude[i], altitude[i + 1]
        seconds = minutes[i] + 60.0 * a0 / (a0 - a1)
        return datetime.fromtimestamp(float(seconds), zone)

    sunrise = crossing(int(rising[0])) if len(rising) else None
    sunset = crossing(int(setting[-1])) if len(setting) else None
    polar = None
    if sunrise is None and sunset is None:
        polar = "day" if above.all() else "night"
    return SolarDay(sunrise=sunrise, noon=noon, sunset=sunset, polar=polar)
