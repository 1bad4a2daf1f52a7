"""How bright and what colour the sun and the sky are, from the sun's elevation.

A clear-sky model in three named parts:

- **Air mass**: Kasten & Young (1989), the length of the sun's path through the
  atmosphere relative to the zenith's.
- **Direct sunlight**: Meinel & Meinel (1976), ``DNI = 1361 W/m² x 0.7^(AM^0.678)``
  (scaled by the Earth-sun distance), turned into illuminance with a luminous
  efficacy of :data:`DIRECT_EFFICACY_LM_PER_W`; the diffuse sky adds
  :data:`DIFFUSE_SHARE` of it on a horizontal surface. Below the horizon the sky
  dims through twilight as a table of measured orders of magnitude.
- **Colour**: the direct beam's transmittance in three bands (red 610 nm, green
  550 nm, blue 465 nm) through Rayleigh scattering (Bucholtz 1995's fit) and
  aerosols (Ångström's law, turbidity β = 0.1, α = 1.3), relative to the sun at
  the zenith, so a high sun is white and a low one orange-red.

The sky's zenith and horizon colours are a table by elevation (day blue, golden
hour, civil and nautical twilight, night).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vcm_core.colour import hex_to_linear

SOLAR_CONSTANT_W_M2 = 1361.0
DIRECT_EFFICACY_LM_PER_W = 93.0
DIFFUSE_SHARE = 0.12
DIFFUSE_EFFICACY_LM_PER_W = 120.0
#: Ångström turbidity and exponent of a clear, rural-to-urban sky.
ANGSTROM_BETA = 0.1
ANGSTROM_ALPHA = 1.3
BAND_WAVELENGTHS_UM = (0.610, 0.550, 0.465)
#: Horizontal illuminance (lux) of the sky with the sun below the horizon, by solar
#: elevation: civil twilight ends at -6°, nautical at -12°, astronomical at -18°.
TWILIGHT_LUX = ((0.0, 700.0), (-2.0, 150.0), (-6.0, 3.0), (-12.0, 0.008), (-18.0, 0.0007))
#: A picture's exposure is set for this much light or more (lux); dimmer scenes look
#: darker, as they would to a camera on automatic exposure with a limit.
EXPOSURE_FLOOR_LUX = 6_000.0
#: A viewer's sun: the glTF light's intensity for a sun of full strength (as glTF files
#: carry suns for viewers that show them at their own exposure).
VIEWER_SUN_INTENSITY = 3.0
#: The least sky light a render keeps at night (the city is still seen, by moon and
#: street light), as a share of a day's.
NIGHT_SKY_STRENGTH = 0.25

#: The sky's (zenith, horizon) colours, sRGB, by solar elevation (degrees).
SKY_COLOURS = (
    (-18.0, "#03060d", "#0b1224"),
    (-10.0, "#0a1430", "#2a3050"),
    (-5.0, "#1f3060", "#8a5a5a"),
    (0.0, "#3d5a8c", "#e8946a"),
    (5.0, "#4f78b0", "#f2c690"),
    (15.0, "#4a7fc1", "#d9e2ea"),
    (90.0, "#3f74bd", "#cfe0ee"),
)


def air_mass(zenith_deg: float) -> float:
    """Kasten & Young's relative optical air mass; infinite with the sun down."""
    if zenith_deg >= 90.0:
        return math.inf
    return 1.0 / (math.cos(math.radians(zenith_deg)) + 0.50572 * (96.07995 - zenith_deg) ** -1.6364)


def _optical_depth(wavelength_um: float) -> float:
    rayleigh = 0.008569 * wavelength_um ** -4 * (1 + 0.0113 * wavelength_um ** -2 + 0.00013 * wavelength_um ** -4)
    return rayleigh + ANGSTROM_BETA * wavelength_um ** -ANGSTROM_ALPHA


