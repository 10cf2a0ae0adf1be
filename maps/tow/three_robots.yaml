# Three robots in a rigid formation: a straight pull, a turn about a common point (rotation
# about a point), then the left robot closes in so its cable goes slack while the others pull on.
name: three-robots
payload:
  pose: [0.0, 0.0, 0.0]
  mass: 3.0
  mu: 0.5
  supports: [[0.5, 0.0], [-0.4, 0.4], [-0.4, -0.4]]
  outline: [[0.6, 0.5], [-0.5, 0.5], [-0.5, -0.5], [0.6, -0.5]]
robots:
  - id: front
    anchor: [0.6, 0.0]
    cable_length: 1.0
    motion:
      - {kind: line, velocity: [0.4, 0.0], duration: 5.0}
      - {kind: arc, center: [3.0, 4.0], angle: 0.8, duration: 6.0}
      - {kind: line, velocity: [0.29, 0.29], duration: 4.0}
  - id: left
    anchor: [0.3, 0.5]
    cable_length: 1.0
    start: [1.1, 1.1]
    motion:
      - {kind: line, velocity: [0.4, 0.03], duration: 5.0}
      - {kind: arc, center: [3.0, 4.0], angle: 0.8, duration: 6.0}
      - {kind: line, velocity: [0.1, 0.1], duration: 4.0}
  - id: right
    anchor: [0.3, -0.5]
    cable_length: 1.0
    start: [1.1, -1.1]
    motion:
      - {kind: line, velocity: [0.4, 0.0], duration: 5.0}
      - {kind: arc, center: [3.0, 4.0], angle: 0.8, duration: 6.0}
      - {kind: line, velocity: [0.29, 0.29], duration: 4.0}
simulation:
  dt: 0.02
  record_every: 5
