# After thesis Fig. 2.2: five obstacles with upward reference rays between a start on the left
# and a goal on the right.
name: fig2_2
workspace: {xmin: 0, ymin: 0, xmax: 12, ymax: 8}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: O1, type: polygon, points: [[1.8, 5.0], [2.8, 5.2], [2.6, 6.3], [1.7, 6.0]]}
  - {id: O2, type: disk, center: [4.0, 3.0], radius: 0.7}
  - {id: O3, type: polygon, points: [[5.6, 4.8], [7.0, 4.6], [6.5, 6.2]]}
  - {id: O4, type: polygon, points: [[7.6, 1.4], [9.0, 1.6], [8.8, 2.8], [7.8, 2.6]]}
  - {id: O5, type: disk, center: [10.2, 5.2], radius: 0.6}
robots:
  - {id: r1, start: [0.6, 3.4], goal: [11.4, 3.6], radius: 0.0}
