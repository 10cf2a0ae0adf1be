# n = 2, planar: robots farther apart than the payload (Proposition 5.2.1), so the convex
# relaxation (5.2.7) is tight and the configuration unique.
name: aerial-n2
n: 2
cable_length: 1.0
payload: {mass: 1.0, size: 1.0}
robots: [[0.0, 2.0], [1.6, 2.2]]
