# n = 3 in 3-D: the direct problem (5.2.12) through its relaxation (5.2.13) and the cone
# condition of Proposition 5.2.2.
name: aerial-n3
n: 3
cable_length: 1.0
payload: {mass: 1.5, size: 1.0}
robots: [[0.0, 0.8, 2.0], [-0.7, -0.4, 2.0], [0.7, -0.4, 2.0]]
