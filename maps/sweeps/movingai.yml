# `make sweep`: the bundled MovingAI maps (maps/real/movingai/) with the scenario rows made here
# (maps/sweeps/*.scen, see SOURCES.md). Run from the repository root:
#   topocli batch maps/sweeps/movingai.yml --out runs/batch/movingai
name: movingai
jobs:
  # one run per scenario row; classes with 8-connectivity forbids corner cutting, so the cheapest
  # class's cost must equal the row's optimal length (results.csv: optimal_match)
  - command: classes
    scen: "maps/sweeps/*.scen"
    options: {k: 1, connectivity: 8, no_plot: true}
  # the K cheapest homotopy classes for 5 rows sampled (seeded) from buckets 0-6
  - command: classes
    scen: {file: "maps/sweeps/*.scen", buckets: [0, 6], sample: 5, sample_seed: 1}
    options: {k: [3, 10], connectivity: 8, no_plot: true}
