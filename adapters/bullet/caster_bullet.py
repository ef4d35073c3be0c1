#!/usr/bin/env python3
"""The `bullet` subject: PyBullet 3.2.7 behind the caster-validate subject protocol.

The harness starts this script as a child process and speaks the protocol of
docs/subject-protocol.md (version 3) over its stdin and stdout: one JSON
object a line each way, one reply for every request, in order. Nothing else is
written to stdout; diagnostics go to stderr, whose last lines the harness
keeps for its error messages.

The robot is the URDF that `caster export urdf` writes, loaded as Bullet's
Featherstone `btMultiBody` with a floating base (free root), or with the
platform on a prismatic x, prismatic y, prismatic z, yaw chain from a fixed
world link (held-level root). Every pitfall of PyBullet measured on this robot
is handled here and written in docs/engines.md ("Bullet"): inertia from the
file, damping and velocity caps off, sleeping off, velocity motors off,
contacts filtered by role, friction and restitution as products of the two
bodies' coefficients (friction clamped to 10 by Bullet), the restitution
velocity threshold.
"""

import base64
import json
import math
import os
import struct
import sys
import tempfile
import time

PROTOCOL = 3
# The most walls a `wall` request places (caster_subject::MAX_WALLS).
MAX_WALLS = 2
ADAPTER = "caster_bullet.py 3"

# Bullet's C++ code prints to the process's stdout (its build time at import,
# warnings while loading): the protocol gets a stdout of its own, a copy of
# file descriptor 1, and descriptor 1 becomes stderr, so nothing but replies
# reaches the harness on the protocol's stream.
PROTOCOL_OUT = os.fdopen(os.dup(1), "w")
os.dup2(2, 1)
sys.stdout = sys.stderr

import pybullet as pb  # noqa: E402
from importlib.metadata import version as _version  # noqa: E402

ENGINE_VERSION = _version("pybullet")

# Whether the harness asked for packed readings in `hello`.
PACKED = False

# Bullet multiplies the two bodies' friction coefficients and clamps the
# product to 10 (btManifoldResult::calculateCombinedFriction, MAX_FRICTION).
BULLET_MAX_FRICTION = 10.0
# Links of the hold that keeps a held-level platform level: tiny, so they add
# almost nothing to the platform's translational inertia (said in the record).
HOLD_LINK_MASS_KG = 1e-6
HOLD_LINK_INERTIA_KG_M2 = 1e-9
# How long the robot is settled on its wheels before a scene (s): Bullet has
# no placement from its contact law here, so it is stepped at rest with every
# joint and the platform's horizontal motion held, the clock not advanced.
REST_SETTLE_S = 0.1
# Contacts are kept from this distance (m); Bullet's default is 0.02. A contact
# found while the bodies are still apart gets the velocity target
# `e·v − distance/dt` (btMultiBodyConstraintSolver::setupMultiBodyContactConstraint):
# with the default the bounce is spent before the bodies touch, e = 0.8 gives
# 0.50 on the robot's wall scenes and a ball sticks to the wall
# (docs/upstream/bullet-speculative-contact-restitution.md). At 1e-4 m a
# contact is found within one step of touching at every approach speed the
# scenes use, and the bounce is the e it claims.
CONTACT_BREAKING_THRESHOLD_M = 1e-4
# No position correction inside a contact's velocity target: with Bullet's
# 0.2, a body found inside the wall leaves faster than e·v (the reproduction's
# ball at 1.5 m/s with e = 0.8 leaves at 1.279 m/s instead of 1.2).
CONTACT_ERP = 0.0


class Refused(Exception):
    """A request the adapter cannot honour: becomes an `ok: false` reply."""


