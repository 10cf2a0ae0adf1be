# Inverse problem, n = 3: robots holding a tilted triangular payload (cone condition met).
name: aerial-n3-pose
n: 3
cable_length: 1.0
payload: {mass: 1.5, size: 1.0}
spread: 0.25
pose: [0.0, 0.0, 0.0, 0.15, -0.1, 0.4]
