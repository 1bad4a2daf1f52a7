# Every roof shape of the Building Creator, on a rectangle (front row) and on an
# L-shaped footprint (back row), rendered into one picture for the README.
vcm: 1
scene:
  name: roof-gallery
  location: {lat: 60.1699, lon: 24.9384}
  sun: {azimuth_deg: 120, elevation_deg: 35}
steps:
  - use: building_creator.roofs
    with:
      roof_height_m: 4
      cornice_m: 0.2
      plinth_m: 0.15
      footprints:
        - {name: flat_rect, points: [[0, 0], [12, 0], [12, 8], [0, 8]], height_m: 10, levels: 2, roof_shape: flat}
        - {name: flat_L, points: [[0, 24], [14, 24], [14, 30], [6, 30], [6, 38], [0, 38]], height_m: 10, levels: 2, roof_shape: flat}
        - {name: gabled_rect, points: [[22, 0], [34, 0], [34, 8], [22, 8]], height_m: 10, levels: 2, roof_shape: gabled}
        - {name: gabled_L, points: [[22, 24], [36, 24], [36, 30], [28, 30], [28, 38], [22, 38]], height_m: 10, levels: 2, roof_shape: gabled}
        - {name: cross_gabled_rect, points: [[44, 0], [56, 0], [56, 8], [44, 8]], height_m: 10, levels: 2, roof_shape: cross_gabled}
        - {name: cross_gabled_L, points: [[44, 24], [58, 24], [58, 30], [50, 30], [50, 38], [44, 38]], height_m: 10, levels: 2, roof_shape: cross_gabled}
        - {name: hipped_rect, points: [[66, 0], [78, 0], [78, 8], [66, 8]], height_m: 10, levels: 2, roof_shape: hipped}
        - {name: hipped_L, points: [[66, 24], [80, 24], [80, 30], [72, 30], [72, 38], [66, 38]], height_m: 10, levels: 2, roof_shape: hipped}
        - {name: cross_hipped_rect, points: [[88, 0], [100, 0], [100, 8], [88, 8]], height_m: 10, levels: 2, roof_shape: cross_hipped}
        - {name: cross_hipped_L, points: [[88, 24], [102, 24], [102, 30], [94, 30], [94, 38], [88, 38]], height_m: 10, levels: 2, roof_shape: cross_hipped}
        - {name: pyramidal_rect, points: [[110, 0], [122, 0], [122, 8], [110, 8]], height_m: 10, levels: 2, roof_shape: pyramidal}
        - {name: pyramidal_L, points: [[110, 24], [124, 24], [124, 30], [116, 30], [116, 38], [110, 38]], height_m: 10, levels: 2, roof_shape: pyramidal}
        - {name: mansard_rect, points: [[132, 0], [144, 0], [144, 8], [132, 8]], height_m: 10, levels: 2, roof_shape: mansard}
        - {name: mansard_L, points: [[132, 24], [146, 24], [146, 30], [138, 30], [138, 38], [132, 38]], height_m: 10, levels: 2, roof_shape: mansard}
        - {name: shed_rect, points: [[154, 0], [166, 0], [166, 8], [154, 8]], height_m: 10, levels: 2, roof_shape: shed}
        - {name: shed_L, points: [[154, 24], [168, 24], [168, 30], [160, 30], [160, 38], [154, 38]], height_m: 10, levels: 2, roof_shape: shed}
outputs:
  - {format: glb, path: out/roof_gallery.glb}
  - {format: png, path: out/roof_gallery.png, with: {width: 1800, height: 800, azimuth_deg: 150, elevation_deg: 26, fov_deg: 18}}