def hold_urdf(text):
    """The URDF with the platform on a prismatic x, y, z and yaw chain from a world link."""
    link = (
        '  <link name="{n}"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="{m}"/>'
        '<inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial></link>\n'
    )
    joint = (
        '  <joint name="{n}" type="{t}"><parent link="{p}"/><child link="{c}"/>'
        '<origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="{a}"/>{lim}</joint>\n'
    )
    lim = '<limit lower="-1e3" upper="1e3" effort="0" velocity="1e4"/>'
    chain = [("hold_x", "prismatic", "1 0 0"), ("hold_y", "prismatic", "0 1 0"),
             ("hold_z", "prismatic", "0 0 1"), ("hold_yaw", "continuous", "0 0 1")]
    extra = '  <link name="world"/>\n'
    parent = "world"
    for k, (name, kind, axis) in enumerate(chain):
        child = "platform" if k == len(chain) - 1 else name + "_link"
        if child != "platform":
            extra += link.format(n=child, m=HOLD_LINK_MASS_KG, i=HOLD_LINK_INERTIA_KG_M2)
        extra += joint.format(n=name, t=kind, p=parent, c=child, a=axis,
                              lim=lim if kind == "prismatic" else "")
        parent = child
    head, sep, tail = text.partition('<robot name="caster">\n')
    if not sep:
        raise Refused("the URDF has no <robot name=\"caster\"> line to add the hold after")
    return head + sep + extra + tail


