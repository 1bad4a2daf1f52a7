# The other Simple 3D Buildings roof shapes: dome, onion, round, gambrel, saltbox and
# half-hipped on rectangles (front row), and round and gambrel over the wings of L, T
# and U footprints and a half-hipped L (back row), rendered into one picture for the README.
vcm: 1
scene:
  name: roof-gallery-s3db
  location: {lat: 60.1699, lon: 24.9384}
  sun: {azimuth_deg: 120, elevation_deg: 35}
steps:
  - use: building_creator.roofs
    with:
      roof_height_m: 4
      cornice_m: 0.2
      plinth_m: 0.15
      footprints:
        - {name: dome_rect, points: [[0, 0], [12, 0], [12, 8], [0, 8]], height_m: 10, levels: 2, roof_shape: dome}
        - {name: onion_rect, points: [[22, 0], [34, 0], [34, 8], [22, 8]], height_m: 10, levels: 2, roof_shape: onion}
        - {name: round_rect, points: [[44, 0], [56, 0], [56, 8], [44, 8]], height_m: 10, levels: 2, roof_shape: round}
        - {name: gambrel_rect, points: [[66, 0], [78, 0], [78, 8], [66, 8]], height_m: 10, levels: 2, roof_shape: gambrel}
        - {name: saltbox_rect, points: [[88, 0], [100, 0], [100, 8], [88, 8]], height_m: 10, levels: 2, roof_shape: saltbox}
        - {name: half_hipped_rect, points: [[110, 0], [122, 0], [122, 8], [110, 8]], height_m: 10, levels: 2, roof_shape: half_hipped}
        - {name: round_L, points: [[0, 24], [14, 24], [14, 30], [6, 30], [6, 38], [0, 38]], height_m: 10, levels: 2, roof_shape: round}
        - {name: gambrel_L, points: [[22, 24], [36, 24], [36, 30], [28, 30], [28, 38], [22, 38]], height_m: 10, levels: 2, roof_shape: gambrel}
        - {name: round_T, points: [[44, 32], [49, 32], [49, 24], [55, 24], [55, 32], [60, 32], [60, 38], [44, 38]], height_m: 10, levels: 2, roof_shape: round}
        - {name: gambrel_T, points: [[66, 32], [71, 32], [71, 24], [77, 24], [77, 32], [82, 32], [82, 38], [66, 38]], height_m: 10, levels: 2, roof_shape: gambrel}
        - {name: round_U, points: [[88, 24], [104, 24], [104, 38], [99, 38], [99, 30], [93, 30], [93, 38], [88, 38]], height_m: 10, levels: 2, roof_shape: round}
        - {name: gambrel_U, points: [[110, 24], [126, 24], [126, 38], [121, 38], [121, 30], [115, 30], [115, 38], [110, 38]], height_m: 10, levels: 2, roof_shape: gambrel}
        - {name: half_hipped_L, points: [[132, 24], [146, 24], [146, 30], [138, 30], [138, 38], [132, 38]], height_m: 10, levels: 2, roof_shape: half_hipped}
outputs:
  - {format: glb, path: out/roof_gallery_s3db.glb}
  - {format: png, path: out/roof_gallery_s3db.png, with: {width: 1800, height: 800, azimuth_deg: 150, elevation_deg: 26, fov_deg: 18}}