@dataclass(frozen=True)
class Daylight:
    """The light of one moment: lux on a surface facing the sun, lux from the sky on a
    horizontal one, the sun's colour and the sky's (linear RGB)."""

    sun_lux: float
    sky_lux: float
    sun_color: tuple[float, float, float]
    sky_zenith: tuple[float, float, float]
    sky_horizon: tuple[float, float, float]

    @property
    def sun_strength(self) -> float:
        """The sun's share of a render's light, exposed as :data:`EXPOSURE_FLOOR_LUX` says."""
        return min(self.sun_lux / max(self.sun_lux + self.sky_lux, EXPOSURE_FLOOR_LUX), 1.0)

    @property
    def sky_light(self) -> tuple[float, float, float]:
        """The sky light's hue: the zenith's colour at full brightness, half mixed with
        white, as skylight is paler than the sky's blue."""
        zenith = np.asarray(self.sky_zenith, dtype=np.float64)
        hue = 0.5 + 0.5 * zenith / max(float(zenith.max()), 1e-6)
        return (float(hue[0]), float(hue[1]), float(hue[2]))

    @property
    def viewer_sun(self) -> float:
        """The glTF sun's intensity: :data:`VIEWER_SUN_INTENSITY` times its strength."""
        return VIEWER_SUN_INTENSITY * self.sun_strength

    @property
    def viewer_sky(self) -> float:
        """The glTF sky light's intensity with the sun down: as bright as its share of a
        day's exposure."""
        return VIEWER_SUN_INTENSITY * min(self.sky_lux / EXPOSURE_FLOOR_LUX, 1.0)

    @property
    def sky_strength(self) -> float:
        """The sky's strength in a render, 1 on a bright day, never below
        :data:`NIGHT_SKY_STRENGTH`."""
        day = min((self.sun_lux * 0.5 + self.sky_lux) / EXPOSURE_FLOOR_LUX, 1.0)
        return max(day, NIGHT_SKY_STRENGTH)


def daylight(elevation_deg: float, distance_au: float = 1.0) -> Daylight:
    """The clear-sky light for the sun at ``elevation_deg`` (apparent)."""
    zenith, horizon = sky_colours(elevation_deg)
    if elevation_deg <= 0.0:
        return Daylight(0.0, twilight_lux(elevation_deg), (0.0, 0.0, 0.0), zenith, horizon)
    am = air_mass(90.0 - elevation_deg)
    dni = SOLAR_CONSTANT_W_M2 / distance_au ** 2 * 0.7 ** (am ** 0.678)
    sun_lux = dni * DIRECT_EFFICACY_LM_PER_W
    sky_lux = max(DIFFUSE_SHARE * dni * DIFFUSE_EFFICACY_LM_PER_W * math.sin(math.radians(elevation_deg)) ** 0.5,
                  twilight_lux(0.0))
    return Daylight(sun_lux, sky_lux, sun_colour(am), zenith, horizon)


def twilight_lux(elevation_deg: float) -> float:
    """The sky's horizontal illuminance below the horizon, log-interpolated in :data:`TWILIGHT_LUX`."""
    elevations = [e for e, _ in reversed(TWILIGHT_LUX)]
    logs = [math.log10(lux) for _, lux in reversed(TWILIGHT_LUX)]
    return float(10 ** np.interp(min(elevation_deg, 0.0), elevations, logs))


def sun_colour(am: float) -> tuple[float, float, float]:
    """The direct beam's colour after ``am`` air masses, white at the zenith (brightest band 1)."""
    relative = np.array([math.exp(-_optical_depth(w) * (am - 1.0)) for w in BAND_WAVELENGTHS_UM])
    relative /= relative.max()
    return (float(relative[0]), float(relative[1]), float(relative[2]))


def sky_colours(elevation_deg: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """The sky's zenith and horizon colours (linear RGB), interpolated in :data:`SKY_COLOURS`."""
    e = min(max(elevation_deg, SKY_COLOURS[0][0]), SKY_COLOURS[-1][0])
    for (e0, z0, h0), (e1, z1, h1) in zip(SKY_COLOURS, SKY_COLOURS[1:]):
        if e <= e1:
            t = (e - e0) / (e1 - e0)
            zenith = (1 - t) * np.array(hex_to_linear(z0)) + t * np.array(hex_to_linear(z1))
            horizon = (1 - t) * np.array(hex_to_linear(h0)) + t * np.array(hex_to_linear(h1))
            return (tuple(float(c) for c in zenith), tuple(float(c) for c in horizon))  # type: ignore[return-value]
    raise AssertionError("unreachable: the table spans every elevation")
