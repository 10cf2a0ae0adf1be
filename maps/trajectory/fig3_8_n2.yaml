# Thesis Fig. 3.8 series: 2 random convex obstacles (numpy default_rng(2); centres in [2,8]^2,
# circumradius 0.7-1.2, 3-5 vertices, at least 0.7 apart), start lower left, goal upper right.
name: fig3_8_n2
workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: O1, type: polygon, points: [[3.421, 2.694], [4.611, 4.167], [3.991, 4.815], [2.674, 3.140]]}
  - {id: O2, type: polygon, points: [[3.173, 5.087], [4.226, 6.739], [2.755, 6.348]]}
robots:
  - {id: r1, start: [1.0, 1.0], goal: [9.0, 9.0], radius: 0.0}
