"""Skills: the skill API and registry, built-in affordance skills, grasp construction, motion."""
