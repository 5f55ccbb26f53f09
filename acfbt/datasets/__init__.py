"""Perception datasets rendered from the simulated world: the one layer that needs both the
tasks (scenes, ground truth) and perception (storage, the training targets)."""
