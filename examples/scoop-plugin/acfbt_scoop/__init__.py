"""acfbt-scoop: an example acfbt plugin adding the paper's ``scoop`` action."""

from acfbt_scoop.skill import Scoop, ScoopParams

__all__ = ["Scoop", "ScoopParams"]
