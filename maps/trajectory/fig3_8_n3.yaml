# Thesis Fig. 3.8 series: 3 random convex obstacles (numpy default_rng(3); centres in [2,8]^2,
# circumradius 0.7-1.2, 3-5 vertices, at least 0.7 apart), start lower left, goal upper right.
name: fig3_8_n3
workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: O1, type: polygon, points: [[2.407, 2.325], [3.428, 4.035], [3.105, 4.349], [1.509, 3.870], [1.423, 3.565]]}
  - {id: O2, type: polygon, points: [[4.520, 5.232], [4.739, 5.717], [4.753, 5.901], [3.391, 6.891], [3.295, 6.856]]}
  - {id: O3, type: polygon, points: [[6.913, 1.548], [7.953, 3.509], [6.978, 3.700], [6.155, 2.757]]}
robots:
  - {id: r1, start: [1.0, 1.0], goal: [9.0, 9.0], radius: 0.0}
