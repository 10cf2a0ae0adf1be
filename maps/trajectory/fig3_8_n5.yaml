# Thesis Fig. 3.8 series: 5 random convex obstacles (numpy default_rng(5); centres in [2,8]^2,
# circumradius 0.7-1.2, 3-5 vertices, at least 0.7 apart), start lower left, goal upper right.
name: fig3_8_n5
workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: O1, type: polygon, points: [[3.305, 7.829], [2.392, 9.016], [1.351, 8.403]]}
  - {id: O2, type: polygon, points: [[6.988, 6.263], [8.218, 7.399], [7.266, 7.953], [6.544, 6.759]]}
  - {id: O3, type: polygon, points: [[7.072, 3.161], [6.908, 4.670], [6.103, 4.145], [6.591, 3.164]]}
  - {id: O4, type: polygon, points: [[5.315, 5.077], [5.347, 5.325], [4.022, 6.177], [3.640, 5.862], [3.583, 5.771]]}
  - {id: O5, type: polygon, points: [[4.967, 1.447], [5.151, 3.310], [3.318, 2.249]]}
robots:
  - {id: r1, start: [1.0, 1.0], goal: [9.0, 9.0], radius: 0.0}
