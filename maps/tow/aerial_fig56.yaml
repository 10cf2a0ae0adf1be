# The example of Figures 5.6-5.7: a coupler curve with twelve horizontal tangents, six stable
# and six unstable equilibria ignoring tensions (three of the stable ones need a cable to push).
name: aerial-fig-5.6
n: 2
cable_length: 1.75
payload: {mass: 1.0, size: 1.55}
robots: [[0.0, 0.0], [1.6, 0.3]]
