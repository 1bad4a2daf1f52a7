vcm: 1
scene:
  name: helsinki-centre
  location: {lat: 60.1716, lon: 24.9443, radius_m: 700}
steps:
  - use: gis.buildings
    with: {source: data/helsinki.osm.pbf, storey_height_m: 3.2}
  - use: building_creator.roofs
    with: {default_shape: gabled, roof_height_m: 3.5}
  - use: terrain.landcover
    with: {source: data/helsinki.osm.pbf}
  - use: tree_maker.trees
    with: {source: data/helsinki.osm.pbf}
  - use: environment.sky
    with:
      date: "2026-06-21"
      time: "09:30"
      timezone: Europe/Helsinki
      fog: {density: 0.00015}
      clouds: {cover: 0.4}
      street_lamps: data/helsinki.osm.pbf
      views:
        - {name: street, kind: street, place: Ateneum}
        - {name: orbit, kind: orbit}
outputs:
  - {format: glb, path: out/try/h.glb}
  - {format: png, path: out/try/h.png}
  - {format: png, path: out/try/street.png, with: {camera: street}}
