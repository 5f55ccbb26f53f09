"""Tasks: procedural ACF objects, tabletop scenes, cameras, liquid, ManiSkill envs, evaluators."""
