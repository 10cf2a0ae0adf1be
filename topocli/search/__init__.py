"""Augmented-graph search (thesis section 2.2.4): grid graphs whose edges carry the letters of
the rays they cross, and A* over (vertex, signature)."""
