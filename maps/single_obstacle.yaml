# After thesis Fig. 2.5: one obstacle on a 4-connected grid; the augmented graph tells the
# goal reached with word "r1+" from the goal reached with the empty word.
name: single_obstacle
workspace: {xmin: 0, ymin: 0, xmax: 8, ymax: 8}
grid: {resolution: 0.5, connectivity: 4}
obstacles:
  - {id: O1, type: polygon, points: [[3, 3], [5, 3], [5, 5], [3, 5]]}
robots:
  - {id: r1, start: [1.25, 4.25], goal: [6.75, 4.25], radius: 0.0}
