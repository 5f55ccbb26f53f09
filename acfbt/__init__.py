"""acfbt: Affordance Coordinate Frames perceived from RGB-D, executed as YAML behaviour trees."""

__version__ = "0.1.0"
