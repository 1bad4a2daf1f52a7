# A day's shadows over the default city (central Helsinki from OpenStreetMap, ©
# OpenStreetMap contributors, ODbL 1.0): midsummer, every hour from 04:00 to 23:00, as
# an animated GIF. The run report gives the sun's position for each frame.
vcm: 1
scene:
  name: helsinki-day
  location: {lat: 60.1716, lon: 24.9443, radius_m: 700}
steps:
  - use: gis.buildings
    with:
      source: data/helsinki.osm.pbf
      storey_height_m: 3.2
  - use: building_creator.roofs
    with: {default_shape: gabled, roof_height_m: 3.5}
  - use: terrain.landcover
    with: {source: data/helsinki.osm.pbf}
  - use: tree_maker.trees
    with: {source: data/helsinki.osm.pbf}
  - use: environment.sky
    with:
      date: "2026-06-21"
      time: "12:00"
      timezone: Europe/Helsinki
      frames: {start: "04:00", end: "23:00", every_min: 60}
outputs:
  - {format: gif, path: out/helsinki_day.gif, with: {width: 960, height: 600, frame_ms: 400}}
