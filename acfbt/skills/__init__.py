"""Skills: the skill and condition API and registries, built-in affordance skills and
conditions, grasp construction, motion.

The names below are the public API a plugin may use; acfbt keeps them (docs/plugins.md).
They are imported on first use, so ``import acfbt.skills`` stays cheap.
"""

from __future__ import annotations

from acfbt.core.lazy import lazy_attributes

_PUBLIC = {
    "Skill": "acfbt.skills.api",
    "SkillParams": "acfbt.skills.api",
    "Ref": "acfbt.skills.api",
    "Ports": "acfbt.skills.api",
    "ref_key": "acfbt.skills.api",
    "strategies": "acfbt.skills.api",
    "register_skill": "acfbt.skills.registry",
    "Condition": "acfbt.skills.condition",
    "register_condition": "acfbt.skills.condition",
    "ScriptedSkill": "acfbt.skills.scripted",
    "Phase": "acfbt.skills.scripted",
    "SkillFailure": "acfbt.skills.scripted",
    "planned": "acfbt.skills.scripted",
    "gripping": "acfbt.skills.scripted",
    "summarise_reasons": "acfbt.skills.scripted",
    "SkillContext": "acfbt.skills.context",
    "Robot": "acfbt.skills.context",
    "WorldModel": "acfbt.skills.world_model",
    "ObjectRef": "acfbt.skills.world_model",
    "Kinematics": "acfbt.skills.motion.kinematics",
    "STRAIGHT": "acfbt.skills.motion.planner",
    "STRAIGHT_OR_FREE": "acfbt.skills.motion.planner",
    "FREE": "acfbt.skills.motion.planner",
    "MovePlanner": "acfbt.skills.motion.planner",
    "move_planners": "acfbt.skills.motion.planner",
    "ik_chain": "acfbt.skills.motion.cartesian",
}
"""Public name -> the module that defines it."""

__all__ = sorted(_PUBLIC)


__getattr__ = lazy_attributes(__name__, _PUBLIC)
