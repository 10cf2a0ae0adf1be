"""One renderer per result kind (used by the CLI alone): Pillow for the classes, plan-trajectory,
separate and separate --teams plots (and the --teams animation), matplotlib for the others."""
