# A small exploration world: one block, two robots, a known rectangle around them
# (the explore tests' and plots' smallest case; runs in about a second).
name: box
workspace: {xmin: 0, ymin: 0, xmax: 6, ymax: 4}
grid: {resolution: 0.1}
obstacles:
  - {type: polygon, points: [[2.5, 1.2], [3.5, 1.2], [3.5, 2.8], [2.5, 2.8]]}
robots:
  - {id: a, start: [1.0, 2.0], radius: 0.2}
  - {id: b, start: [1.0, 2.5], radius: 0.2}
explore:
  known: [[0.3, 1.3], [1.7, 1.3], [1.7, 3.2], [0.3, 3.2]]
