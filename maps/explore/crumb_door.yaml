# The Willow stall in small (README, explore, the stall study): a 1 m door whose middle holds a
# 2 x 2 cell unknown crumb, and a larger unknown area in the room beyond it. The crumb closes
# the door to the robots (they keep their radius plus 0.75 cell from unknown cells) and, being
# smaller than the crumb threshold while a larger unknown area has goals, was never a goal:
# before the fix both strategies ended `stalled` at iteration 0.
name: crumb_door
workspace: {xmin: 0, ymin: 0, xmax: 8, ymax: 5}
grid: {resolution: 0.1}
obstacles:
  - {type: polygon, points: [[4.0, 0.0], [4.2, 0.0], [4.2, 2.0], [4.0, 2.0]]}
  - {type: polygon, points: [[4.0, 3.0], [4.2, 3.0], [4.2, 5.0], [4.0, 5.0]]}
robots:
  - {id: a, start: [1.0, 2.3], radius: 0.2}
  - {id: b, start: [1.0, 2.8], radius: 0.2}
explore:
  # everything is known but the crumb in the door and an area in the room's far corner
  known: [[[0, 0], [8, 0], [8, 5], [0, 5]],
          [[4.0, 2.4], [4.2, 2.4], [4.2, 2.6], [4.0, 2.6]],
          [[6.5, 4.0], [7.5, 4.0], [7.5, 4.8], [6.5, 4.8]]]
