# Figure 4.1(b): a partially known world with one obstacle O between the robots at p and the
# unknown region L (a hole in the known region, not touching the boundary). One frontier (the
# boundary of L), two topological classes (above and below O).
name: fig4_1b
workspace: {xmin: 0, ymin: 0, xmax: 12, ymax: 8}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: O, type: polygon, points: [[4, 2.5], [8, 2.5], [8, 5.5], [4, 5.5]]}
robots:
  - {id: r1, start: [2.0, 4.0], radius: 0.2}
  - {id: r2, start: [2.0, 4.5], radius: 0.2}
  - {id: r3, start: [1.5, 4.0], radius: 0.2}
  - {id: r4, start: [1.5, 4.5], radius: 0.2}
explore:
  known:
    - [[0, 0], [12, 0], [12, 8], [0, 8]]
    - [[9.5, 3], [11, 3], [11, 5], [9.5, 5]]
