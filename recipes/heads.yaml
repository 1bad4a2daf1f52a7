# Three people chatting on a square in Helsinki: per-user heads (from seeds), each
# saying a message whose emotion the Emotion Analyser reads, as animation clips; the
# picture shows them one second in.
vcm: 1
scene:
  name: chat-heads
  location: {lat: 60.1699, lon: 24.9384}
  sun: {azimuth_deg: 160, elevation_deg: 35}
steps:
  - use: face.heads
    with:
      heads:
        - {name: aino, position: [-0.7, 0.0], seed: 1, facing_deg: 150, text: "I am so happy to see you both!"}
        - {name: mikko, position: [0.0, -0.4], seed: 2, facing_deg: 180, text: "Are you sure about this plan?"}
        - {name: lea, position: [0.7, 0.0], seed: 3, facing_deg: 210, text: "I hate waiting in the cold."}
outputs:
  - {format: glb, path: heads.glb}
  - {format: png, path: heads.png, with: {width: 1200, height: 700, azimuth_deg: 180, elevation_deg: 10,
                                          fov_deg: 20, shadows: false, frame_s: 1.0}}
