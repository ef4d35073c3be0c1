#!/usr/bin/env python3
"""The `bullet` subject: PyBullet 3.2.7 behind the caster-validate subject protocol.

The harness starts this script as a child process and speaks the protocol of
docs/subject-protocol.md (version 4) over its stdin and stdout: one JSON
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
bodies' coefficients (friction clamped to 10 by Bullet).

Everything else is Bullet's own setting, at PyBullet's default unless the
build request's `options` (protocol version 4) set it: `OPTIONS` lists each
with its default, and the handshake sends the list. The harness's settings
profiles (`settings/bullet.*.toml`) choose them; none is the adapter's.
"""

import math
import os
import sys
import tempfile

ADAPTER = "caster_bullet.py 4"

# Bullet's C++ code prints to the process's stdout (its build time at import,
# warnings while loading): the protocol gets a stdout of its own, a copy of
# file descriptor 1, and descriptor 1 becomes stderr, so nothing but replies
# reaches the harness on the protocol's stream.
PROTOCOL_OUT = os.fdopen(os.dup(1), "w")
os.dup2(2, 1)
sys.stdout = sys.stderr

import pybullet as pb  # noqa: E402
from importlib.metadata import version as _version  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "protocol"))
from caster_protocol import (  # noqa: E402
    HOLD_LINK_INERTIA_KG_M2, HOLD_LINK_MASS_KG, MAX_WALLS, REST_SETTLE_S, Base, Engine, Opt, Refused,
    add, body_reading, check_walls, cross, empty_pair, hold_urdf, quat_rotate, read_options, serve, sub,
)

ENGINE_VERSION = _version("pybullet")

# Bullet multiplies the two bodies' friction coefficients and clamps the
# product to 10 (btManifoldResult::calculateCombinedFriction, MAX_FRICTION).
BULLET_MAX_FRICTION = 10.0
# Bullet has no placement from its contact law here, so it settles for the
# shared REST_SETTLE_S.

# Bullet's own settings the adapter takes (protocol version 4), each at the
# value a new PyBullet world has (examples/SharedMemory/
# PhysicsServerCommandProcessor.cpp, createEmptyDynamicsWorld, over
# btContactSolverInfo's and Bullet's globals), by setPhysicsEngineParameter
# unless said:
OPTIONS = {
    # numSolverIterations.
    "solver_iterations": Opt(50, "int"),
    # constraintSolverType: sequential impulse (btMultiBodyConstraintSolver),
    # or an MLCP solved by projected Gauss-Seidel or Dantzig.
    "constraint_solver": Opt("si", "str", ["si", "pgs", "dantzig"]),
    # contactBreakingThreshold (m): Bullet's global gContactBreakingThreshold,
    # set on every build since it outlives a world. A contact found while the
    # bodies are still apart gets the velocity target e v - distance/dt
    # (btMultiBodyConstraintSolver::setupMultiBodyContactConstraint): with the
    # default 0.02 m the bounce is spent before the bodies touch
    # (docs/upstream/bullet-speculative-contact-restitution.md).
    "contact_breaking_threshold_m": Opt(0.02, "float"),
    # contactERP: the position correction inside a contact's velocity target
    # (btContactSolverInfo::m_erp2, which PyBullet sets to 0.08).
    "contact_erp": Opt(0.08, "float"),
    # erp (joints' ERP) and frictionERP.
    "erp": Opt(0.2, "float"),
    "friction_erp": Opt(0.2, "float"),
    # enableConeFriction: the implicit cone (PyBullet's default), or a pyramid.
    "cone_friction": Opt(True, "bool"),
    # restitutionVelocityThreshold (m/s): no bounce below this approach.
    "restitution_velocity_threshold_m_per_s": Opt(0.2, "float"),
    # contactSlop (m).
    "contact_slop_m": Opt(1e-5, "float"),
    # warmStartingFactor (PyBullet sets 0.1).
    "warm_starting_factor": Opt(0.1, "float"),
    # solverResidualThreshold.
    "solver_residual_threshold": Opt(1e-7, "float"),
    # globalCFM.
    "global_cfm": Opt(0.0, "float"),
    # useSplitImpulse (its splitImpulsePenetrationThreshold left at -0.04 m).
    "split_impulse": Opt(True, "bool"),
    # changeDynamics(anisotropicFriction) on each wheel, (s, s, s): Bullet
    # scales each friction row's direction by it, so the friction a row can
    # carry is s times its coefficient; the wheel's lateralFriction is then
    # mu / s, so that the scene's mu is what acts (up to s times the clamp).
    "wheel_anisotropic_friction": Opt(1.0, "float"),
    # changeDynamics(contactStiffness, contactDamping) on each wheel
    # (N/m, N s/m): a compliant wheel-ground contact (its ERP and CFM from
    # them); none is Bullet's rigid contact.
    "wheel_contact_stiffness_damping": Opt(None, "pair"),
}
SOLVER_TYPES = {"si": pb.CONSTRAINT_SOLVER_LCP_SI, "pgs": pb.CONSTRAINT_SOLVER_LCP_PGS,
                "dantzig": pb.CONSTRAINT_SOLVER_LCP_DANTZIG}


