# A tiled region: the embedded Helsinki extract (© OpenStreetMap contributors, ODbL 1.0;
# `vcm gis fetch-sample` fetches it) built tile by tile on Dask into a 3D Tiles 1.1
# tileset, and shown in CesiumJS:
#
#   vcm tiles run recipes/region.yaml --out out/region
#   vcm tiles serve out/region
#
# The quadtree splits a tile while it holds more than max_buildings; each building
# belongs to the one tile its bounding box's centre falls in. The outputs below are
# written for every tile (out/region/tiles/<tile>/), beside the tileset's own content.
vcm: 1
scene:
  name: helsinki-region
tiling: {max_buildings: 80, margin_m: 30}
steps:
  - use: gis.buildings
    with: {source: data/helsinki.osm.pbf, storey_height_m: 3.2}
  - use: building_creator.roofs
    with: {default_shape: gabled, roof_height_m: 3.5}
outputs:
  - {format: geojson, path: buildings.geojson}
