"""One renderer per result kind (used by the CLI alone): Pillow for the classes, plan-trajectory
and separate plots, matplotlib for the others."""
