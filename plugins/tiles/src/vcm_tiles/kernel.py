"""The tiler's named constants, in one place."""

#: WGS 84 ellipsoid: semi-major axis (m) and flattening.
WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563

#: Metres per degree of latitude (a mean; margins only need it roughly).
METRES_PER_DEGREE = 111_320.0

#: A parent tile holds at most ``max_buildings // PARENT_SHARE`` buildings, the most
#: prominent of its children's; each child offers that many of its own.
PARENT_SHARE = 4

#: Padding of a tile's bounding region beyond its content: heights (m) and degrees.
REGION_PAD_M = 1.0
REGION_PAD_DEG = 1e-7

#: The root's geometric error when the whole region fits one tile (nothing is left
#: out at any distance): small, so that CesiumJS refines to it at once.
SINGLE_TILE_ERROR_M = 1.0

#: Footprints whose boxes reach further than this from their centres (degrees, about
#: 200 m) are few; the plan's neighbour search tests them against every tile, and the
#: rest through one sort by longitude.
LARGE_HALF_EXTENT_DEG = 0.002

#: Tiles cut from an OSM file in one pass of ``osmium extract`` (each extract costs
#: osmium memory in proportion to the file's id range).
OSM_EXTRACTS_PER_PASS = 100
