# A disk robot of radius 0.3 among three obstacles; a gap narrower than the robot is closed.
name: corridor_disk_robot
workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 6}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: left, type: polygon, points: [[2, 0.8], [3.5, 0.8], [3.5, 2.6], [2, 2.6]]}
  - {id: mid, type: disk, center: [5.0, 3.6], radius: 0.8}
  - {id: right, type: polygon, points: [[6.5, 3.0], [8.0, 2.2], [8.2, 4.8], [6.9, 4.6]]}
robots:
  - {id: r1, start: [0.6, 3.0], goal: [9.4, 3.0], radius: 0.3}
