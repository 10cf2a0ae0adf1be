# Thesis Fig. 3.8 series: 4 random convex obstacles (numpy default_rng(4); centres in [2,8]^2,
# circumradius 0.7-1.2, 3-5 vertices, at least 0.7 apart), start lower left, goal upper right.
name: fig3_8_n4
workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: O1, type: polygon, points: [[8.039, 3.942], [8.481, 4.210], [8.201, 6.125], [6.810, 5.900], [6.730, 4.326]]}
  - {id: O2, type: polygon, points: [[5.491, 6.503], [6.198, 7.320], [4.413, 7.810]]}
  - {id: O3, type: polygon, points: [[3.715, 4.744], [2.244, 5.753], [1.854, 4.986]]}
  - {id: O4, type: polygon, points: [[4.991, 2.264], [5.356, 4.221], [5.237, 4.277], [4.180, 4.100], [3.843, 3.563]]}
robots:
  - {id: r1, start: [1.0, 1.0], goal: [9.0, 9.0], radius: 0.0}