def quat_rotate(q, v):
    """Rotate v by the unit quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    tx = 2 * (y * v[2] - z * v[1])
    ty = 2 * (z * v[0] - x * v[2])
    tz = 2 * (x * v[1] - y * v[0])
    return [v[0] + w * tx + (y * tz - z * ty),
            v[1] + w * ty + (z * tx - x * tz),
            v[2] + w * tz + (x * ty - y * tx)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def add(a, b):
    return [a[i] + b[i] for i in range(3)]


class World:
    """One PyBullet world with the robot, the ground and (once placed) the wall."""

    def __init__(self, msg):
        self.client = pb.connect(pb.DIRECT)
        self.msg = msg
        self.dt = float(msg["dt_s"])
        self.root = msg["root"]
        if self.root not in ("free", "held_level"):
            raise Refused("root `%s`: expected `free` or `held_level`" % self.root)
        self.time_s = 0.0
        self.walls = []  # one plane body per wall, in the `wall` request's order
        self.push = None
        self.last = None
        self.settings = self.engine_settings(msg)
        c = self.client
        pb.setGravity(0, 0, -float(msg["gravity_m_per_s2"]), physicsClientId=c)
        pb.setPhysicsEngineParameter(physicsClientId=c, **self.settings)
        self.ground = pb.createMultiBody(0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c),
                                         physicsClientId=c)
        self.load_robot(msg)

    @staticmethod
    def engine_settings(msg):
        return {
            "fixedTimeStep": float(msg["dt_s"]),
            "numSubSteps": 0,
            "numSolverIterations": int(msg.get("solver_iterations", 50)),
            "enableConeFriction": 1,
            "deterministicOverlappingPairs": 1,
            "restitutionVelocityThreshold": float(msg.get("restitution_velocity_threshold_m_per_s", 0.0)),
            "contactSlop": float(msg.get("contact_slop_m", 1e-5)),
            "contactBreakingThreshold": CONTACT_BREAKING_THRESHOLD_M,
            "erp": 0.2,
            "contactERP": CONTACT_ERP,
            "frictionERP": 0.2,
        }

    def load_robot(self, msg):
        c = self.client
        text = msg["urdf"]
        if self.root == "held_level":
            text = hold_urdf(text)
        fd, path = tempfile.mkstemp(suffix=".urdf", prefix="caster-bullet-")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        try:
            flags = pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_MAINTAIN_LINK_ORDER
            self.robot = pb.loadURDF(path, useFixedBase=self.root == "held_level", flags=flags,
                                     physicsClientId=c)
        except pb.error as e:
            raise Refused("PyBullet refused the URDF: %s" % e)
        finally:
            os.unlink(path)
        self.links = {pb.getBodyInfo(self.robot, physicsClientId=c)[0].decode(): -1}
        self.joints = {}
        for j in range(pb.getNumJoints(self.robot, physicsClientId=c)):
            info = pb.getJointInfo(self.robot, j, physicsClientId=c)
            self.joints[info[1].decode()] = j
            self.links[info[12].decode()] = j
        roles = msg["roles"]
        for name in [roles["bumper"]] + roles["wheels"] + msg["bodies"]:
            if name not in self.links:
                raise Refused("the URDF has no link `%s`" % name)
        self.bodies = msg["bodies"]
        self.bumper = self.links[roles["bumper"]]
        self.wheels = [self.links[n] for n in roles["wheels"]]
        self.steer = [self.joints[n] for n in msg["steering_joints"]]
        self.spin = [self.joints[n] for n in msg["wheel_joints"]]
        self.hold = [self.joints[n] for n in ("hold_x", "hold_y", "hold_z", "hold_yaw")] \
            if self.root == "held_level" else []
        self.passive()
        self.filter_contacts()
        self.set_friction(float(msg["ground_friction"]))
        self.place(msg["pose"])

    def passive(self):
        """No damping but the scene's, no velocity caps, no sleeping, no motors."""
        c = self.client
        damping = float(self.msg.get("joint_damping", 0.0))
        for link in self.links.values():
            pb.changeDynamics(self.robot, link, linearDamping=0.0, angularDamping=0.0,
                              jointDamping=damping, maxJointVelocity=1e4,
                              activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING,
                              restitution=0.0, physicsClientId=c)
        for j in self.hold:
            pb.changeDynamics(self.robot, j, jointDamping=0.0, physicsClientId=c)
        joints = list(range(pb.getNumJoints(self.robot, physicsClientId=c)))
        if joints:
            pb.setJointMotorControlArray(self.robot, joints, pb.VELOCITY_CONTROL,
                                         forces=[0.0] * len(joints), physicsClientId=c)

    def filter_contacts(self):
        """The bumper touches only walls, the wheels only the ground."""
        c = self.client
        for link in self.links.values():
            if link not in self.wheels:
                pb.setCollisionFilterPair(self.robot, self.ground, link, -1, 0, physicsClientId=c)

    def set_friction(self, mu):
        """Bullet's combined friction is the product of the two bodies': the ground 1, the wheels mu."""
        c = self.client
        pb.changeDynamics(self.ground, -1, lateralFriction=1.0, restitution=0.0, physicsClientId=c)
        for w in self.wheels:
            pb.changeDynamics(self.robot, w, lateralFriction=mu, physicsClientId=c)
        self.ground_friction = min(mu, BULLET_MAX_FRICTION)

    def place(self, pose):
        """The platform frame at `position_m` with heading `heading_rad`, every joint at zero."""
        c = self.client
        x, y, z = pose["position_m"]
        h = float(pose["heading_rad"])
        if self.root == "held_level":
            for j, q in zip(self.hold, (x, y, z, h)):
                pb.resetJointState(self.robot, j, q, 0.0, physicsClientId=c)
        else:
            q = [0.0, 0.0, math.sin(0.5 * h), math.cos(0.5 * h)]
            com = quat_rotate(q, self.base_inertial_pos())
            pb.resetBasePositionAndOrientation(self.robot, add([x, y, z], com), q, physicsClientId=c)
        for j in self.steer + self.spin:
            pb.resetJointState(self.robot, j, 0.0, 0.0, physicsClientId=c)

    def base_inertial_pos(self):
        return list(pb.getDynamicsInfo(self.robot, -1, physicsClientId=self.client)[3])

    # --- reads ---------------------------------------------------------------

    def frame(self, link):
        """World pose of a link's URDF frame, and its frame origin's linear and angular velocity."""
        c = self.client
        if link == -1:
            com, q = pb.getBasePositionAndOrientation(self.robot, physicsClientId=c)
            v, w = pb.getBaseVelocity(self.robot, physicsClientId=c)
            r = quat_rotate(q, self.base_inertial_pos())
            p = sub(com, r)
            return p, list(q), sub(v, cross(w, r)), list(w)
        s = pb.getLinkState(self.robot, link, computeLinkVelocity=1, computeForwardKinematics=1,
                            physicsClientId=c)
        com, p, q, v, w = s[0], s[4], s[5], s[6], s[7]
        return list(p), list(q), add(v, cross(w, sub(p, com))), list(w)

    def kinetic_energy(self):
        """Sum over bodies of ½ m v_com² + ½ ωᵀ I ω with Bullet's stored masses and inertias."""
        c = self.client
        e = 0.0
        for link in list(self.links.values()):
            info = pb.getDynamicsInfo(self.robot, link, physicsClientId=c)
            m, diag = info[0], info[2]
            if m == 0.0:
                continue
            if link == -1:
                v, w = pb.getBaseVelocity(self.robot, physicsClientId=c)
                q = pb.getBasePositionAndOrientation(self.robot, physicsClientId=c)[1]
            else:
                s = pb.getLinkState(self.robot, link, computeLinkVelocity=1,
                                    computeForwardKinematics=1, physicsClientId=c)
                v, w, q = s[6], s[7], s[1]
            # q is the inertial frame's orientation (the exported inertial frames are unrotated).
            inv = [-q[0], -q[1], -q[2], q[3]]
            wl = quat_rotate(inv, w)
            e += 0.5 * m * sum(x * x for x in v)
            e += 0.5 * sum(diag[k] * wl[k] * wl[k] for k in range(3))
        return e

    def pair_impulse(self, other, link):
        """The step's impulses between robot link `link` (first) and body `other`."""
        c = self.client
        out = {"normal_n_s": 0.0, "tangential_n_s": 0.0, "points": 0,
               "normal_on_first_in_world": [0.0, 0.0, 0.0],
               "tangential_on_first_in_world": [0.0, 0.0, 0.0],
               "moment_on_first_about_origin_in_world": [0.0, 0.0, 0.0]}
        if other is None:
            return out
        for cp in pb.getContactPoints(self.robot, other, link, -1, physicsClientId=c):
            jn = cp[9] * self.dt
            jt = math.hypot(cp[10], cp[12]) * self.dt
            if jn != 0.0 or jt != 0.0:
                out["points"] += 1
            out["normal_n_s"] += jn
            out["tangential_n_s"] += jt
            n = cp[7]  # contact normal on B (the other body), pointing towards A (the robot)
            # The friction on the robot along Bullet's two lateral directions
            # (lateralFriction1 along lateralFrictionDir1, 2 along 2): the
            # impact's momentum residual checks the sign.
            f1, d1, f2, d2 = cp[10] * self.dt, cp[11], cp[12] * self.dt, cp[13]
            f = [jn * n[k] + f1 * d1[k] + f2 * d2[k] for k in range(3)]
            for k in range(3):
                out["normal_on_first_in_world"][k] += jn * n[k]
                out["tangential_on_first_in_world"][k] += f1 * d1[k] + f2 * d2[k]
            r = cp[5]  # positionOnA: the point on the robot's link
            m = out["moment_on_first_about_origin_in_world"]
            for k in range(3):
                u, v = (k + 1) % 3, (k + 2) % 3
                m[k] += r[u] * f[v] - r[v] * f[u]
        return out

    def readings(self):
        c = self.client
        bodies = []
        for name in self.bodies:
            p, q, v, w = self.frame(self.links[name])
            bodies.append({"name": name, "position_m": p, "orientation_xyzw": q,
                           "velocity_m_per_s": v, "angular_velocity_rad_per_s": w})
        js = pb.getJointStates(self.robot, self.steer + self.spin, physicsClientId=c) \
            if self.steer + self.spin else []
        return {
            "time_s": self.time_s,
            "bodies": bodies,
            "steering_rad": [s[0] for s in js[:3]],
            "steering_rate_rad_per_s": [s[1] for s in js[:3]],
            "wheel_rate_rad_per_s": [s[1] for s in js[3:]],
            "kinetic_energy_j": self.kinetic_energy(),
            "walls": [self.pair_impulse(self.walls[k] if k < len(self.walls) else None, self.bumper)
                      for k in range(MAX_WALLS)],
            "wheels": [self.pair_impulse(self.ground, w) for w in self.wheels],
        }

    # --- drive ---------------------------------------------------------------

    def step(self, n):
        c = self.client
        for _ in range(n):
            if self.push is not None:
                force, point = self.push
                link = self.hold_link()
                pb.applyExternalForce(self.robot, link, force, point, pb.WORLD_FRAME, physicsClientId=c)
                self.push = None
            pb.stepSimulation(physicsClientId=c)
            self.time_s += self.dt

    def hold_link(self):
        return self.joints["hold_yaw"] if self.root == "held_level" else -1

    def set_velocity(self, nu):
        """The 12 velocities: platform frame origin velocity and angular velocity (body frame), steering and wheel rates."""
        c = self.client
        p, q, _, _ = self.frame(self.hold_link())
        v_world = quat_rotate(q, nu[0:3])
        w_world = quat_rotate(q, nu[3:6])
        if self.root == "held_level":
            for j, rate in zip(self.hold, (v_world[0], v_world[1], v_world[2], w_world[2])):
                pos = pb.getJointState(self.robot, j, physicsClientId=c)[0]
                pb.resetJointState(self.robot, j, pos, rate, physicsClientId=c)
        else:
            r = quat_rotate(q, self.base_inertial_pos())
            pb.resetBaseVelocity(self.robot, add(v_world, cross(w_world, r)), w_world, physicsClientId=c)
        for j, rate in zip(self.steer + self.spin, list(nu[6:12])):
            pos = pb.getJointState(self.robot, j, physicsClientId=c)[0]
            pb.resetJointState(self.robot, j, pos, rate, physicsClientId=c)

    def stop(self):
        self.set_velocity([0.0] * 12)

    def rest(self):
        """Settle on the wheels for REST_SETTLE_S with the joints and horizontal motion held; clock kept."""
        c = self.client
        z0 = self.frame(self.hold_link())[0][2]
        steps = max(1, int(round(REST_SETTLE_S / self.dt)))
        for _ in range(steps):
            pb.stepSimulation(physicsClientId=c)
            p, q, v, w = self.frame(self.hold_link())
            inv = [-q[0], -q[1], -q[2], q[3]]
            vb, wb = quat_rotate(inv, v), quat_rotate(inv, w)
            self.set_velocity([0.0, 0.0, vb[2], wb[0], wb[1], 0.0] + [0.0] * 6)
        self.stop()
        p, q, _, _ = self.frame(self.hold_link())
        z = quat_rotate(q, [0.0, 0.0, 1.0])
        return {"method": "settled", "steps": steps, "platform_drop_m": z0 - p[2],
                "platform_tilt_rad": [math.atan2(-z[1], z[2]), math.atan2(z[0], z[2])]}

    def set_wall(self, msg):
        """Every wall of the request's list, in its order (the previous ones removed)."""
        c = self.client
        for wall in self.walls:
            pb.removeBody(wall, physicsClientId=c)
        self.walls = []
        walls = msg.get("walls")
        if not isinstance(walls, list) or len(walls) > MAX_WALLS:
            raise ValueError("`walls`: expected a list of at most %d walls" % MAX_WALLS)
        for w in walls:
            self.walls.append(self.one_wall(w))

    def one_wall(self, w):
        """A plane through the wall's point with its inward normal; only the bumper touches it."""
        c = self.client
        nx, ny = w["normal_in_world"]
        shape = pb.createCollisionShape(pb.GEOM_PLANE, planeNormal=[nx, ny, 0.0], physicsClientId=c)
        px, py = w["point_m"]
        wall = pb.createMultiBody(0, shape, basePosition=[px, py, 0.0], physicsClientId=c)
        # Products: the wall's coefficient times the robot's (1 for the bumper's restitution, 0 on wheels).
        pb.changeDynamics(wall, -1, lateralFriction=float(w["friction"]),
                          restitution=float(w["restitution"]), physicsClientId=c)
        pb.changeDynamics(self.robot, self.bumper, lateralFriction=1.0, restitution=1.0,
                          physicsClientId=c)
        for link in self.links.values():
            if link != self.bumper:
                pb.setCollisionFilterPair(self.robot, wall, link, -1, 0, physicsClientId=c)
        pb.setCollisionFilterPair(self.robot, wall, self.bumper, -1, 1, physicsClientId=c)
        return wall

    def record(self):
        s = dict(self.settings)
        s.update({
            "ground_friction_in_force": self.ground_friction,
            "friction_clamp": BULLET_MAX_FRICTION,
            "rest_settle_s": REST_SETTLE_S,
            "linear_damping": 0.0,
            "angular_damping": 0.0,
            "max_joint_velocity_rad_per_s": 1e4,
            "joint_damping": float(self.msg.get("joint_damping", 0.0)),
            "inertia": "from the file (URDF_USE_INERTIA_FROM_FILE)",
            "friction_model": "cone (enableConeFriction)",
            "restitution": "products of the bodies' coefficients: wall e times bumper 1",
            "root": self.root,
        })
        if self.root == "held_level":
            s["hold"] = "prismatic x, y, z and a yaw joint from a fixed world link, each hold link %g kg" % HOLD_LINK_MASS_KG
        return {"engine": "pybullet", "version": ENGINE_VERSION, "multibody": "btMultiBody (Featherstone)",
                "settings": s}

    def save(self):
        c = self.client
        joints = list(range(pb.getNumJoints(self.robot, physicsClientId=c)))
        js = pb.getJointStates(self.robot, joints, physicsClientId=c) if joints else []
        base = pb.getBasePositionAndOrientation(self.robot, physicsClientId=c)
        vel = pb.getBaseVelocity(self.robot, physicsClientId=c)
        return {"time_s": self.time_s, "base": [list(base[0]), list(base[1]), list(vel[0]), list(vel[1])],
                "joints": [[s[0], s[1]] for s in js]}

    def restore(self, state):
        c = self.client
        self.time_s = float(state["time_s"])
        p, q, v, w = state["base"]
        pb.resetBasePositionAndOrientation(self.robot, p, q, physicsClientId=c)
        pb.resetBaseVelocity(self.robot, v, w, physicsClientId=c)
        for j, (pos, rate) in enumerate(state["joints"]):
            pb.resetJointState(self.robot, j, pos, rate, physicsClientId=c)

    def close(self):
        pb.disconnect(physicsClientId=self.client)


