"""One renderer per result kind (used by the CLI alone): Pillow for the classes, plan-trajectory,
separate, separate --teams, separate --simulate, tow and explore plots (and the --teams,
--simulate and explore animations), matplotlib for the batch summary."""
