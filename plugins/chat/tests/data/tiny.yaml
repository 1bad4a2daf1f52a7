# A small world for the chat tests: one house and two rooms, on a misty morning.
vcm: 1
scene:
  name: tiny-chat
  location: {lat: 60.17, lon: 24.94}
steps:
  - use: building_creator.roofs
    with:
      footprints:
        - {name: house, points: [[6, 6], [16, 6], [16, 14], [6, 14]], height_m: 9, roof_shape: gabled}
  - use: chat.rooms
    with:
      rooms:
        - {name: lobby, position: [0, 0], layout: table, seats: 6}
        - {name: plaza, position: [0, -30], layout: square, seats: 8, hearing: near, radius_m: 4}
  - use: environment.sky
    with: {date: "2026-06-21", time: "08:00", timezone: Europe/Helsinki, fog: {density: 0.004}}
outputs: []
