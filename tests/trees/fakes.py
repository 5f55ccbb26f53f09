"""Fake skills for tree tests (no simulator); the fake episode is ``acfbt.skills.testing``'s."""

from __future__ import annotations

from typing import Any, ClassVar

import py_trees
from pydantic import Field

from acfbt.skills.api import Ref, Skill, SkillParams
from acfbt.skills.registry import register_skill
from acfbt.skills.testing import DT, FakeEnv, FakeEpisode  # noqa: F401  (the public fakes)
from acfbt.skills.world_model import ObjectRef


class Timed(Skill):
    """Runs for ``ticks`` ticks (advancing the clock one control step each), then succeeds."""

    ticks: ClassVar[int] = 1
    log: ClassVar[list[tuple[str, str]]] = []

    def initialise(self) -> None:
        self.count = 0
        self.feedback_message = "started"

    def step(self) -> None:
        env = self.context.env
        env.sim_time = round(env.sim_time + DT, 9)

    def update(self) -> py_trees.common.Status:
        self.step()
        self.count += 1
        if self.count < self.ticks:
            return self.running(f"step {self.count}/{self.ticks}")
        return self.done()

    def done(self) -> py_trees.common.Status:
        return self.succeed(f"{self.skill_name} done")

    def terminate(self, new_status: py_trees.common.Status) -> None:
        Timed.log.append((self.name, new_status.name))


class NoParams(SkillParams):
    pass


class SelectParams(SkillParams):
    category: str
    as_: str = Field(alias="as")


class GraspParams(SkillParams):
    object: Ref


class LiftParams(SkillParams):
    height: float = Field(0.1, gt=0, le=0.5)


class PourParams(SkillParams):
    into: Ref


class StirParams(SkillParams):
    in_: Ref = Field(alias="in")
    strokes: int = Field(3, ge=1)


class WaitParams(SkillParams):
    label: str = "waiting"


class FailParams(SkillParams):
    times: int = Field(1, ge=1)


class ChangeParams(SkillParams):
    key: str
    value: Any = None
    after: int = Field(1, ge=1)


def register_fakes() -> None:
    """Register the fake skills in the current (isolated) registry."""

    @register_skill("detect", source="tests")
    class Detect(Timed):
        summary = "fake detection"
        Params = NoParams

    @register_skill("select", source="tests")
    class Select(Timed):
        summary = "fake select: writes a reference"
        Params = SelectParams
        output_fields = ("as_",)

        def done(self):
            category = self.arg("category")
            self.ports.write(self.params.as_, ObjectRef(f"{category}_0", category))
            return self.succeed(f"selected {category}")

    @register_skill("grasp", source="tests")
    class Grasp(Timed):
        summary = "fake grasp"
        Params = GraspParams
        ticks = 2

        def done(self):
            return self.succeed(f"grasped {self.arg('object')}")

    @register_skill("lift", source="tests")
    class Lift(Timed):
        summary = "fake lift"
        Params = LiftParams

    @register_skill("pour", source="tests")
    class Pour(Timed):
        summary = "fake pour"
        Params = PourParams
        ticks = 3

        def done(self):
            return self.succeed(f"poured into {self.arg('into')}")

    @register_skill("stir", source="tests")
    class Stir(Timed):
        summary = "fake stir"
        Params = StirParams

        def done(self):
            return self.succeed(f"stirred {self.arg('in_')} x{self.params.strokes}")

    @register_skill("place", source="tests")
    class Place(Timed):
        summary = "fake place"
        Params = NoParams

    @register_skill("release", source="tests")
    class Release(Timed):
        summary = "fake release"
        Params = NoParams

    @register_skill("wait", source="tests")
    class Wait(Timed):
        """Runs forever (until halted)."""

        summary = "fake: runs until halted"
        Params = WaitParams
        ticks = 10**9

    @register_skill("fail", source="tests")
    class Fail(Timed):
        """Fails its first ``times`` runs, then succeeds (counts across runs)."""

        summary = "fake: fails N times"
        Params = FailParams

        def done(self):
            self.runs = getattr(self, "runs", 0) + 1
            if self.runs <= self.params.times:
                return self.fail(f"failed run {self.runs}")
            return self.succeed("finally")

    @register_skill("world_change", source="tests")
    class WorldChange(Timed):
        """The world changing while the tree runs: writes ``value`` under ``key`` at its
        ``after``-th tick, then keeps running (until halted)."""

        summary = "fake: writes a key after N ticks, runs on"
        Params = ChangeParams
        ticks = 10**9

        def update(self):
            status = super().update()
            if self.count == self.params.after:
                self.ports.write(self.params.key, self.params.value)
                return self.running(f"{self.params.key} = {self.params.value!r}")
            return status

    @register_skill("idle", source="tests")
    class Idle(Skill):
        """Succeeds at once without a control step (the executor then idles one step)."""

        summary = "fake: no control step"
        Params = NoParams

        def update(self):
            return self.succeed("nothing to do")
