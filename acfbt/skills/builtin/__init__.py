"""Built-in affordance skills; importing this package registers them."""

from acfbt.skills.builtin import arm, grasp, perceive, pour, stir  # noqa: F401
