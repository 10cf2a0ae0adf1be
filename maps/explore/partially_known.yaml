# Section 4.4.1 of the thesis, drawn after Fig. 4.4: a 30 m x 30 m partially known world at
# 0.1 m with 3 rectangular obstacles, two of them inside the initially known ellipse (so the
# known free region is not simply connected: one frontier, more than one class), 4 robots
# starting together. The ellipse is centred at (9, 15) with semi-axes 7.5 m and 5.5 m.
name: partially_known
workspace: {xmin: 0, ymin: 0, xmax: 30, ymax: 30}
grid: {resolution: 0.1, connectivity: 8}
obstacles:
  - {id: A, type: polygon, points: [[7.0, 16.2], [9.0, 16.2], [9.0, 19.0], [7.0, 19.0]]}
  - {id: B, type: polygon, points: [[7.0, 11.0], [9.0, 11.0], [9.0, 13.8], [7.0, 13.8]]}
  - {id: C, type: polygon, points: [[19.0, 5.0], [22.0, 5.0], [22.0, 25.0], [19.0, 25.0]]}
robots:
  - {id: r1, start: [3.5, 15.0], radius: 0.2}
  - {id: r2, start: [3.5, 15.5], radius: 0.2}
  - {id: r3, start: [3.0, 15.0], radius: 0.2}
  - {id: r4, start: [3.0, 15.5], radius: 0.2}
explore:
  known: [[16.5, 15], [16.436, 15.718], [16.244, 16.424], [15.929, 17.105], [15.495, 17.75], [14.95, 18.348], [14.303, 18.889], [13.566, 19.363], [12.75, 19.763], [11.87, 20.081], [10.941, 20.313], [9.979, 20.453], [9, 20.5], [8.021, 20.453], [7.059, 20.313], [6.13, 20.081], [5.25, 19.763], [4.434, 19.363], [3.697, 18.889], [3.05, 18.348], [2.505, 17.75], [2.071, 17.105], [1.756, 16.424], [1.564, 15.718], [1.5, 15], [1.564, 14.282], [1.756, 13.576], [2.071, 12.895], [2.505, 12.25], [3.05, 11.652], [3.697, 11.111], [4.434, 10.637], [5.25, 10.237], [6.13, 9.919], [7.059, 9.687], [8.021, 9.547], [9, 9.5], [9.979, 9.547], [10.941, 9.687], [11.87, 9.919], [12.75, 10.237], [13.566, 10.637], [14.303, 11.111], [14.95, 11.652], [15.495, 12.25], [15.929, 12.895], [16.244, 13.576], [16.436, 14.282]]
