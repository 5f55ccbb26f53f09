"""``acfbt new skill NAME`` / ``acfbt new condition NAME``: write a plugin package.

The package has a pyproject with the entry point, the node (a working template to edit),
a tree that uses it and a test that passes without the simulator (with the fakes of
``acfbt.skills.testing``). ``pip install -e DIR`` makes the node usable at once.
"""

from __future__ import annotations

import re
from pathlib import Path

from acfbt.errors import UserError

NAME_PATTERN = re.compile(r"^[a-z][a-z0-9_]*$")

PYPROJECT = """\
[build-system]
requires = ["setuptools>=68"]
build-backend = "setuptools.build_meta"

[project]
name = "acfbt-{dist}"
version = "0.1.0"
description = "acfbt plugin: the {name} {kind}"
readme = "README.md"
requires-python = ">=3.10"
dependencies = ["acfbt"]

# acfbt finds the {kind} through this entry point; its name is the node's name in YAML trees.
[project.entry-points."acfbt.{group}"]
{name} = "acfbt_{name}.{module}:{cls}"

[tool.setuptools]
packages = ["acfbt_{name}"]
"""

README = """\
# acfbt-{dist}

The `{name}` {kind} for acfbt trees, written by `acfbt new {kind} {name}`.

    pip install -e .          # offline: pip install -e . --no-build-isolation --no-deps
    acfbt skills              # lists {name} among the {kind}s, with source acfbt-{dist}
    acfbt validate {name}.yaml
    python -m pytest tests    # no simulator needed
    acfbt run {name}.yaml --seed 0

Edit `acfbt_{name}/{module}.py`; see acfbt's docs/plugins.md for the API it may use.
"""

SKILL = '''\
"""``{name}``: rise ``height`` metres straight up, hold ``hold_s`` seconds, come back down.

A template written by ``acfbt new skill {name}``: replace ``script()`` with your skill.
Every ``Params`` field is a YAML parameter and may be a ``"{{key}}"`` blackboard port.
"""

from __future__ import annotations

from pydantic import Field

from acfbt.skills.api import SkillParams
from acfbt.skills.motion.planner import STRAIGHT
from acfbt.skills.scripted import Phase, ScriptedSkill, gripping, planned


class {cls}Params(SkillParams):
    height: float = Field(default=0.12, gt=0.0, le=0.3, description="metres to rise")
    hold_s: float = Field(default=1.2, ge=0.0, le=10.0, description="seconds to hold there")


class {cls}(ScriptedSkill):
    """Rise ``height`` straight up, hold, and come back down; fails with the planner's
    reason where a straight move is not free."""

    summary = "rise `height` straight up, hold `hold_s` s, come back down"
    Params = {cls}Params

    def script(self) -> list[Phase]:
        robot = self.robot
        start = robot.tcp_pose()
        up = start.copy()
        up[2, 3] += self.params.height
        return [
            Phase("rise", planned(robot, up, "rise", planners=STRAIGHT)),
            Phase("hold", gripping(robot, robot.gripper, self.params.hold_s)),
            Phase("come back", planned(robot, start, "come back", planners=STRAIGHT)),
        ]
'''

SKILL_TEST = '''\
"""The {name} skill without the simulator (the fakes of ``acfbt.skills.testing``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from acfbt.skills.context import SkillContext
from acfbt.skills.testing import DictPorts, FakeRobot, tick_until_done
from acfbt.trees.loader import validate_file
from acfbt_{name}.skill import {cls}

TREE = Path(__file__).resolve().parents[1] / "{name}.yaml"


def make(robot: FakeRobot, **params) -> {cls}:
    context = SkillContext(env=robot.env, robot=robot)
    return {cls}(name="{name}", params=params, context=context, ports=DictPorts())


def test_it_rises_holds_and_comes_back():
    robot = FakeRobot()
    start = robot.tcp_pose()
    assert tick_until_done(make(robot, height=0.05, hold_s=0.5)) == Status.SUCCESS
    (first, up), (second, back) = robot.plans
    assert (first, second) == ("rise", "come back")
    assert up[2, 3] == pytest.approx(start[2, 3] + 0.05)
    np.testing.assert_allclose(back, start)
    assert robot.env.sim_time >= 0.5  # the hold took simulated time


def test_it_fails_with_the_reason_where_it_cannot_rise():
    skill = make(FakeRobot(unreachable=["rise"]))
    assert tick_until_done(skill) == Status.FAILURE
    assert "unreachable" in skill.feedback_message


def test_the_demo_tree_validates():
    assert validate_file(TREE) == []
'''

