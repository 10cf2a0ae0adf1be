"""One renderer per result kind (used by the CLI alone): Pillow for the classes, plan-trajectory,
separate, separate --teams and separate --simulate plots (and the --teams and --simulate
animations), matplotlib for the others (tow, explore, the batch summary)."""
