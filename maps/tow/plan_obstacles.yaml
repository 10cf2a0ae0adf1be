# Plan straight-line towing around two obstacles to a goal pose (tow ground --goal ...).
name: plan-obstacles
payload:
  pose: [0.0, 0.0, 0.0]
  mass: 2.0
  mu: 0.4
  supports: [[0.3, 0.0], [-0.2, 0.2], [-0.2, -0.2]]
  outline: [[0.35, 0.25], [-0.25, 0.25], [-0.25, -0.25], [0.35, -0.25]]
robots:
  - id: tug
    anchor: [0.35, 0.0]
    cable_length: 0.8
simulation:
  dt: 0.05
goal:
  pose: [6.0, 2.5, 1.5708]
  tolerance_xy: 0.05
  tolerance_theta: 0.05
  speed: 0.5
  clearance: 0.1
obstacles:
  - type: polygon
    points: [[2.0, -1.0], [3.0, -1.0], [3.0, 1.2], [2.0, 1.2]]
  - type: disk
    center: [4.5, 3.5]
    radius: 0.6
