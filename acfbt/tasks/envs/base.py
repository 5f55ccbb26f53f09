"""The ACF tabletop world: a Panda at ManiSkill's table with procedural ACF objects,
liquid particles, two RGB-D cameras and a human-view camera.

Tasks subclass ``ACFTableEnv`` and declare their objects as ``roles`` (plus distractors);
each reset rebuilds the scene from the episode seed (``reconfiguration_freq=1``), so the
same seed gives the same objects, shapes, colours and placements.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sapien
import torch
from mani_skill.envs.sapien_env import BaseEnv
from mani_skill.utils import common, sapien_utils
from mani_skill.utils.scene_builder.table import TableSceneBuilder
from mani_skill.utils.structs.types import SceneConfig, SimConfig

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.observation import CameraFrame, PartLabel
from acfbt.core.robot import PANDA_READY_QPOS, ROBOT_BASE
from acfbt.tasks.brdf_lut import give_table
from acfbt.tasks.cameras import GL_TO_CV, HUMAN_CAMERA, RGBD_CAMERAS, CameraRig
from acfbt.tasks.geometry import pose_matrix, yaw_quat
from acfbt.tasks.layout import Footprint, PlacementError, Workspace, clutter_spec, place_footprints
from acfbt.tasks.liquid import (
    LiquidSpec,
    build_particles,
    fill_positions,
    inside_mask,
    spilled_mask,
)
from acfbt.tasks.objects import FAMILIES, ObjectModel, get_family

OBJECT_FRICTION = 1.0
WALL_FRICTION = 0.05
"""Container walls: PhysX averages frictions, so low-friction particles flow only off
low-friction walls (the Panda's fingers, at 2.0, still grip them)."""
MAX_EPISODE_STEPS = 100000
"""ManiSkill's step limit for every ACF env: episodes end by the tree's simulated-time limit."""
REACH = Workspace(x=(-0.14, 0.10), y=(-0.22, 0.22))
"""Where task objects (not distractors) are placed: comfortably inside the Panda's reach."""


@dataclass(frozen=True)
class Role:
    """One task object: a role name, the categories it may be (or a mesh file with its ACF
    sidecar), an optional yaw range, region and shape split."""

    name: str
    categories: tuple[str, ...]
    yaw: tuple[float, float] = (-np.pi, np.pi)
    region: Workspace = REACH
    split: str | None = None
    mesh: tuple[str, str, float, str | None] | None = None
    """(mesh file, ACF sidecar, scale, committed convex parts or None) of a mesh object."""
    colors: tuple[tuple[str, tuple[float, float, float]], ...] | None = None
    """Its own colours per part (a YCB object's); None: a random colour."""
    alternatives: tuple[tuple[tuple[str, str, float, str | None], tuple | None], ...] = ()
    """Other (mesh, colors) it may be drawn as, one of all with equal chance
    (``ycb: [025_mug, 006_mustard_bottle]``)."""

    def build(self, rng: np.random.Generator, split: str) -> ObjectModel:
        """This episode's model: a mesh object (one drawn when it has alternatives), or a
        category drawn and a shape sampled."""
        if self.mesh is not None:
            from acfbt.tasks.objects.mesh import load_mesh_object

            mesh, colors = self.mesh, self.colors
            if self.alternatives:
                choices = ((self.mesh, self.colors), *self.alternatives)
                mesh, colors = choices[int(rng.integers(len(choices)))]
            model = load_mesh_object(*mesh)
            model.colors = colors
            return model
        category = self.categories[int(rng.integers(len(self.categories)))]
        family = get_family(category)
        return family.build(family.sample(rng, self.split or split))


@dataclass
class PlacedObject:
    """An object of the planned scene."""

    name: str
    role: str | None
    model: ObjectModel
    xy: np.ndarray
    yaw: float
    color: tuple[float, float, float]
    actor: object = None
    rest_z: float = 0.002

    @property
    def category(self) -> str:
        return self.model.category


@dataclass
class ScenePlan:
    objects: list[PlacedObject]
    liquids: list[LiquidSpec] = field(default_factory=list)


def footprint(model: ObjectModel) -> Footprint:
    """The table-plane bounding box of a model in its own frame."""
    low, high = model.kit.aabb()
    return Footprint(offset=tuple((low[:2] + high[:2]) / 2), half=tuple((high[:2] - low[:2]) / 2))


def _category(kind: str) -> str:
    """The category of a distractor pool entry: a family name, or ``ycb:ID``."""
    if kind.startswith("ycb:"):
        from acfbt.tasks.objects.ycb import ycb_category

        return ycb_category(kind[4:])
    return kind


def _distractor(kind: str, rng: np.random.Generator, split: str):
    """The model of a distractor drawn as ``kind`` (a family or ``ycb:ID``): a family's
    shape is sampled; a YCB object is its scan, in its own colours."""
    if kind.startswith("ycb:"):
        from acfbt.tasks.objects.ycb import distractor_model

        return distractor_model(kind[4:])
    family = get_family(kind)
    return family.build(family.sample(rng, split))


def _part_colors(color) -> dict[str, tuple[float, float, float]]:
    """An object's part colours from its one random colour (handles a little darker)."""
    return {
        "container": color,
        "handle": tuple(np.clip(np.array(color) * 0.8, 0, 1)),
        "stir": color,
        "scoop": tuple(np.clip(np.array(color) * 0.85 + 0.1, 0, 1)),
        "body": color,
    }


def _own_colors(colors) -> dict[str, tuple[float, float, float]]:
    """An object's own part colours; a part it does not name takes its ``body`` colour (or
    the first it names)."""
    own = dict(colors)
    fallback = own.get("body", next(iter(own.values())))
    return {part: own.get(part, fallback) for part in _part_colors(fallback)}


def _color(rng: np.random.Generator) -> tuple[float, float, float]:
    hue = rng.uniform(0, 1)
    sat, val = rng.uniform(0.45, 0.9), rng.uniform(0.55, 0.95)
    import colorsys

    return tuple(float(c) for c in colorsys.hsv_to_rgb(hue, sat, val))


def _render_shapes(actor) -> list:
    """The render shapes of a (single-scene) ManiSkill actor."""
    body = actor._objs[0].find_component_by_type(sapien.render.RenderBodyComponent)
    return list(body.render_shapes)


def _paint(shape, material, parts=None) -> None:
    """Give a render shape (or the listed parts of a mesh shape) a drawn material."""
    if parts is None:
        parts = shape.parts if hasattr(shape, "parts") else [shape]
    for part in parts:
        m = part.material
        m.base_color = [*material.color, 1.0]
        m.metallic = material.metallic
        m.roughness = material.roughness
        m.base_color_texture = (
            None
            if material.texture is None
            else sapien.render.RenderTexture2D(material.texture, "R8G8B8A8Unorm")
        )


def _quat_x_to(direction: np.ndarray) -> list[float]:
    """A (w, x, y, z) rotation taking +x onto ``direction`` (a light shines along its +x)."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    axis = np.cross([1.0, 0.0, 0.0], d)
    s, c = np.linalg.norm(axis), d[0]
    if s < 1e-9:
        return [1.0, 0.0, 0.0, 0.0] if c > 0 else [0.0, 0.0, 0.0, 1.0]
    half = np.arctan2(s, c) / 2
    return [float(np.cos(half)), *(np.sin(half) * axis / s).tolist()]


class ACFTableEnv(BaseEnv):
    """Base of the ACF tasks (see each task's docstring for randomisations and success)."""

    SUPPORTED_ROBOTS = ["panda"]
    roles: tuple[Role, ...] = ()
    distractor_categories: tuple[str, ...] = tuple(FAMILIES)
    default_distractors: dict[str, tuple[int, int]] = {"uncluttered": (1, 2), "cluttered": (3, 5)}
    fills: dict[str, tuple[int, tuple[float, float, float]]] = {}
    """Object name -> (particles spawned in it at reset, their colour)."""

    def __init__(
        self,
        *args,
        clutter: str = "uncluttered",
        split: str = "train",
        num_distractors: int | None = None,
        num_particles: int | None = None,
        particle_contact_offset: float | None = None,
        camera_width: int = 320,
        camera_height: int = 240,
        robot_uids: str = "panda",
        evaluate_every_step: bool = True,
        **kwargs,
    ) -> None:
        clutter_spec(clutter)  # validates the level
        self.evaluate_every_step = evaluate_every_step
        if split not in ("train", "novel"):
            raise ValueError(f"unknown shape split {split!r}; expected 'train' or 'novel'")
        self.clutter = clutter
        self.split = split
        self.num_distractors = num_distractors
        self.num_particles = num_particles
        """Overrides every fill's particle count when set."""
        self.particle_contact_offset = particle_contact_offset
        """The particles' PhysX contact offset (m); None keeps the scene's (0.02)."""
        self.rig = CameraRig(width=camera_width, height=camera_height)
        self.plan: ScenePlan | None = None
        self.particles: dict[str, list] = {}
        self._camera_jitter = np.zeros((2, 3))
        kwargs.setdefault("control_mode", "pd_joint_pos")
        kwargs.setdefault("obs_mode", "none")
        kwargs.setdefault("sim_backend", "cpu")
        kwargs.setdefault("render_backend", "cpu")
        kwargs.setdefault("reward_mode", "none")
        kwargs["reconfiguration_freq"] = 1
        super().__init__(*args, robot_uids=robot_uids, **kwargs)

    # --- ManiSkill configuration hooks ---------------------------------------------------
    pcm: bool = True
    """PhysX's persistent contact manifolds (a task's ``physics: {pcm: false}`` turns them off)."""
    particle_max_depenetration_velocity: float | None = None
    """The particles' PhysX max depenetration velocity in m/s (a task's ``physics:``); None
    keeps PhysX's."""

    @property
    def _default_sim_config(self):
        return SimConfig(
            sim_freq=200, control_freq=20, scene_config=SceneConfig(enable_pcm=self.pcm)
        )

    @property
    def _default_sensor_configs(self):
        return self.rig.sensor_configs(self._camera_jitter)

    @property
    def _default_human_render_camera_configs(self):
        return self.rig.human_config()

    def _load_agent(self, options: dict):
        super()._load_agent(options, sapien.Pose(p=list(ROBOT_BASE)))

    def _setup_sensors(self, options: dict):
        super()._setup_sensors(options)
        give_table(self.scene)  # else the first picture spends ~5 s generating SAPIEN's own

    # --- scene ---------------------------------------------------------------------------
    @property
    def episode_seed(self) -> int:
        return int(self._episode_seed[0]) if self._episode_seed is not None else 0

    def plan_scene(self, rng: np.random.Generator) -> ScenePlan:
        """Sample the task objects, distractors, colours, poses and liquids of one episode."""
        objects: list[PlacedObject] = []
        regions: dict[int, Workspace] = {}
        yaw_ranges: list[tuple[float, float]] = []
        for role in self.roles:
            model = role.build(rng, self.split)
            regions[len(objects)] = role.region
            objects.append(PlacedObject(role.name, role.name, model, np.zeros(2), 0.0, _color(rng)))
            yaw_ranges.append(role.yaw)
        lo, hi = self.default_distractors[self.clutter]
        explicit = self.num_distractors is not None
        n = self.num_distractors if explicit else int(rng.integers(lo, hi + 1))
        used = {o.category for o in objects}
        pool = [c for c in self.distractor_categories if _category(c) not in used] or list(
            self.distractor_categories
        )
        for i in range(n):
            kind = pool[int(rng.integers(len(pool)))]
            model = self.distractor_model(kind, rng)
            objects.append(
                PlacedObject(f"distractor_{i}", None, model, np.zeros(2), 0.0, _color(rng))
            )
            yaw_ranges.append((-np.pi, np.pi))
        for obj, yaw_range in zip(objects, yaw_ranges):
            obj.yaw = float(rng.uniform(*yaw_range))
        attempts = 0
        while True:
            try:
                centres = place_footprints(
                    [footprint(o.model) for o in objects],
                    [o.yaw for o in objects],
                    rng,
                    self.clutter,
                    regions=regions,
                )
                break
            except PlacementError:
                # a randomly sized clutter that does not fit loses a distractor; the task's own
                # objects get new yaws (a few times); an explicit request that does not fit fails
                attempts += 1
                if not explicit and len(objects) > len(self.roles):
                    objects.pop()
                elif attempts < 10 and not explicit:
                    for obj, yaw_range in zip(objects, yaw_ranges):
                        obj.yaw = float(rng.uniform(*yaw_range))
                else:
                    raise
        for obj, xy in zip(objects, centres):
            obj.xy = xy
        liquids = []
        for name, (count, color) in self.fills.items():
            count = count if self.num_particles is None else self.num_particles
            if count > 0:
                liquids.append(LiquidSpec(name, count, color))
        return ScenePlan(objects, liquids)

    def distractor_model(self, kind: str, rng: np.random.Generator) -> ObjectModel:
        """The model of a distractor drawn as ``kind`` (a family or ``ycb:ID``)."""
        return _distractor(kind, rng, self.split)

    def _load_scene(self, options: dict):
        self.table_scene = TableSceneBuilder(self, robot_init_qpos_noise=0.02)
        self.table_scene.build()
        rng = np.random.default_rng(self.episode_seed)
        self.plan = self.plan_scene(rng)
        self._appearance_rng = rng
        material = sapien.physx.PhysxMaterial(OBJECT_FRICTION, OBJECT_FRICTION, 0.0)
        walls = sapien.physx.PhysxMaterial(WALL_FRICTION, WALL_FRICTION, 0.0)
        for obj in self.plan.objects:
            builder = self.scene.create_actor_builder()
            kit = obj.model.kit
            kit.physical = material
            kit.slippery = walls
            own = obj.model.colors
            kit.colors = _own_colors(own) if own else _part_colors(obj.color)
            kit.apply(builder)
            builder.set_initial_pose(self._object_pose(obj))
            obj.actor = builder.build(name=obj.name)
        self.particles = {}
        for spec in self.plan.liquids:
            self.particles[spec.container] = build_particles(
                self.scene,
                spec,
                f"liquid_{spec.container}",
                self.particle_contact_offset,
                self.particle_max_depenetration_velocity,
            )
        self._map_segmentation()

    def _object_pose(self, obj: PlacedObject) -> sapien.Pose:
        return sapien.Pose(p=[float(obj.xy[0]), float(obj.xy[1]), obj.rest_z], q=yaw_quat(obj.yaw))

    def _map_segmentation(self) -> None:
        """Per render-shape segmentation id -> (object, part); per actor id -> object."""
        self.part_ids: dict[int, PartLabel] = {}
        self.object_ids: dict[int, str] = {}
        self.robot_ids = np.array(
            [link._objs[0].entity.per_scene_id for link in self.agent.robot.links], dtype=np.int64
        )
        for obj in self.plan.objects:
            entity = obj.actor._objs[0]
            self.object_ids[entity.per_scene_id] = obj.name
            body = entity.find_component_by_type(sapien.render.RenderBodyComponent)
            for shape in body.render_shapes:
                part = shape.name.split("#")[0]
                if part in ("container", "handle", "stir", "scoop"):
                    self.part_ids[shape.per_scene_id] = PartLabel(obj.name, obj.category, part)

    def _initialize_episode(self, env_idx: torch.Tensor, options: dict):
        self.table_scene.initialize(env_idx)
        ready = np.concatenate([PANDA_READY_QPOS, [0.04, 0.04]])  # fingers open
        self.agent.reset(torch.tensor(ready, dtype=torch.float32)[None])
        rng = np.random.default_rng(self.episode_seed + 7919)
        for obj in self.plan.objects:
            obj.actor.set_pose(self._object_pose(obj))
        self.initial_inside: dict[str, int] = {}
        for spec in self.plan.liquids:
            container = self.object(spec.container)
            local = fill_positions(container.model.cavity, spec.count, spec.radius, rng)
            world = (
                local @ pose_matrix(self._object_pose(container))[:3, :3].T
                + pose_matrix(self._object_pose(container))[:3, 3]
            )
            for actor, p in zip(self.particles[spec.container], world):
                actor.set_pose(sapien.Pose(p=p.astype(np.float32)))
                actor.set_linear_velocity(torch.zeros(3))
                actor.set_angular_velocity(torch.zeros(3))
        self.reset_trackers()

    # --- state queries -------------------------------------------------------------------
    @property
    def sim_time(self) -> float:
        return float(self.elapsed_steps[0]) * self.control_timestep

    def object(self, name: str) -> PlacedObject:
        for obj in self.plan.objects:
            if obj.name == name:
                return obj
        raise KeyError(
            f"no object named {name!r} in the scene; have: {', '.join(o.name for o in self.plan.objects)}"
        )

    def role_object(self, role: str) -> PlacedObject:
        return self.object(role)

    def object_pose(self, name: str) -> np.ndarray:
        """4x4 world pose of an object's frame."""
        return pose_matrix(self.object(name).actor.pose.sp)

    def object_acfs(self, obj: PlacedObject) -> ObjectACFs:
        world = pose_matrix(obj.actor.pose.sp)
        parts = {
            name: ACF(
                name, world[:3, :3] @ frame.keypoint + world[:3, 3], world[:3, :3] @ frame.axis
            )
            for name, frame in obj.model.parts.items()
        }
        return ObjectACFs(obj.name, obj.category, parts)

    def ground_truth_acfs(self) -> list[ObjectACFs]:
        """World-frame ACFs of every object (for the oracle estimator)."""
        return [self.object_acfs(o) for o in self.plan.objects]

    def ground_truth_parts(self) -> list[dict]:
        """World-frame ground truth per part, with axis endpoints and the linked part."""
        rows = []
        for obj in self.plan.objects:
            world = pose_matrix(obj.actor.pose.sp)

            def to_w(v, world=world):
                return (world[:3, :3] @ v + world[:3, 3]).tolist()

            for name, frame in obj.model.parts.items():
                rows.append(
                    {
                        "object_id": obj.name,
                        "category": obj.category,
                        "part": name,
                        "keypoint": to_w(frame.keypoint),
                        "endpoints": [to_w(frame.endpoints[0]), to_w(frame.endpoints[1])],
                        "axis": (world[:3, :3] @ frame.axis).tolist(),
                        "linked_object_part": obj.model.linked.get(name),
                    }
                )
        return rows

    def particle_positions(self, container: str) -> np.ndarray:
        actors = self.particles.get(container, [])
        if not actors:
            return np.zeros((0, 3))
        return np.stack([a.pose.sp.p for a in actors]).astype(np.float64)

    def in_cavity(self, container: str, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Per world point: inside ``container``'s cavity, up to ``margin`` above its rim
        (all False for an object without a cavity)."""
        cavity = self.object(container).model.cavity
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if cavity is None or len(points) == 0:
            return np.zeros(len(points), dtype=bool)
        return inside_mask(points, self.object_pose(container), cavity, margin=margin)

    def on_table(self, points: np.ndarray) -> np.ndarray:
        """Per world point: lying on the table inside no container (spilled)."""
        inside = np.zeros(len(points), dtype=bool)
        for obj in self.plan.objects:
            inside |= self.in_cavity(obj.name, points)
        return spilled_mask(points, inside)

    def grasped(self, names: list[str]) -> list[str]:
        """Those of the objects ``names`` that both fingers grasp, as ManiSkill's
        ``Panda.is_grasping`` decides (at least 0.5 N from each finger, pushing within 85 deg
        of its opening direction), from one pass over the scene's contacts instead of two
        per object: a filled scene has hundreds of contacts, most of them the particles'."""
        agent = self.agent
        fingers = [agent.finger1_link, agent.finger2_link]
        entities = [link._bodies[0].entity for link in fingers]
        contacts = [
            c
            for c in self.scene.px.get_contacts()
            if c.bodies[0].entity in entities or c.bodies[1].entity in entities
        ]
        # the fingers' opening directions, as is_grasping takes them
        opening = [
            fingers[0].pose.to_transformation_matrix()[..., :3, 1],
            -fingers[1].pose.to_transformation_matrix()[..., :3, 1],
        ]
        out = []
        for name in names:
            target = self.object(name).actor._bodies[0].entity
            ok = True
            for entity, direction in zip(entities, opening):
                impulse = sapien_utils.get_pairwise_contact_impulse(contacts, entity, target)
                force = common.to_tensor(impulse)[None, :] / self.scene.px.timestep
                magnitude = torch.linalg.norm(force, axis=1)
                angle = common.compute_angle_between(direction, force)
                ok = ok and bool(torch.logical_and(magnitude >= 0.5, torch.rad2deg(angle) <= 85)[0])
            if ok:
                out.append(name)
        return out

    def liquid_in_hand(self) -> int | None:
        """Particles (of any liquid) inside the cavity of the container the gripper grasps,
        None when it grasps none: the stand-in for a wrist load cell, which a pour reads to
        tell when the flow has stopped."""
        containers = [o.name for o in self.plan.objects if o.model.cavity is not None]
        held = [self.object(name) for name in self.grasped(containers)]
        if not held:
            return None
        points = [self.particle_positions(source) for source in self.particles]
        points = np.concatenate(points) if points else np.zeros((0, 3))
        return int(sum(self.in_cavity(o.name, points).sum() for o in held))

    def liquid_report(self, source: str) -> dict[str, int]:
        """Where the liquid that started in ``source`` is now: in each container, spilled."""
        points = self.particle_positions(source)
        report = {"total": len(points)}
        for obj in self.plan.objects:
            if obj.model.cavity is not None:
                report[obj.name] = int(self.in_cavity(obj.name, points).sum())
        report["spilled"] = int(self.on_table(points).sum())
        return report

    # --- cameras -------------------------------------------------------------------------
    def randomize_appearance(self, rng: np.random.Generator, appearance: str = "plain") -> None:
        """Domain randomisation for datasets (``acfbt.tasks.appearance``): ``plain`` varies
        the lights' intensity; ``randomized`` also draws every object's materials apart
        from its category, the table's look, the lights' colour and direction, the ambient
        light and the cameras' poses."""
        from acfbt.tasks import appearance as look

        if appearance not in look.APPEARANCES:
            raise ValueError(
                f"unknown appearance {appearance!r}; expected one of: {', '.join(look.APPEARANCES)}"
            )
        if appearance == "plain":
            for light in self.scene.sub_scenes[0].entities:
                for comp in light.components:
                    if isinstance(comp, sapien.render.RenderDirectionalLightComponent):
                        comp.color = np.clip(rng.uniform(0.6, 1.4) * np.ones(3), 0, 3).tolist()
                    if isinstance(comp, sapien.render.RenderPointLightComponent):
                        comp.color = np.clip(rng.uniform(0.5, 1.5) * np.ones(3), 0, 3).tolist()
            return
        for obj in self.plan.objects:
            shapes = _render_shapes(obj.actor)
            parts = sorted({s.name.split("#")[0] for s in shapes})
            materials = look.object_materials(rng, parts)
            for shape in shapes:
                _paint(shape, materials[shape.name.split("#")[0]])
        kind, table = look.table_material(rng)
        if kind != "wood":  # the wood keeps its own texture (a texture hides base_color)
            top = _render_shapes(self.table_scene.table)[0]
            _paint(top, table, parts=top.parts[:1])
        for entity in self.scene.sub_scenes[0].entities:
            for comp in entity.components:
                if isinstance(comp, sapien.render.RenderDirectionalLightComponent):
                    comp.color = look.light_color(rng)
                    entity.set_pose(sapien.Pose(q=_quat_x_to(look.light_direction(rng))))
        ambient = rng.uniform(0.1, 0.5)
        self.scene.sub_scenes[0].render_system.ambient_light = [ambient] * 3
        jitter = look.CAMERA_JITTER
        for name, eye in zip(RGBD_CAMERAS, (self.rig.left_eye, self.rig.right_eye)):
            pose = sapien_utils.look_at(
                eye=np.asarray(eye) + rng.uniform(-jitter, jitter, 3),
                target=np.asarray(self.rig.target) + rng.uniform(-jitter, jitter, 3),
            )
            self.scene.sensors[name].camera.set_local_pose(pose.sp)

    def observe(self, cameras: tuple[str, ...] = RGBD_CAMERAS) -> dict[str, CameraFrame]:
        """Render the RGB-D cameras now (rendering happens only when asked)."""
        self.capture(cameras)
        return self.frames(self.pictures(cameras))

    def capture(self, cameras: tuple[str, ...] = RGBD_CAMERAS) -> None:
        """Start rendering ``cameras`` from the scene as it is now. Lavapipe renders in its
        own threads: :meth:`pictures` collects the result (and waits for what is left)."""
        self.scene.update_render(update_sensors=True, update_human_render_cameras=False)
        for name in cameras:
            self.scene.sensors[name].capture()

    def pictures(self, cameras: tuple[str, ...] = RGBD_CAMERAS) -> dict[str, tuple]:
        """The captured cameras' colour, position and segmentation textures and camera
        parameters: the renderer's part of a frame, for :meth:`frames`."""
        out = {}
        for name in cameras:
            sensor = self.scene.sensors[name]
            textures = sensor.camera.get_picture(["Color", "Position", "Segmentation"])
            out[name] = (*textures, sensor.get_params())
        return out

    def frames(self, pictures: dict[str, tuple]) -> dict[str, CameraFrame]:
        """Camera frames from :meth:`pictures`: conversions that need no renderer (they may
        run in a skill's worker thread)."""
        frames = {}
        for name, (color, position, seg, params) in pictures.items():
            rgb = (color[0, ..., :3].clamp(0, 1) * 255).to(torch.uint8).numpy()
            depth = (-position[0, ..., 2]).numpy().astype(np.float32)
            depth[position[0, ..., 3].numpy() >= 1] = 0.0  # w >= 1 marks the far plane / no hit
            seg = seg[0].numpy().astype(np.int64)
            shape_ids, actor_ids = seg[..., 0], seg[..., 1]
            part_seg = np.zeros(shape_ids.shape, np.int32)
            for sid in self.part_ids:
                part_seg[shape_ids == sid] = sid
            object_seg = np.zeros(actor_ids.shape, np.int32)
            for aid in self.object_ids:
                object_seg[actor_ids == aid] = aid
            robot_mask = np.isin(actor_ids, self.robot_ids)
            cam2world = params["cam2world_gl"][0].numpy().astype(np.float64) @ GL_TO_CV
            frames[name] = CameraFrame(
                name,
                rgb,
                depth,
                part_seg,
                object_seg,
                params["intrinsic_cv"][0].numpy().astype(np.float64),
                cam2world,
                part_labels={k: v for k, v in self.part_ids.items() if (part_seg == k).any()},
                object_labels=dict(self.object_ids),
                robot_mask=robot_mask,
            )
        return frames

    def render_human(self) -> np.ndarray:
        """An RGB frame of the human-view camera (for videos)."""
        self.scene.update_render(update_sensors=False, update_human_render_cameras=True)
        cam = self.scene.human_render_cameras[HUMAN_CAMERA]
        cam.capture()
        color = cam.camera.get_picture(["Color"])[0][0, ..., :3]
        if color.dtype == torch.uint8:  # the minimal shader writes 8-bit colour
            return color.numpy().copy()
        return (color.clamp(0, 1) * 255).to(torch.uint8).numpy()

    def human_camera_model(self) -> tuple[np.ndarray, np.ndarray]:
        """Intrinsics (3x3) and OpenCV cam-to-world pose (4x4) of the human-view camera."""
        camera = self.scene.human_render_cameras[HUMAN_CAMERA].camera
        intrinsics = camera.get_intrinsic_matrix()[0].numpy().astype(np.float64)
        cam2world = camera.get_model_matrix()[0].numpy().astype(np.float64) @ GL_TO_CV
        return intrinsics, cam2world

    # --- evaluation ----------------------------------------------------------------------
    def reset_trackers(self) -> None:
        """Per-episode state of the goal (overridden by tasks)."""

    def _after_control_step(self):
        super()._after_control_step()
        self.track()

    def track(self) -> None:
        """Update the goal's per-step state (overridden by tasks)."""

    def goal_value(self):
        """The goal's :class:`acfbt.tasks.predicate.Value` now (None: this scene has no goal)."""
        return None

    def evaluate(self) -> dict:
        """ManiSkill's per-step ``info["success"]``; with ``evaluate_every_step=False`` none
        (the goal is then asked once, at the end: counting particles in the containers
        every control step cost a fifth of a drink-serving episode's wall time)."""
        if not self.evaluate_every_step or self.plan is None or not hasattr(self, "initial_inside"):
            return {}
        value = self.goal_value()
        return {"success": torch.tensor([bool(value is not None and value.ok)])}