def finite(x):
    """Whether every number in a reply is finite (the protocol forbids NaN and infinities)."""
    if isinstance(x, float):
        return math.isfinite(x)
    if isinstance(x, dict):
        return all(finite(v) for v in x.values())
    if isinstance(x, list):
        return all(finite(v) for v in x)
    return True


def flatten(readings):
    """Every number of the readings, in the protocol's packed order."""
    v = [readings["time_s"]]
    for b in readings["bodies"]:
        v += b["position_m"] + b["orientation_xyzw"] + b["velocity_m_per_s"] \
            + b["angular_velocity_rad_per_s"]
    v += readings["steering_rad"] + readings["steering_rate_rad_per_s"] \
        + readings["wheel_rate_rad_per_s"]
    v.append(readings["kinetic_energy_j"])
    for i in readings["walls"] + readings["wheels"]:
        v += [i["normal_n_s"], i["tangential_n_s"], float(i["points"])] + i["normal_on_first_in_world"] \
            + i["tangential_on_first_in_world"] + i["moment_on_first_about_origin_in_world"]
    return v


def pack(numbers):
    """The protocol's packed readings: the numbers as little-endian doubles
    in base64 (exact, and about a ninth of the cost of writing them as
    decimal JSON)."""
    return base64.b64encode(struct.pack("<%dd" % len(numbers), *numbers)).decode("ascii")


