"""The kinematic IR codegen runs its algorithms on: one serial chain.

An `Arm` is the path of bodies from the world to the EE site's body, in
order, exactly as MuJoCo would compile the MJCF (all orientation forms,
angle units, default classes already resolved; quaternions normalised).
Everything off that path with its own joints (e.g. Jaco2 fingers) or without
(rigid decorations) is already lumped into its nearest chain body at its
reference pose (q = qpos0 = ref), so the IR is purely serial.

Conventions: lengths in m, angles in rad, quaternions [w x y z], rotation
matrices row-major 3x3 nested lists, vectors 3-tuples. A body's pose is given
relative to its chain parent (the world for the first body); joints are
applied in order, each about/along its axis through its anchor, both in the
body frame, displacement q - ref (MuJoCo's qpos - qpos0).

Other model sources (URDF, DH tables) do not build this IR; they convert to
MJCF text (codegen/sources.py), which codegen/mjcf.py parses into it.
"""
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

Vec3 = Tuple[float, float, float]
Quat = Tuple[float, float, float, float]


@dataclass
class Joint:
    name: str
    kind: str                  # "hinge" | "slide"
    axis: Vec3                 # unit, body frame
    pos: Vec3                  # anchor, body frame
    ref: float                 # qpos0: q - ref is the physical displacement
    limited: bool = False
    range: Tuple[float, float] = (0.0, 0.0)
    armature: float = 0.0
    damping: float = 0.0
    tau_max: float = float("inf")   # symmetric actuator torque/force limit


@dataclass
class Site:
    name: str
    pos: Vec3
    quat: Quat


@dataclass
class Inertial:
    """MuJoCo's compiled body inertial: body_ipos, body_iquat (principal axes), body_inertia."""
    mass: float
    pos: Vec3
    quat: Quat
    diag: Vec3


@dataclass
class Body:
    name: str                  # MuJoCo name, or "body<id>" when unnamed
    mj_id: int                 # MuJoCo body id (preorder, world = 0)
    pos: Vec3                  # relative to the chain parent
    quat: Quat
    joints: List[Joint] = field(default_factory=list)
    inertial: Optional[Inertial] = None   # None: unknown (would come from geoms; body is world-fixed)
    # Dynamics inertia of the body plus everything lumped into it, body frame:
    mass: float = 0.0
    com: Vec3 = (0.0, 0.0, 0.0)
    inertia: List[List[float]] = field(default_factory=lambda: [[0.0] * 3 for _ in range(3)])  # about com
    sites: List[Site] = field(default_factory=list)
    lumped: List[str] = field(default_factory=list)   # names of off-chain bodies lumped in here


@dataclass
class Arm:
    name: str                  # C prefix
    source: str                # model file path as given
    model: str                 # <mujoco model=...>
    bodies: List[Body]         # world -> EE, in order
    ee_site: str
    gravity: Vec3
    q_rest: List[float]

    @property
    def joints(self):
        return [j for b in self.bodies for j in b.joints]

    @property
    def ndof(self):
        return len(self.joints)
