# A city the project renders itself (vcm aerial render: 60 flat-roofed buildings on
# 500 m in central Helsinki, 0.5 m, the sun at 150/40 deg and the sensor 12 deg off
# nadir, both in the image's metadata): rooftops found in the image and their heights
# measured from their shadows; recipes/data/aerial_city.truth.geojson has the answers.
vcm: 1
scene:
  name: rendered-aerial
steps:
  - use: aerial.rooftops
    with:
      image: data/aerial_city.tif
outputs:
  - {format: aerial_debug, path: out/aerial_rendered_debug.png}
  - {format: geojson, path: out/aerial_rendered.geojson}
  - {format: glb, path: out/aerial_rendered.glb}
  - {format: png, path: out/aerial_rendered.png, with: {width: 1600, height: 1000, azimuth_deg: 200, elevation_deg: 40}}
