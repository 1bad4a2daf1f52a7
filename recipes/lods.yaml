# Levels of detail for central Helsinki (the default recipe's city, © OpenStreetMap
# contributors, ODbL 1.0): every building keeps its mesh and gains three coarser ones
# (75, 50 and 25% of the city's faces) as MSFT_lod levels, with its progressive record
# (the coarsest form and the vertex splits back to the full mesh) in the GLB and in a
# sidecar file.
vcm: 1
scene:
  name: helsinki-lods
  location: {lat: 60.1716, lon: 24.9443, radius_m: 700}
steps:
  - use: gis.buildings
    with:
      source: data/helsinki.osm.pbf
      storey_height_m: 3.2
  - use: building_creator.roofs
    with: {default_shape: gabled, roof_height_m: 3.5}
  - use: polygon_reductor.lods
    with: {levels: 4}
outputs:
  - {format: glb, path: out/helsinki_lods.glb}
  - {format: vpm, path: out/helsinki_lods.vpm}
