# After thesis Figure 6.11: a 30x30 grid, three red and three blue objects, the cable between
# the two robots in the middle. Goal edges: left and right.
name: grid30
workspace: {xmin: 0, ymin: 0, xmax: 30, ymax: 30}
grid: {resolution: 1.0, connectivity: 8}
obstacles:
  - {id: R1, kind: red, type: disk, center: [7.3, 9.2], radius: 2.0}
  - {id: R2, kind: red, type: disk, center: [14.6, 21.7], radius: 2.2}
  - {id: R3, kind: red, type: disk, center: [23.2, 9.6], radius: 1.8}
  - {id: B4, kind: blue, type: disk, center: [7.7, 21.4], radius: 2.0}
  - {id: B5, kind: blue, type: polygon, points: [[13.0, 6.0], [17.0, 6.0], [17.0, 9.0], [13.0, 9.0]]}
  - {id: B6, kind: blue, type: disk, center: [23.4, 21.1], radius: 2.1}
robots:
  - {id: boat1, start: [11.5, 15.2]}
  - {id: boat2, start: [18.5, 15.2]}
cable: [[11.5, 15.2], [15.0, 13.5], [18.5, 15.2]]
