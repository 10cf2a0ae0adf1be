# Theorem 5.1.1: one robot tows along a straight line; phi converges to 0.
name: one-robot-line
payload:
  pose: [0.0, 0.0, 0.0]
  mass: 2.0
  mu: 0.4
  supports: [[0.4, 0.0], [-0.3, 0.3], [-0.3, -0.3]]
robots:
  - id: tug
    anchor: [0.4, 0.0]
    cable_length: 1.0
    start: [0.9, 0.866]        # cable at phi = 60 degrees from the anchor line
    motion:
      - {kind: line, velocity: [0.5, 0.0], duration: 20.0}
simulation:
  dt: 0.02
