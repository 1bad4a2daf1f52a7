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

#: Extracts cut from an OSM file in one pass of ``osmium extract`` (each costs osmium
#: memory in proportion to the file's id range).
OSM_EXTRACTS_PER_PASS = 100

#: An OSM file smaller than this is read whole by every tile: osmium spends about half a
#: second on each extract, more than reading a small file takes.
OSM_WHOLE_FILE_BYTES = 64 * 2**20

#: One extract serves the leaves of the largest tile of at most this many buildings, so
#: that a region needs few extracts and each leaf reads a file of bounded size.
OSM_BUILDINGS_PER_EXTRACT = 50_000
