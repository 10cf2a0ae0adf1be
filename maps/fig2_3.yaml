# After thesis Fig. 2.3: six obstacles, for h-signature words such as r1+ r2+ r3+ r2- r5-.
name: fig2_3
workspace: {xmin: 0, ymin: 0, xmax: 14, ymax: 9}
grid: {resolution: 0.125, connectivity: 8}
obstacles:
  - {id: O1, type: disk, center: [2.5, 4.5], radius: 0.6}
  - {id: O2, type: polygon, points: [[4.2, 2.0], [5.4, 2.1], [5.2, 3.2], [4.3, 3.0]]}
  - {id: O3, type: disk, center: [6.6, 6.0], radius: 0.7}
  - {id: O4, type: polygon, points: [[8.0, 3.0], [9.3, 2.6], [9.0, 4.0]]}
  - {id: O5, type: disk, center: [10.8, 6.2], radius: 0.6}
  - {id: O6, type: polygon, points: [[11.6, 2.2], [12.6, 2.4], [12.4, 3.4], [11.5, 3.2]]}
robots:
  - {id: r1, start: [0.8, 2.0], goal: [13.2, 5.0], radius: 0.0}
