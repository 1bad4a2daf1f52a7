# The Zug (Switzerland) reference case of the City Energy Analyst: 15 buildings with
# heights and storeys, joined with their typology table (construction year, uses),
# standing on the case's terrain raster (UTM 32S, 30 m cells).
# The data sits in ../shared/data beside the checkout (MIT, from cityenergyanalyst).
vcm: 1
scene:
  name: zug
steps:
  - use: gis.buildings
    with:
      source: ../../shared/data/shp/cea/zone.shp
      id_field: Name
      height_field: height_ag
      levels_field: floors_ag
      join: {table: ../../shared/data/shp/cea/typology.dbf, field: Name}
  - use: gis.buildings
    name: surroundings
    with:
      source: ../../shared/data/shp/cea/surroundings.shp
      id_field: Name
  - use: terrain.ground
    with: {source: ../../shared/data/shp/cea/terrain.tif, max_error_m: 0.5}
outputs:
  - {format: glb, path: out/zug.glb}
  - {format: png, path: out/zug.png}
