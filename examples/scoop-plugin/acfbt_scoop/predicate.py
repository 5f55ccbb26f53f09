"""The ``scooped`` goal predicate: liquid carried out of a container on a utensil's scoop."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from acfbt.tasks.predicate import ObjectRef, Predicate, SceneState, Value, default_object


class Scooped(Predicate):
    """At the end at least ``min_particles`` of ``from``'s particles rest on the utensil's
    scoop (within ``radius`` of its scoop keypoint) outside ``from``'s cavity: liquid was
    lifted out, not just stirred."""

    phrase = "{min_particles}+ particles scooped out of {from} on {with}'s scoop"

    class Params(Predicate.Params):
        from_: ObjectRef = Field(alias="from")
        with_: ObjectRef = Field(alias="with")
        min_particles: int = Field(1, ge=1)
        radius: float = Field(0.03, gt=0)

    @classmethod
    def complete(cls, params: dict, scene) -> dict:
        """``with`` defaults to the scene's one spoon or spatula."""
        return default_object(params, "with", scene, {"spoon", "spatula"})

    def value(self, state: SceneState) -> Value:
        points = state.particles(self.p.from_)
        scoop = state.acfs(self.p.with_).part("scoop").keypoint
        near = np.linalg.norm(points - scoop, axis=1) <= self.p.radius
        out = ~state.in_cavity(self.p.from_, points)
        count = int((near & out).sum())
        ok = count >= self.p.min_particles
        sign = ">=" if ok else "<"
        text = f"{count} particles on {self.p.with_}'s scoop out of {self.p.from_} {sign} {self.p.min_particles}"
        return self.result(ok, text, count)
