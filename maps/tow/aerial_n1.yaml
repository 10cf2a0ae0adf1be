# n = 1: the pendulum (eq. 5.2.1, 5.2.17-5.2.18); one stable and three unstable equilibria.
name: aerial-n1
n: 1
cable_length: 1.0
payload: {mass: 1.0, com_offset: 0.3}
robots: [[0.0, 2.0]]
