# Two robots keep their formation and move together along parallel straight lines
# (Theorem 5.1.2) to bring the payload to a goal pose past an obstacle.
name: plan-two-robots
payload:
  pose: [0.0, 0.0, 0.0]
  mass: 2.0
  mu: 0.4
  supports: [[0.4, 0.0], [-0.3, 0.3], [-0.3, -0.3]]
  outline: [[0.5, 0.35], [-0.35, 0.35], [-0.35, -0.35], [0.5, -0.35]]
robots:
  - id: left
    anchor: [0.5, 0.3]
    cable_length: 1.0
    start: [1.4, 0.6]
  - id: right
    anchor: [0.3, -0.3]
    cable_length: 1.2
    start: [1.4, -0.6]
simulation:
  dt: 0.05
goal:
  pose: [7.0, 3.0, 0.6]
  tolerance_xy: 0.05
  tolerance_theta: 0.05
  speed: 0.5
  clearance: 0.1
obstacles:
  - type: disk
    center: [3.5, 0.8]
    radius: 0.7