class World(Base):
    """One PyBullet world with the robot, the ground and (once placed) the wall."""

    def __init__(self, msg):
        super().__init__(msg)
        self.client = pb.connect(pb.DIRECT)
        self.walls = []  # one plane body per wall, in the `wall` request's order
        self.last = None
        self.opts = read_options(msg, OPTIONS)
        self.settings = self.engine_settings(msg, self.opts)
        c = self.client
        pb.setGravity(0, 0, -float(msg["gravity_m_per_s2"]), physicsClientId=c)
        pb.setPhysicsEngineParameter(physicsClientId=c, **self.settings)
        self.ground = pb.createMultiBody(0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c),
                                         physicsClientId=c)
        self.load_robot(msg)

    @staticmethod
    def engine_settings(msg, o):
        """setPhysicsEngineParameter's arguments: the time step, and every
        option (its default or the request's). deterministicOverlappingPairs
        is on whatever the options: the harness requires bit-identical runs,
        and it changes only the order Bullet visits the pairs in."""
        return {
            "fixedTimeStep": float(msg["dt_s"]),
            "numSubSteps": 0,
            "numSolverIterations": o["solver_iterations"],
            "constraintSolverType": SOLVER_TYPES[o["constraint_solver"]],
            "enableConeFriction": int(o["cone_friction"]),
            "deterministicOverlappingPairs": 1,
            "restitutionVelocityThreshold": o["restitution_velocity_threshold_m_per_s"],
            "contactSlop": o["contact_slop_m"],
            "contactBreakingThreshold": o["contact_breaking_threshold_m"],
            "erp": o["erp"],
            "contactERP": o["contact_erp"],
            "frictionERP": o["friction_erp"],
            "warmStartingFactor": o["warm_starting_factor"],
            "solverResidualThreshold": o["solver_residual_threshold"],
            "globalCFM": o["global_cfm"],
            "useSplitImpulse": int(o["split_impulse"]),
        }

    def load_robot(self, msg):
        c = self.client
        text = msg["urdf"]
        if self.root == "held_level":
            text = hold_urdf(text, HOLD_LINK_MASS_KG, HOLD_LINK_INERTIA_KG_M2)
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
        """Bullet's combined friction is the product of the two bodies': the
        ground 1, each wheel mu / s with its friction rows scaled by s (the
        option `wheel_anisotropic_friction`, 1 by default)."""
        c = self.client
        scale = self.opts["wheel_anisotropic_friction"]
        if not scale > 0.0:
            raise Refused("option `wheel_anisotropic_friction` = %r: expected a number > 0" % scale)
        pb.changeDynamics(self.ground, -1, lateralFriction=1.0, restitution=0.0, physicsClientId=c)
        stiff = self.opts["wheel_contact_stiffness_damping"]
        for w in self.wheels:
            extra = {} if scale == 1.0 else {"anisotropicFriction": [scale] * 3}
            if stiff is not None:
                extra.update(contactStiffness=stiff[0], contactDamping=stiff[1])
            pb.changeDynamics(self.robot, w, lateralFriction=mu / scale, physicsClientId=c, **extra)
        self.ground_friction = scale * min(mu / scale, BULLET_MAX_FRICTION)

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
        out = empty_pair()
        if other is None:
            return out
        for cp in pb.getContactPoints(self.robot, other, link, -1, physicsClientId=c):
            jn = cp[9] * self.dt
            n = cp[7]  # contact normal on B (the other body), pointing towards A (the robot)
            # The friction on the robot along Bullet's two lateral directions
            # (lateralFriction1 along lateralFrictionDir1, 2 along 2): the
            # impact's momentum residual checks the sign. A direction is
            # unit unless anisotropic friction scaled it (by s, the row's
            # impulse then s times what it reports), so the friction is
            # their vector sum, never the reported values' magnitude.
            f1, d1, f2, d2 = cp[10] * self.dt, cp[11], cp[12] * self.dt, cp[13]
            ft = [f1 * d1[k] + f2 * d2[k] for k in range(3)]
            jt = math.sqrt(sum(x * x for x in ft))
            if jn != 0.0 or jt != 0.0:
                out["points"] += 1
            out["normal_n_s"] += jn
            out["tangential_n_s"] += jt
            f = [jn * n[k] + ft[k] for k in range(3)]
            for k in range(3):
                out["normal_on_first_in_world"][k] += jn * n[k]
                out["tangential_on_first_in_world"][k] += ft[k]
            r = cp[5]  # positionOnA: the point on the robot's link
            m = out["moment_on_first_about_origin_in_world"]
            for k in range(3):
                u, v = (k + 1) % 3, (k + 2) % 3
                m[k] += r[u] * f[v] - r[v] * f[u]
        return out

    def readings(self):
        c = self.client
        bodies = [body_reading(name, self.frame(self.links[name])) for name in self.bodies]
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

    def set_dt(self, dt):
        self.dt = dt
        self.settings["fixedTimeStep"] = dt
        pb.setPhysicsEngineParameter(fixedTimeStep=dt, physicsClientId=self.client)

    def set_push(self, impulse, point):
        """Applied as a force over the next step."""
        self.push = ([j / self.dt for j in impulse], point)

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
        walls = check_walls(msg)
        for wall in self.walls:
            pb.removeBody(wall, physicsClientId=c)
        self.walls = []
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
            "options": self.opts,
            "ground_friction_in_force": self.ground_friction,
            "friction_clamp": BULLET_MAX_FRICTION,
            "rest_settle_s": REST_SETTLE_S,
            "linear_damping": 0.0,
            "angular_damping": 0.0,
            "max_joint_velocity_rad_per_s": 1e4,
            "joint_damping": float(self.msg.get("joint_damping", 0.0)),
            "inertia": "from the file (URDF_USE_INERTIA_FROM_FILE)",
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


if __name__ == "__main__":
    serve(Engine("pybullet", ENGINE_VERSION, ADAPTER, World, options=OPTIONS), PROTOCOL_OUT)
