# Atlanta's SpaceNet chip (900 x 900 px at 0.5 m, EPSG:32616, off nadir; CC BY-SA 4.0,
# from the solaris wheel): rooftops found in the image by their lines and shadows, in
# 3D on the image itself. The chip carries no sun or view metadata, so the step finds
# the shadows' direction from the image and says so; without the sun's elevation the
# heights are the default. The data sits in ../shared/data beside the checkout.
vcm: 1
scene:
  name: atlanta-aerial
steps:
  - use: aerial.rooftops
    with:
      image: ../../shared/data/aerial/sample_geotiff.tif
outputs:
  - {format: aerial_debug, path: out/aerial_debug.png}
  - {format: geojson, path: out/aerial_roofs.geojson}
  - {format: glb, path: out/aerial.glb}
  - {format: png, path: out/aerial.png, with: {width: 1600, height: 1000, azimuth_deg: 200, elevation_deg: 45}}
