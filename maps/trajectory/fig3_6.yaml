# Thesis Fig. 3.6: a parallelogram (obstacle 1) and a triangle (obstacle 2) between a start at the
# lower left and a goal at the upper right; four homology classes of non-looping trajectories.
name: fig3_6
workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: parallelogram, type: polygon, points: [[2.0, 3.0], [5.0, 3.0], [6.0, 5.5], [3.0, 5.5]]}
  - {id: triangle, type: polygon, points: [[6.0, 6.0], [8.5, 6.5], [6.5, 8.5]]}
robots:
  - {id: r1, start: [1.0, 1.0], goal: [9.0, 9.0], radius: 0.0}
