# The Zug (Switzerland) reference case of the City Energy Analyst: 15 buildings with
# heights and storeys, joined with their typology table (construction year, uses).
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
outputs:
  - {format: glb, path: out/zug.glb}
  - {format: png, path: out/zug.png}
