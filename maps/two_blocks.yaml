# Two square blocks between start and goal: the thesis's Fig. 2.5-style scene.
name: two_blocks
workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: A, type: polygon, points: [[3, 3], [4.5, 3], [4.5, 4.5], [3, 4.5]]}
  - {id: B, type: disk, center: [6.5, 6.5], radius: 1.0}
robots:
  - {id: r1, start: [1, 1], goal: [9, 9], radius: 0.0}
