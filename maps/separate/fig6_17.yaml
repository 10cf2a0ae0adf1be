# After thesis Figure 6.17 (section 6.5.2, dynamic simulation and re-planning): three red and
# three blue freely floating disks on the water and two boats holding a long slack cable that
# lies along the bottom of the workspace. The plan is made on the objects where they start;
# `separate --simulate` drives it through the cable dynamics and re-plans as the cable pushes
# the disks. Drawn after the figure's layout (positions approximate), metres.
name: fig6_17
workspace: {xmin: 0, ymin: 0, xmax: 40, ymax: 26}
grid: {resolution: 1.0, connectivity: 8}
obstacles:
  - {id: R1, kind: red, type: disk, center: [9.0, 13.0], radius: 1.5}
  - {id: B1, kind: blue, type: disk, center: [15.5, 17.5], radius: 1.5}
  - {id: R2, kind: red, type: disk, center: [20.5, 12.0], radius: 1.5}
  - {id: B2, kind: blue, type: disk, center: [22.5, 18.5], radius: 1.5}
  - {id: R3, kind: red, type: disk, center: [30.5, 13.5], radius: 1.5}
  - {id: B3, kind: blue, type: disk, center: [7.5, 20.5], radius: 1.5}
robots:
  - {id: boat1, start: [16.0, 6.0], radius: 0.4}
  - {id: boat2, start: [24.0, 6.0], radius: 0.4}
cable: [[16.0, 6.0], [4.0, 6.0], [3.0, 5.0], [3.0, 3.0], [4.0, 2.0], [36.0, 2.0], [37.0, 3.0], [37.0, 5.0],
        [36.0, 6.0], [24.0, 6.0]]
