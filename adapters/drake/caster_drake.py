#!/usr/bin/env python3
"""The `drake` subject: Drake 1.51.1 (pydrake) behind the caster-validate subject protocol.

The harness starts this script as a child process and speaks the protocol of
docs/subject-protocol.md (version 4) over its stdin and stdout (the loop is
adapters/protocol/caster_protocol.py, shared with the other Python adapters).

The robot is the URDF that `caster export urdf` writes, parsed into a
discrete `MultibodyPlant` (a quaternion floating base for the free root, or
the platform on a prismatic x, y, z and yaw chain from the world for the
held-level root). Drake's contact is compliant
and has no coefficient of restitution: a wall's e becomes a Hunt–Crossley
dissipation through the exact relation of a linear spring (`hc_dissipation`),
at the bumper's approach speed when the robot is first stepped after the wall
is placed. Written with what was measured in docs/engines.md ("Drake").

Drake's own settings (the discrete contact approximation, the contact model,
point stiffness and dissipation, penetration allowance, stiction tolerance,
SAP's near-rigid threshold) are at Drake's defaults (MultibodyPlantConfig,
and the plant's estimate from its penetration allowance for a geometry
without a stiffness) unless the build request's `options` (protocol version
4) set them: `OPTIONS` lists each with its default.
"""

import math
import os
import sys

import numpy as np
from pydrake.geometry import (AddContactMaterial, Box, CollisionFilterDeclaration, GeometrySet,
                              ProximityProperties, RoleAssign)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.parsing import Parser
from pydrake.multibody.tree import BodyIndex
from pydrake.multibody.plant import (AddMultibodyPlant, CoulombFriction,
                                     ExternallyAppliedSpatialForce, MultibodyPlantConfig)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from importlib.metadata import version as _version

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "protocol"))
from caster_protocol import (  # noqa: E402
    HOLD_LINK_INERTIA_KG_M2, HOLD_LINK_MASS_KG, MAX_WALLS, REST_SETTLE_S, Base, Engine, Opt, Refused,
    add_impulse, body_reading, check_walls, cross, empty_pair, hold_urdf, read_options, serve,
)

ADAPTER = "caster_drake.py 2"
ENGINE_VERSION = _version("drake")

# Drake's own settings the adapter takes (protocol version 4), each at the
# value of a default MultibodyPlantConfig (Drake 1.51.1) or, for a
# geometry property, absent (the plant's own default):
_CONFIG = MultibodyPlantConfig()
OPTIONS = {
    # MultibodyPlantConfig.discrete_contact_approximation. The restitution
    # mapping below is for Hunt-Crossley dissipation, which `lagged`,
    # `similar` and `tamsi` model; `sap` models dissipation by a relaxation
    # time and ignores it (a ball with d = 0 leaves a wall at e = 0.001-0.003,
    # adapters/drake/upstream/drake_discrete_restitution.py).
    "discrete_contact_approximation": Opt(_CONFIG.discrete_contact_approximation, "str",
                                          ["lagged", "similar", "tamsi", "sap"]),
    # MultibodyPlantConfig.contact_model: without hydroelastic properties on
    # any geometry, `hydroelastic_with_fallback` is point contact.
    "contact_model": Opt(_CONFIG.contact_model, "str", ["hydroelastic_with_fallback", "point"]),
    # Every geometry's point_stiffness (N/m); Drake combines two in series,
    # so a contact's is half of it. Absent: the plant's estimate from the
    # penetration allowance.
    "geometry_point_stiffness_n_per_m": Opt(None, "float"),
    # The wheel-ground contact's Hunt-Crossley dissipation (s/m), carried by
    # the ground's box at twice it and the wheels at none (Drake weights each
    # geometry's by the other's stiffness). Absent: Drake's default.
    "ground_dissipation_s_per_m": Opt(None, "float"),
    # MultibodyPlantConfig.penetration_allowance (m).
    "penetration_allowance_m": Opt(_CONFIG.penetration_allowance, "float"),
    # MultibodyPlantConfig.stiction_tolerance (m/s).
    "stiction_tolerance_m_per_s": Opt(_CONFIG.stiction_tolerance, "float"),
    # MultibodyPlantConfig.sap_near_rigid_threshold.
    "sap_near_rigid_threshold": Opt(_CONFIG.sap_near_rigid_threshold, "float"),
}
# The ground's and a wall's box, far wider than any scene (a box, not Drake's
# HalfSpace, which its deformable contact warns about on every build).
GROUND_SIZE_M = (100.0, 100.0, 1.0)
WALL_THICKNESS_M = 1.0
WALL_WIDTH_M = 100.0
# A plastic wall (e = 0) cannot be reached by a finite dissipation: it is
# mapped to this e (the dissipation a = d v is then about 1/e).
PLASTIC_E = 1e-3
# The approach speed assumed for a wall the bumper is not moving towards
# when first stepped (m/s): the second wall of a repeated impact is mapped at
# the speed of the motion away from the first instead, and this is the floor.
APPROACH_FLOOR_M_PER_S = 1e-3
# The bumper's friction coefficient: a wall's is chosen so that Drake's
# combination 2 mu1 mu2 / (mu1 + mu2) gives the request's.
BUMPER_FRICTION = 1e9


