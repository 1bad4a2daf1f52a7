# The chat world: central Helsinki (the embedded default's city, © OpenStreetMap
# contributors, ODbL 1.0) with three rooms on the open ground south-west of the
# scene's origin. Serve it with:  .venv/bin/vcm chat serve recipes/chat.yaml
vcm: 1
scene:
  name: helsinki-chat
  location: {lat: 60.1716, lon: 24.9443, radius_m: 700}
steps:
  - use: gis.buildings
    with:
      source: data/helsinki.osm.pbf
      storey_height_m: 3.2
  - use: building_creator.roofs
    with: {default_shape: gabled, roof_height_m: 3.5}
  - use: chat.rooms
    with:
      rooms:
        - {name: lobby, position: [-40, -35], layout: table, seats: 6}
        - {name: plaza, position: [-40, -75], layout: square, seats: 12, hearing: near, radius_m: 5}
        - {name: street, position: [-40, -55], layout: street, seats: 8}
outputs:
  - {format: glb, path: out/helsinki-chat.glb}
