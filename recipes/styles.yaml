# The City Shader's four styles and the plain city, each as a GLB and a picture from the
# same camera: central Helsinki from OpenStreetMap (© OpenStreetMap contributors, ODbL
# 1.0), lit by the sun of a midsummer morning. Each output's steps restyle a copy of the
# finished scene; the GLB and the picture of one style share it.
vcm: 1
scene:
  name: helsinki-styles
  location: {lat: 60.1699, lon: 24.9480, radius_m: 260}
steps:
  - use: gis.buildings
    with: {source: data/helsinki.osm.pbf, storey_height_m: 3.2}
  - use: building_creator.roofs
    with: {default_shape: gabled, roof_height_m: 3.5}
  - use: terrain.landcover
    with: {source: data/helsinki.osm.pbf}
  - use: environment.sky
    with:
      date: "2026-06-21"
      time: "10:00"
      timezone: Europe/Helsinki
      views: [{name: gallery, kind: overview, azimuth_deg: 200, elevation_deg: 32, yfov_deg: 26}]
outputs:
  - {format: glb, path: out/styles/plain.glb}
  - {format: png, path: out/styles/plain.png, with: {camera: gallery, width: 960, height: 600}}
  - {format: glb, path: out/styles/cel.glb, steps: [{use: city_shader.style, with: {style: cel}}]}
  - {format: png, path: out/styles/cel.png, with: {camera: gallery, width: 960, height: 600},
     steps: [{use: city_shader.style, with: {style: cel}}]}
  - {format: glb, path: out/styles/line.glb, steps: [{use: city_shader.style, with: {style: line, silhouette_camera: gallery}}]}
  - {format: png, path: out/styles/line.png, with: {camera: gallery, width: 960, height: 600, background: "#f5f0e6"},
     steps: [{use: city_shader.style, with: {style: line, silhouette_camera: gallery}}]}
  - {format: glb, path: out/styles/hatching.glb, steps: [{use: city_shader.style, with: {style: hatching, tile_m: 20}}]}
  - {format: png, path: out/styles/hatching.png, with: {camera: gallery, width: 960, height: 600, background: "#f5f0e6"},
     steps: [{use: city_shader.style, with: {style: hatching, tile_m: 20}}]}
  - {format: glb, path: out/styles/watercolour.glb, steps: [{use: city_shader.style, with: {style: watercolour}}]}
  - {format: png, path: out/styles/watercolour.png, with: {camera: gallery, width: 960, height: 600, background: "#f5f0e6"},
     steps: [{use: city_shader.style, with: {style: watercolour}}]}
