# A small hand scene for `separate --teams`: six objects (3 red, 3 blue) in a 12 x 8 field and one
# team below it with a red basket on the left and a blue one on the right. Metres.
name: teams_small
workspace: {xmin: -12, ymin: -16, xmax: 24, ymax: 14}
obstacles:
  - {id: R1, kind: red, type: disk, center: [1.5, 1.2], radius: 0.3}
  - {id: B1, kind: blue, type: disk, center: [4.2, 2.1], radius: 0.3}
  - {id: R2, kind: red, type: disk, center: [7.1, 1.6], radius: 0.3}
  - {id: B2, kind: blue, type: disk, center: [10.3, 1.1], radius: 0.3}
  - {id: R3, kind: red, type: disk, center: [2.8, 5.3], radius: 0.3}
  - {id: B3, kind: blue, type: disk, center: [8.6, 6.4], radius: 0.3}
baskets:
  - {id: red_bin, kind: red, polygon: [[-4, -12], [2, -12], [2, -7], [-4, -7]]}
  - {id: blue_bin, kind: blue, polygon: [[10, -12], [16, -12], [16, -7], [10, -7]]}
teams:
  - {id: south, robots: [[4, -4], [8, -4]], cable_length: 30, baskets: [red_bin, blue_bin]}
