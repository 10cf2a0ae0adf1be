"""Chapter 2: reference rays, the H-signature (homology) and the h-signature (homotopy).

Knows nothing of grids or files.
"""
