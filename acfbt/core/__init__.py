"""The core layer: the ACF types and their vocabulary, camera frames and observations, the
robot's constants. It imports nothing else of acfbt and nothing heavier than numpy, so
every layer may use it and validating a tree never loads a simulator."""
