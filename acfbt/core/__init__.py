"""The core layer: what every other layer shares, importing nothing else of acfbt and
nothing heavier than numpy (so validating a tree never loads a simulator)."""
