"""One matplotlib renderer per result kind (used by the CLI alone)."""