SKILL_TREE = """\
name: {name}_demo
description: grasp the mug by its handle, then {name} with it
task: ACF-GraspMug-v1
perception: oracle
tree:
  sequence:
    - detect: {{}}
    - select: {{category: mug, as: mug}}
    - grasp: {{object: "{{mug}}", part: handle}}
    - {name}: {{height: 0.12, hold_s: 1.2}}
"""

CONDITION = '''\
"""``{name}``: the gripper's TCP is at least ``height`` metres above the table.

A template written by ``acfbt new condition {name}``: replace ``check()`` with yours. A
condition answers in the tick it is ticked (SUCCESS or FAILURE, never RUNNING) from what
the robot can know: the world model, the gripper, the blackboard.
"""

from __future__ import annotations

from pydantic import Field

from acfbt.skills.api import SkillParams
from acfbt.skills.condition import Condition


class {cls}Params(SkillParams):
    height: float = Field(default=0.1, gt=0.0, description="metres above the table")


class {cls}(Condition):
    """The TCP is at least ``height`` above the table top."""

    summary = "the TCP is at least `height` above the table"
    Params = {cls}Params

    def check(self) -> tuple[bool, str]:
        robot = self.context.robot
        table = robot.table_top_z or 0.0
        above = float(robot.tcp_pose()[2, 3] - table)
        ok = above >= self.params.height
        return ok, f"TCP {{above * 100:.1f}} cm above the table"
'''

CONDITION_TEST = '''\
"""The {name} condition without the simulator (the fakes of ``acfbt.skills.testing``)."""

from __future__ import annotations

from pathlib import Path

from py_trees.common import Status

from acfbt.skills.context import SkillContext
from acfbt.skills.testing import DictPorts, FakeRobot
from acfbt.trees.loader import validate_file
from acfbt_{name}.condition import {cls}

TREE = Path(__file__).resolve().parents[1] / "{name}.yaml"


def check(robot: FakeRobot, **params) -> Status:
    node = {cls}(
        name="{name}",
        params=params,
        context=SkillContext(env=robot.env, robot=robot),
        ports=DictPorts(),
    )
    node.tick_once()
    return node.status


def test_it_answers_in_one_tick():
    robot = FakeRobot()  # the TCP rests 17 cm above the table
    assert check(robot, height=0.1) == Status.SUCCESS
    assert check(robot, height=0.2) == Status.FAILURE


def test_the_demo_tree_validates():
    assert validate_file(TREE) == []
'''

CONDITION_TREE = """\
name: {name}_demo
description: lift only while the gripper is below the height {name} asks for
task: ACF-GraspMug-v1
perception: oracle
tree:
  sequence:
    - detect: {{}}
    - select: {{category: mug, as: mug}}
    - grasp: {{object: "{{mug}}", part: handle}}
    - fallback:
        - {name}: {{height: 0.25}}
        - lift: {{height: 0.1}}
"""

KINDS = {
    "skill": ("skills", "skill", SKILL, SKILL_TEST, SKILL_TREE),
    "condition": ("conditions", "condition", CONDITION, CONDITION_TEST, CONDITION_TREE),
}


def write_plugin(kind: str, name: str, out: Path | None = None) -> Path:
    """Write the plugin package of a new ``kind`` ("skill" or "condition") named ``name``
    into ``out`` (default ``./acfbt-NAME``); returns its folder. Refuses to overwrite."""
    if kind not in KINDS:
        raise UserError(f"acfbt new: unknown kind {kind!r}; expected skill or condition")
    if not NAME_PATTERN.match(name):
        raise UserError(
            f"acfbt new {kind}: {name!r} is not a node name: lower case letters, digits and "
            "'_', starting with a letter (such as 'wipe_table')"
        )
    group, module, source, test, tree = KINDS[kind]
    dist = name.replace("_", "-")
    folder = Path(out) if out is not None else Path(f"acfbt-{dist}")
    if folder.exists() and any(folder.iterdir()):
        raise UserError(f"acfbt new {kind}: {folder} exists and is not empty; choose --out")
    cls = "".join(part.capitalize() for part in name.split("_"))
    fields = {"name": name, "dist": dist, "kind": kind, "group": group}
    fields |= {"module": module, "cls": cls}
    files = {
        "pyproject.toml": PYPROJECT,
        "README.md": README,
        f"acfbt_{name}/__init__.py": f'"""acfbt plugin: the {name} {kind}."""\n',
        f"acfbt_{name}/{module}.py": source,
        f"{name}.yaml": tree,
        f"tests/test_{name}.py": test,
    }
    for rel, template in files.items():
        path = folder / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(template.format(**fields), encoding="utf-8")
    return folder
