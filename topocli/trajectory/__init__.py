"""Chapter 3: optimal smooth trajectories in a chosen homology or homotopy class."""
