# Inverse problem, n = 2: robot positions holding the payload along a path with both cables taut
# and ||q1 - q2|| >= R at every sample, verified by solving the direct problem back.
name: aerial-n2-path
n: 2
cable_length: 1.0
payload: {mass: 1.0, size: 1.0}
spread: 0.3
path:
  - [0.0, 0.0, 0.0]
  - [0.5, 0.2, 0.15]
  - [1.0, 0.4, 0.3]
  - [1.5, 0.4, 0.1]
  - [2.0, 0.3, -0.2]
