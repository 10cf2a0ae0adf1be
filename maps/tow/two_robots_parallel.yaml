# Theorem 5.1.2: two robots move with the same velocity; the payload reaches pure translation
# with the cables' lines of action meeting on the line through the centre of mass along the motion
# (eq. 5.1.23).
name: two-robots-parallel
payload:
  pose: [0.0, 0.0, 0.0]
  mass: 2.0
  mu: 0.4
  supports: [[0.4, 0.0], [-0.3, 0.3], [-0.3, -0.3]]
robots:
  - id: left
    anchor: [0.5, 0.3]
    cable_length: 1.0
    start: [1.4, 0.6]
    motion:
      - {kind: line, velocity: [0.5, 0.0], duration: 15.0}
  - id: right
    anchor: [0.3, -0.3]
    cable_length: 1.2
    start: [1.4, -0.6]
    motion:
      - {kind: line, velocity: [0.5, 0.0], duration: 15.0}
simulation:
  dt: 0.02
  record_every: 5
