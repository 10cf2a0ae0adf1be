"""One renderer per result kind (used by the CLI alone): Pillow for the classes, plan-trajectory,
separate, separate --teams, separate --simulate and tow plots (and the --teams and --simulate
animations), matplotlib for the others (explore, the batch summary)."""
