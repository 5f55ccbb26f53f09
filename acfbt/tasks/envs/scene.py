"""``ACF-Scene-v1``: a tabletop of random ACF objects for perception datasets (no goal)."""

from __future__ import annotations

from mani_skill.utils.registration import register_env

from acfbt.tasks.envs.base import MAX_EPISODE_STEPS, ACFTableEnv, Role
from acfbt.tasks.layout import clutter_spec

ENV_ID = "ACF-Scene-v1"


@register_env(ENV_ID, max_episode_steps=MAX_EPISODE_STEPS)
class SceneEnv(ACFTableEnv):
    """**Scene:** random ACF objects on the table, for datasets; it has no goal.

    **Randomisations:** ``num_objects`` objects of any category (default 3-4 uncluttered,
    5-7 cluttered), or exactly the listed ``categories``; shapes from the train or novel
    split (``shapes="rich"``: most from ``acfbt.tasks.objects.rich``'s wider variants),
    colours, yaws, positions.
    """

    default_distractors = {"uncluttered": (3, 4), "cluttered": (5, 7)}

    def __init__(
        self,
        *args,
        num_objects: int | None = None,
        categories: list[str] | None = None,
        shapes: str = "paper",
        **kwargs,
    ):
        from acfbt.tasks.objects.rich import SHAPES

        if shapes not in SHAPES:
            raise ValueError(f"unknown shapes {shapes!r}; expected one of: {', '.join(SHAPES)}")
        self.shapes = shapes
        anywhere = clutter_spec(kwargs.get("clutter", "uncluttered")).workspace
        self.roles = tuple(
            Role(f"object_{i}", (c,), region=anywhere) for i, c in enumerate(categories or ())
        )
        if categories is not None and num_objects is None:
            num_objects = 0
        super().__init__(*args, num_distractors=num_objects, **kwargs)

    def distractor_model(self, kind, rng):
        """``shapes="rich"``: a family's object is drawn from the richer variants (most of
        the time); otherwise as every scene draws it."""
        if self.shapes == "rich" and not kind.startswith("ycb:"):
            from acfbt.tasks.objects.rich import rich_model

            return rich_model(kind, rng)
        return super().distractor_model(kind, rng)
