# n = 2 with ||q1 - q2|| < R: the relaxation is not tight; the equilibria are enumerated.
name: aerial-n2-close
n: 2
cable_length: 1.0
payload: {mass: 1.0, size: 1.0}
robots: [[0.0, 2.0], [0.5, 2.1]]