def handle(world, msg):
    """One request: returns (world, reply body)."""
    op = msg.get("op")
    if op == "hello":
        global PACKED
        PACKED = bool(msg.get("packed_readings", False))
        return world, {"protocol": PROTOCOL, "engine": "pybullet", "version": ENGINE_VERSION,
                       "adapter": ADAPTER, "roots": ["free", "held_level"],
                       "rest": "settled", "packed_readings": PACKED}
    if op == "build":
        if world is not None:
            world.close()
        world = World(msg)
        return world, {"readings": world.readings()}
    if world is None:
        raise Refused("`%s` before `build`" % op)
    if op == "rest":
        rec = world.rest()
        return world, {"rest": rec, "readings": world.readings()}
    if op == "step":
        world.step(int(msg.get("n", 1)))
        return world, {"readings": world.readings()}
    if op == "set_velocity":
        world.set_velocity([float(x) for x in msg["nu"]])
        return world, {"readings": world.readings()}
    if op == "stop":
        world.stop()
        return world, {"readings": world.readings()}
    if op == "set_dt":
        world.dt = float(msg["dt_s"])
        world.settings["fixedTimeStep"] = world.dt
        pb.setPhysicsEngineParameter(fixedTimeStep=world.dt, physicsClientId=world.client)
        return world, {}
    if op == "wall":
        # Placing a wall moves nothing: no readings (the protocol's `wall`).
        world.set_wall(msg)
        return world, {}
    if op == "push":
        world.push = ([j / world.dt for j in msg["impulse_in_world"]], list(msg["point_in_world"]))
        return world, {}
    if op == "record":
        return world, {"record": world.record()}
    if op == "save":
        return world, {"state": world.save()}
    if op == "restore":
        world.restore(msg["state"])
        return world, {"readings": world.readings()}
    raise Refused("unknown op `%s`" % op)