def hc_dissipation(e, approach_m_per_s):
    """The Hunt–Crossley dissipation d (s/m) that gives restitution `e` at
    `approach_m_per_s` for Drake's point contact f = k x (1 + d xdot).

    With m v dv/dx = -k x (1 + d v), v/d - ln(1 + d v)/d^2 + k x^2/(2m) is
    constant, so the speeds in (v0) and out (v1) at x = 0 satisfy
    a - ln(1 + a) = -b - ln(1 - b) with a = d v0, b = d v1: e = b / a depends
    on a alone, not on k or m. Solved for a by bisection on (0, 1/e)."""
    if e >= 1.0:
        return 0.0
    e = max(e, PLASTIC_E)

    def gap(a):
        return a - math.log1p(a) + e * a + math.log1p(-e * a)

    lo, hi = 0.0, 1.0 / e
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if gap(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return lo / approach_m_per_s


def material(friction, dissipation, stiffness):
    """Proximity properties: the friction, and the dissipation and point
    stiffness where given (`None`: the plant's default)."""
    props = ProximityProperties()
    AddContactMaterial(dissipation=dissipation, point_stiffness=stiffness,
                       friction=CoulombFriction(friction, friction), properties=props)
    return props


def xyzw(rotation):
    q = rotation.ToQuaternion()
    return [float(q.x()), float(q.y()), float(q.z()), float(q.w())]


class World(Base):
    """One Drake diagram with the robot, the ground and the walls.

    Drake fixes a plant's geometry, materials and time step when it is
    finalized, so a new wall or time step rebuilds the diagram and carries
    the robot's state over (a build takes about 5 ms)."""

    def __init__(self, msg):
        super().__init__(msg)
        self.opts = read_options(msg, OPTIONS)
        self.stiffness = self.opts["geometry_point_stiffness_n_per_m"]
        self.walls_req = []
        self.wall_dissipation = []
        self.stale = False
        self.build_diagram(None)
        self.place(msg["pose"])

    # --- the diagram ---------------------------------------------------------

    def build_diagram(self, state):
        msg = self.msg
        builder = DiagramBuilder()
        o = self.opts
        config = MultibodyPlantConfig(time_step=self.dt, contact_model=o["contact_model"],
                                      discrete_contact_approximation=o["discrete_contact_approximation"],
                                      penetration_allowance=o["penetration_allowance_m"],
                                      stiction_tolerance=o["stiction_tolerance_m_per_s"],
                                      sap_near_rigid_threshold=o["sap_near_rigid_threshold"])
        plant, scene_graph = AddMultibodyPlant(config, builder)
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -float(msg["gravity_m_per_s2"])])
        text = msg["urdf"]
        if self.root == "held_level":
            text = hold_urdf(text, HOLD_LINK_MASS_KG, HOLD_LINK_INERTIA_KG_M2)
        try:
            Parser(plant).AddModelsFromString(text, "urdf")
        except RuntimeError as e:
            raise Refused("Drake's URDF parser refused the URDF: %s" % e)
        mu = float(msg["ground_friction"])
        self.ground_id = plant.RegisterCollisionGeometry(
            plant.world_body(), RigidTransform([0.0, 0.0, -0.5 * GROUND_SIZE_M[2]]),
            Box(*GROUND_SIZE_M), "ground", material(mu, self.ground_dissipation(2.0), self.stiffness))
        self.wall_ids = [self.register_wall(plant, k, w) for k, w in enumerate(self.walls_req)]
        self.name_bodies(plant)
        damping = float(msg.get("joint_damping", 0.0))
        for j in self.steer + self.spin:
            j.set_default_damping(damping)
        plant.Finalize()
        self.plant, self.scene_graph = plant, scene_graph
        self.assign_materials(mu)
        self.filter_contacts()
        self.diagram = builder.Build()
        self.context = self.diagram.CreateDefaultContext()
        self.pc = plant.GetMyMutableContextFromRoot(self.context)
        self.simulator = Simulator(self.diagram, self.context)
        self.simulator.Initialize()
        self.ticks = 0
        if state is not None:
            plant.SetPositions(self.pc, state[0])
            plant.SetVelocities(self.pc, state[1])

    def register_wall(self, plant, k, w):
        """A box whose face passes through the wall's point, facing along its inward normal."""
        nx, ny = [float(v) for v in w["normal_in_world"]]
        px, py = [float(v) for v in w["point_m"]]
        rot = RotationMatrix(np.array([[nx, -ny, 0.0], [ny, nx, 0.0], [0.0, 0.0, 1.0]]))
        half = 0.5 * WALL_THICKNESS_M
        pose = RigidTransform(rot, [px - half * nx, py - half * ny, 0.0])
        f = float(w["friction"])
        # 2 B mu / (B + mu) = f with the bumper's B.
        mu = f * BUMPER_FRICTION / (2.0 * BUMPER_FRICTION - f)
        # Drake weights each geometry's dissipation by the other's stiffness
        # (here equal): the bumper carries none, the wall twice the target.
        d = 2.0 * self.wall_dissipation[k]
        return plant.RegisterCollisionGeometry(
            plant.world_body(), pose, Box(WALL_THICKNESS_M, WALL_WIDTH_M, WALL_WIDTH_M),
            "wall_%d" % (k + 1), material(mu, d, self.stiffness))

    def ground_dissipation(self, share):
        """`share` times the option's wheel-ground dissipation, or None (Drake's default)."""
        d = self.opts["ground_dissipation_s_per_m"]
        return None if d is None else share * d

    def name_bodies(self, plant):
        msg, roles = self.msg, self.msg["roles"]
        for name in [roles["bumper"]] + roles["wheels"] + msg["bodies"]:
            if not plant.HasBodyNamed(name):
                raise Refused("the URDF has no link `%s`" % name)
        self.bodies = [plant.GetBodyByName(n) for n in msg["bodies"]]
        self.bumper = plant.GetBodyByName(roles["bumper"])
        self.wheels = [plant.GetBodyByName(n) for n in roles["wheels"]]
        self.platform = plant.GetBodyByName("platform")
        for name in msg["steering_joints"] + msg["wheel_joints"]:
            if not plant.HasJointNamed(name):
                raise Refused("the URDF has no joint `%s`" % name)
        self.steer = [plant.GetJointByName(n) for n in msg["steering_joints"]]
        self.spin = [plant.GetJointByName(n) for n in msg["wheel_joints"]]
        self.hold = [plant.GetJointByName(n) for n in ("hold_x", "hold_y", "hold_z", "hold_yaw")] \
            if self.root == "held_level" else []

    def robot_geometries(self):
        out = []
        for k in range(self.plant.num_bodies()):
            body = self.plant.get_body(BodyIndex(k))
            if body.index() != self.plant.world_body().index():
                out += self.plant.GetCollisionGeometriesForBody(body)
        return out

    def assign_materials(self, mu):
        """The wheels carry the scene's friction (so does the ground, and Drake's
        combination of two equal coefficients is that coefficient), the bumper
        BUMPER_FRICTION and no dissipation (so that a wall's is the e
        mapped), the wheels none when the ground carries the option's."""
        source = self.plant.get_source_id()
        wheel_ids = [g for w in self.wheels for g in self.plant.GetCollisionGeometriesForBody(w)]
        for g in self.robot_geometries():
            wheel = g in wheel_ids
            props = material(mu if wheel else BUMPER_FRICTION,
                             self.ground_dissipation(0.0) if wheel else 0.0, self.stiffness)
            self.scene_graph.AssignRole(source, g, props, RoleAssign.kReplace)

    def filter_contacts(self):
        """The bumper touches only walls, the wheels only the ground, the robot never itself."""
        robot = self.robot_geometries()
        bumper = self.plant.GetCollisionGeometriesForBody(self.bumper)
        wheels = [g for w in self.wheels for g in self.plant.GetCollisionGeometriesForBody(w)]
        not_wheels = [g for g in robot if g not in wheels]
        not_bumper = [g for g in robot if g not in bumper]
        decl = CollisionFilterDeclaration().ExcludeWithin(GeometrySet(robot))
        decl.ExcludeBetween(GeometrySet(not_wheels), GeometrySet([self.ground_id]))
        if self.wall_ids:
            decl.ExcludeBetween(GeometrySet(not_bumper), GeometrySet(self.wall_ids))
            decl.ExcludeBetween(GeometrySet(self.wall_ids), GeometrySet([self.ground_id]))
        self.scene_graph.collision_filter_manager().Apply(decl)

    def state(self):
        return (self.plant.GetPositions(self.pc).copy(), self.plant.GetVelocities(self.pc).copy())

    def refresh(self):
        """Rebuild the diagram for the walls and time step now in force, the state kept."""
        if self.stale:
            self.wall_dissipation = [hc_dissipation(float(w["restitution"]), self.approach(w))
                                     for w in self.walls_req]
            self.build_diagram(self.state())
            self.stale = False

    def approach(self, wall):
        """The bumper's speed towards `wall` (m/s) at the foot of the
        perpendicular from the bumper's origin, where a ball or an upright
        cylinder bumper touches it."""
        n = [float(v) for v in wall["normal_in_world"]] + [0.0]
        p_wall = [float(v) for v in wall["point_m"]] + [0.0]
        o, _, v, w = self.frame(self.bumper)
        depth = sum((o[i] - p_wall[i]) * n[i] for i in range(3))
        r = [-depth * n[i] for i in range(3)]
        vp = [v[i] + cross(w, r)[i] for i in range(3)]
        toward = -sum(vp[i] * n[i] for i in range(3))
        return max(abs(toward), APPROACH_FLOOR_M_PER_S)

    def place(self, pose):
        """The platform frame at `position_m` with heading `heading_rad`, every joint at zero."""
        x, y, z = [float(v) for v in pose["position_m"]]
        h = float(pose["heading_rad"])
        plant, pc = self.plant, self.pc
        if self.root == "held_level":
            for j, value in zip(self.hold, (x, y, z, h)):
                (j.set_translation if j.name() != "hold_yaw" else j.set_angle)(pc, value)
        else:
            plant.SetFreeBodyPose(pc, self.platform, RigidTransform(RotationMatrix.MakeZRotation(h), [x, y, z]))
        for j in self.steer + self.spin:
            j.set_angle(pc, 0.0)
        plant.SetVelocities(pc, np.zeros(plant.num_velocities()))

    # --- reads ---------------------------------------------------------------

    def frame(self, body):
        """World pose of a link's frame, and its origin's linear and angular velocity."""
        tf = self.plant.EvalBodyPoseInWorld(self.pc, body)
        sv = self.plant.EvalBodySpatialVelocityInWorld(self.pc, body)
        return ([float(x) for x in tf.translation()], xyzw(tf.rotation()),
                [float(x) for x in sv.translational()], [float(x) for x in sv.rotational()])

    def pair_impulse(self, body, other_id):
        """The last step's impulses between robot link `body` (first) and geometry `other_id`."""
        out = empty_pair()
        if self.ticks == 0:
            return out  # nothing stepped since the diagram was built
        mine = set(self.plant.GetCollisionGeometriesForBody(body))
        results = self.plant.get_contact_results_output_port().Eval(self.pc)
        for k in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(k)
            pair = info.point_pair()
            if pair.id_A in mine and pair.id_B == other_id:
                sign = -1.0  # the force reported is on B
            elif pair.id_B in mine and pair.id_A == other_id:
                sign = 1.0
            else:
                continue
            add_impulse(out, [float(x) for x in info.contact_point()],
                        [sign * float(x) * self.dt for x in info.contact_force()],
                        [float(x) for x in pair.nhat_BA_W])
        return out

    def readings(self):
        bodies = [body_reading(name, self.frame(body))
                  for name, body in zip(self.msg["bodies"], self.bodies)]
        walls = [self.pair_impulse(self.bumper, self.wall_ids[k]) if k < len(self.wall_ids)
                 and not self.stale else empty_pair() for k in range(MAX_WALLS)]
        pc = self.pc
        return {
            "time_s": self.time_s,
            "bodies": bodies,
            "steering_rad": [float(j.get_angle(pc)) for j in self.steer],
            "steering_rate_rad_per_s": [float(j.get_angular_rate(pc)) for j in self.steer],
            "wheel_rate_rad_per_s": [float(j.get_angular_rate(pc)) for j in self.spin],
            "kinetic_energy_j": float(self.plant.EvalKineticEnergy(pc)),
            "walls": walls,
            "wheels": [self.pair_impulse(w, self.ground_id) for w in self.wheels],
        }

    # --- drive ---------------------------------------------------------------

    def advance(self):
        self.ticks += 1
        self.simulator.AdvanceTo(self.ticks * self.dt)

    def step(self, n):
        self.refresh()
        port = self.plant.get_applied_spatial_force_input_port()
        for _ in range(n):
            port.FixValue(self.pc, [self.push_force()] if self.push is not None else [])
            self.push = None
            self.advance()
            self.time_s += self.dt

    def push_force(self):
        impulse, point = self.push
        tf = self.plant.EvalBodyPoseInWorld(self.pc, self.platform)
        f = ExternallyAppliedSpatialForce()
        f.body_index = self.platform.index()
        f.p_BoBq_B = tf.inverse().multiply(np.array(point))
        f.F_Bq_W = SpatialForce(np.zeros(3), np.array([j / self.dt for j in impulse]))
        return f

    def set_push(self, impulse, point):
        """Applied as a force over the next step."""
        self.push = (impulse, point)

    def set_dt(self, dt):
        self.dt = dt
        self.stale = True

    def set_velocity(self, nu):
        """The 12 velocities: platform frame origin velocity and angular velocity
        (platform frame), then steering and wheel rates."""
        plant, pc = self.plant, self.pc
        r = plant.EvalBodyPoseInWorld(pc, self.platform).rotation().matrix()
        v_world = r @ np.array(nu[0:3])
        w_world = r @ np.array(nu[3:6])
        if self.root == "held_level":
            for j, rate in zip(self.hold, (v_world[0], v_world[1], v_world[2], w_world[2])):
                (j.set_translation_rate if j.name() != "hold_yaw" else j.set_angular_rate)(pc, rate)
        else:
            plant.SetFreeBodySpatialVelocity(pc, self.platform, SpatialVelocity(w_world, v_world))
        for j, rate in zip(self.steer + self.spin, nu[6:12]):
            j.set_angular_rate(pc, rate)

    def stop(self):
        self.plant.SetVelocities(self.pc, np.zeros(self.plant.num_velocities()))

    def rest(self):
        """Settle on the wheels for REST_SETTLE_S with the joints and horizontal motion held; clock kept."""
        self.refresh()
        z0 = self.frame(self.platform)[0][2]
        steps = max(1, int(round(REST_SETTLE_S / self.dt)))
        for _ in range(steps):
            self.advance()
            _, _, v, w = self.frame(self.platform)
            r = self.plant.EvalBodyPoseInWorld(self.pc, self.platform).rotation().matrix()
            vb, wb = r.T @ np.array(v), r.T @ np.array(w)
            self.set_velocity([0.0, 0.0, vb[2], wb[0], wb[1], 0.0] + [0.0] * 6)
        self.stop()
        # The last step's contacts belong to the settling, not the scene.
        self.build_diagram(self.state())
        p = self.frame(self.platform)[0]
        z = self.plant.EvalBodyPoseInWorld(self.pc, self.platform).rotation().matrix()[:, 2]
        return {"method": "settled", "steps": steps, "platform_drop_m": z0 - p[2],
                "platform_tilt_rad": [math.atan2(-z[1], z[2]), math.atan2(z[0], z[2])]}

    def set_wall(self, msg):
        """Every wall of the request's list, in its order, from the next step on."""
        self.walls_req = check_walls(msg)
        self.wall_dissipation = [0.0] * len(self.walls_req)
        self.stale = True

    def record(self):
        s = {
            "dt_s": self.dt,
            "time_stepping": "discrete MultibodyPlant, one periodic update per step (Simulator)",
            "options": self.opts,
            "point_stiffness": "every geometry's %s" % (
                "%g N/m (a contact's half of it)" % self.stiffness if self.stiffness is not None
                else "unset: the plant's estimate from its penetration allowance"),
            "restitution": "none in Drake: each wall's e becomes the Hunt-Crossley dissipation d of a linear "
                           "spring, a - ln(1+a) = -b - ln(1-b), e = b/a, a = d v, at the bumper's approach speed "
                           "v when first stepped after the wall is placed (the speed away for a wall it leaves; "
                           "floor %g m/s); e = 0 becomes e = %g" % (APPROACH_FLOOR_M_PER_S, PLASTIC_E),
            "friction": "Coulomb's cone, regularized below the stiction tolerance; coefficients combined "
                        "as 2 mu1 mu2 / (mu1 + mu2): ground and wheels carry the scene's, each wall the one "
                        "that gives the request's with the bumper's %g" % BUMPER_FRICTION,
            "ground_friction_in_force": float(self.msg["ground_friction"]),
            "rest_settle_s": REST_SETTLE_S,
            "joint_damping": float(self.msg.get("joint_damping", 0.0)),
            "sleeping": False,
            "root": self.root,
        }
        if self.root == "held_level":
            s["hold"] = "prismatic x, y, z and a yaw joint from the world, each hold link %g kg" % HOLD_LINK_MASS_KG
        return {"engine": "drake", "version": ENGINE_VERSION,
                "multibody": "drake::multibody::MultibodyPlant (discrete, reduced coordinates)",
                "settings": s}

    def save(self):
        q, v = self.state()
        return {"time_s": self.time_s, "positions": [float(x) for x in q],
                "velocities": [float(x) for x in v]}

    def restore(self, state):
        self.time_s = float(state["time_s"])
        self.plant.SetPositions(self.pc, np.array(state["positions"], dtype=float))
        self.plant.SetVelocities(self.pc, np.array(state["velocities"], dtype=float))

    def close(self):
        pass


if __name__ == "__main__":
    serve(Engine("drake", ENGINE_VERSION, ADAPTER, World, options=OPTIONS), sys.stdout)
