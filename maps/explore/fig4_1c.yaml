# Figure 4.1(c): the robots have explored the perimeter of O1, so the known free region is not
# simply connected. Two frontiers (the boundaries of L1 and L2), three classes: L1 above and
# below O1, and L2.
name: fig4_1c
workspace: {xmin: 0, ymin: 0, xmax: 16, ymax: 10}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: O1, type: polygon, points: [[6, 3.5], [9, 3.5], [9, 6.5], [6, 6.5]]}
robots:
  - {id: r1, start: [3.0, 5.0], radius: 0.2}
  - {id: r2, start: [3.0, 5.5], radius: 0.2}
  - {id: r3, start: [2.5, 5.0], radius: 0.2}
  - {id: r4, start: [2.5, 5.5], radius: 0.2}
explore:
  known:
    - [[0, 0], [16, 0], [16, 10], [0, 10]]
    - [[11, 4], [13, 4], [13, 6], [11, 6]]
    - [[1, 8], [2.5, 8], [2.5, 9], [1, 9]]