def main():
    world = None
    engine_s = 0.0
    for line in sys.stdin:
        if not line.strip():
            continue
        started = time.perf_counter()
        rid = None
        try:
            msg = json.loads(line)
            rid = msg.get("id")
            if msg.get("op") == "bye":
                PROTOCOL_OUT.write(json.dumps({"id": rid, "ok": True}) + "\n")
                PROTOCOL_OUT.flush()
                break
            world, body = handle(world, msg)
            # The engine's time ends here: checking and writing the reply is
            # the protocol's.
            engine_s = time.perf_counter() - started
            numbers = flatten(body.pop("readings")) if PACKED and "readings" in body else []
            if not (all(map(math.isfinite, numbers)) and finite(body)):
                raise Refused("the engine's state is not finite (NaN or infinity)")
            if numbers:
                body["readings_packed"] = pack(numbers)
            reply = {"id": rid, "ok": True}
            reply.update(body)
        except Refused as e:
            reply = {"id": rid, "ok": False, "error": str(e)}
        except (KeyError, TypeError, ValueError) as e:
            reply = {"id": rid, "ok": False, "error": "bad request: %s: %s" % (type(e).__name__, e)}
        reply["engine_s"] = engine_s if reply["ok"] else time.perf_counter() - started
        PROTOCOL_OUT.write(json.dumps(reply, allow_nan=False) + "\n")
        PROTOCOL_OUT.flush()
    if world is not None:
        world.close()


if __name__ == "__main__":
    main()
