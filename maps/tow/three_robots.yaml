# Three robots: a straight pull, a timed waypoint, a turn about a point and a wait; cables go
# slack and taut along the way.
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
      - {kind: arc, center: [3.6, 2.0], angle: 1.0, duration: 6.0}
      - {kind: line, velocity: [0.1, 0.4], duration: 4.0}
  - id: left
    anchor: [0.0, 0.5]
    cable_length: 1.2
    motion:
      - {kind: goto, to: [2.2, 1.9], duration: 5.0}
      - {kind: arc, center: [3.6, 2.0], angle: 0.8, duration: 6.0}
      - {kind: wait, duration: 4.0}
  - id: right
    anchor: [0.0, -0.5]
    cable_length: 1.2
    motion:
      - {kind: goto, to: [2.0, -1.5], duration: 5.0}
      - {kind: goto, to: [3.5, -0.5], duration: 6.0}
      - {kind: line, velocity: [0.2, 0.2], duration: 4.0}
simulation:
  dt: 0.02
  record_every: 5
