# Central Helsinki with the roofs its OSM tags ask for (roof:shape, roof:height,
# roof:levels) and gabled roofs where they ask for none.
vcm: 1
scene:
  name: helsinki-roofs
  location: {lat: 60.1716, lon: 24.9443, radius_m: 700}
steps:
  - use: gis.buildings
    with: {source: data/helsinki.osm.pbf, storey_height_m: 3.2}
  - use: building_creator.roofs
    with: {default_shape: gabled, roof_height_m: 4.0}
outputs:
  - {format: glb, path: out/helsinki_roofs.glb}
  - {format: png, path: out/helsinki_roofs.png}
