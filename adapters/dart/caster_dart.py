#!/usr/bin/env python3
"""The `dart` subject: DART 6.20.0 (dartpy) behind the caster-validate subject protocol.

The harness starts this script as a child process and speaks the protocol of
docs/subject-protocol.md (version 4) over its stdin and stdout (the loop is
adapters/protocol/caster_protocol.py, shared with the Bullet adapter).

The robot is the URDF that `caster export urdf` writes, parsed by DART's
`DartLoader` into a skeleton with a `FreeJoint` root (free root), or with the
platform on a prismatic x, y, z and yaw chain from the world (held-level
root). DART's contact is its `BoxedLcpConstraintSolver` (by default Dantzig's
pivoting LCP, PGS when it fails) over every contact point, with ERP 0.01 and
CFM 1e-5 built in; friction
is two directions boxed by μ times the normal impulse (a pyramid, not a
cone), the two bodies' coefficients combined by their minimum; restitution is
the product of the two bodies' coefficients, applied as a velocity target
only above 0.1 m/s of approach (DART_BOUNCING_VELOCITY_THRESHOLD). Written
with what was measured in docs/engines.md ("DART").

DART's own settings (its LCP solvers, split impulse, the collision detector)
are at DART's defaults unless the build request's `options` (protocol
version 4) set them: `OPTIONS` lists each with its default.
"""

import math
import os
import sys

import dartpy as dart
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "protocol"))
from caster_protocol import (  # noqa: E402
    HOLD_LINK_INERTIA_KG_M2, HOLD_LINK_MASS_KG, MAX_WALLS, REST_SETTLE_S, Base, Engine, Opt, Refused,
    add_impulse, body_reading, check_walls, empty_pair, hold_urdf, read_options, serve,
)

ADAPTER = "caster_dart.py 4"
ENGINE_VERSION = dart.__version__

# The ground's and a wall's box: half a metre thick, far wider than any scene.
GROUND_SIZE_M = (100.0, 100.0, 1.0)
WALL_THICKNESS_M = 1.0
WALL_WIDTH_M = 100.0
# DART combines friction by the minimum of the two bodies' coefficients: the
# ground and the walls carry one far above any scene's, so the wheels' (the
# scene's combined μ) and the wall's (the request's) are the ones in force.
OTHER_FRICTION = 1e9
# DART's own settings the adapter takes (protocol version 4), each at the
# value a new dartpy World has. What a dartpy release binds decides which
# it takes: dartpy 6.19 binds neither the secondary LCP solver nor split
# impulse nor ODE's detector (measured on 6.19.5; DART itself has them),
# so there the adapter offers the detector among FCL, DART's and Bullet's
# and nothing else, and every default is the engine's own, untouched.
_SOLVER = dart.constraint.BoxedLcpConstraintSolver
BINDS_SECONDARY_SOLVER = hasattr(_SOLVER, "getSecondaryBoxedLcpSolver")
BINDS_SPLIT_IMPULSE = hasattr(_SOLVER, "setSplitImpulseEnabled")
DETECTORS = {name: cls for name, cls in
             {"fcl": "FCLCollisionDetector", "dart": "DARTCollisionDetector",
              "bullet": "BulletCollisionDetector", "ode": "OdeCollisionDetector"}.items()
             if hasattr(dart.collision, cls)}
OPTIONS = {
    # The constraint solver's boxed LCP solvers: the primary, then the
    # secondary DART falls back to when the primary fails (`+`), or the
    # primary alone (DART then zeroes a step's impulses when it fails):
    # Dantzig's pivoting method with PGS behind it is DART's default.
    "lcp_solvers": Opt("dantzig+pgs", "str", ["dantzig+pgs", "dantzig", "pgs", "pgs+dantzig"]),
    # PgsBoxedLcpSolver's options (mMaxIteration, mDeltaXThreshold,
    # mRelativeDeltaXTolerance), for PGS as either solver.
    "pgs_max_iterations": Opt(30, "int"),
    "pgs_delta_x_threshold": Opt(1e-6, "float"),
    "pgs_relative_delta_x_tolerance": Opt(1e-3, "float"),
    # Split impulse: penetration corrected in a pass of its own, so that
    # the correction's velocity (DART's ERP, up to 1e-3 m/s) is not left in
    # the bodies' velocities (measured: without it a free robot at rest
    # rocks at 9.6e-3 m/s, over the conformance suite's 1e-3). Off in DART.
    "split_impulse": Opt(False, "bool"),
    # The collision detector: FCL (DART's default), DART's own, Bullet's or ODE's.
    "collision_detector": Opt("fcl", "str", list(DETECTORS)),
}
if not BINDS_SECONDARY_SOLVER:
    for _name in ("lcp_solvers", "pgs_max_iterations", "pgs_delta_x_threshold",
                  "pgs_relative_delta_x_tolerance"):
        del OPTIONS[_name]
if not BINDS_SPLIT_IMPULSE:
    del OPTIONS["split_impulse"]
# The constants DART builds its contacts with (dart/constraint/ContactConstraint.cpp),
# written into the record because dartpy cannot change them.
DART_CONTACT = {"error_reduction_parameter": 0.01, "max_error_reduction_velocity_m_per_s": 1e-3,
                "constraint_force_mixing": 1e-5, "error_allowance_m": 0.0,
                "bouncing_velocity_threshold_m_per_s": 0.1}


def quat_of(rotation):
    """Unit quaternion (x, y, z, w) of a 3×3 rotation matrix."""
    m = rotation
    t = m[0][0] + m[1][1] + m[2][2]
    if t > 0.0:
        s = 0.5 / math.sqrt(t + 1.0)
        return [(m[2][1] - m[1][2]) * s, (m[0][2] - m[2][0]) * s, (m[1][0] - m[0][1]) * s, 0.25 / s]
    i = max(range(3), key=lambda k: m[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + m[i][i] - m[j][j] - m[k][k])
    q = [0.0, 0.0, 0.0, 0.0]
    q[i] = 0.25 * s
    q[j] = (m[j][i] + m[i][j]) / s
    q[k] = (m[k][i] + m[i][k]) / s
    q[3] = (m[k][j] - m[j][k]) / s
    return q


def key(body):
    """A body node's identity across dartpy's wrappers: its skeleton's and its own name."""
    return (body.getSkeleton().getName(), body.getName())


def box_body(name, size):
    """A welded skeleton with one box that collides and has dynamics properties."""
    skel = dart.dynamics.Skeleton(name)
    joint, body = skel.createWeldJointAndBodyNodePair()
    node = body.createShapeNode(dart.dynamics.BoxShape(list(size)))
    node.createCollisionAspect()
    node.createDynamicsAspect()
    return skel, joint, body, node


def place_weld(joint, rotation, translation):
    tf = dart.math.Isometry3()
    tf.set_rotation(np.array(rotation, dtype=float))
    tf.set_translation(list(translation))
    joint.setTransformFromParentBodyNode(tf)


class World(Base):
    """One DART world with the robot, the ground and the walls."""

    def __init__(self, msg):
        super().__init__(msg)
        self.opts = read_options(msg, OPTIONS)
        self.world = dart.simulation.World()
        self.world.setGravity([0.0, 0.0, -float(msg["gravity_m_per_s2"])])
        self.world.setTimeStep(self.dt)
        self.set_solver(self.opts)
        # dartpy hands out copies of the solver's collision option, which
        # share its filter (a BodyNodeCollisionFilter): that filter is the
        # one to add pairs to.
        self.filter = self.world.getConstraintSolver().getCollisionOption().collisionFilter
        self.ground, joint, self.ground_body, node = box_body("ground", GROUND_SIZE_M)
        place_weld(joint, np.eye(3), (0.0, 0.0, -0.5 * GROUND_SIZE_M[2]))
        node.getDynamicsAspect().setFrictionCoeff(OTHER_FRICTION)
        node.getDynamicsAspect().setRestitutionCoeff(0.0)
        self.world.addSkeleton(self.ground)
        self.walls = [self.parked_wall(k) for k in range(MAX_WALLS)]
        self.placed = 0
        self.load_robot(msg)

    def set_solver(self, o):
        """The options' detector, LCP solvers, PGS options and split impulse
        (those this dartpy binds: `OPTIONS`)."""
        cs = self.world.getConstraintSolver()
        if o["collision_detector"] != "fcl":
            cs.setCollisionDetector(getattr(dart.collision, DETECTORS[o["collision_detector"]])())
        if "lcp_solvers" in o:
            self.set_lcp_solvers(cs, o)
        if "split_impulse" in o:
            cs.setSplitImpulseEnabled(o["split_impulse"])

    @staticmethod
    def set_lcp_solvers(cs, o):
        """The primary and secondary LCP solvers and PGS's options."""
        # dartpy 6.20 constructs neither solver: a new world's constraint
        # solver holds one of each (Dantzig primary, PGS secondary), and
        # the options arrange those two.
        solvers = {"dantzig": cs.getBoxedLcpSolver(), "pgs": cs.getSecondaryBoxedLcpSolver()}
        pgs_option = dart.constraint.PgsBoxedLcpSolverOption()
        pgs_option.mMaxIteration = o["pgs_max_iterations"]
        pgs_option.mDeltaXThreshold = o["pgs_delta_x_threshold"]
        pgs_option.mRelativeDeltaXTolerance = o["pgs_relative_delta_x_tolerance"]
        solvers["pgs"].setOption(pgs_option)
        primary, _, secondary = o["lcp_solvers"].partition("+")
        secondary = secondary or "none"
        # DART ignores a primary that is the secondary of the moment (it
        # warns): the secondary goes first.
        cs.setSecondaryBoxedLcpSolver(None)
        cs.setBoxedLcpSolver(solvers[primary])
        cs.setSecondaryBoxedLcpSolver(None if secondary == "none" else solvers[secondary])
        got = (cs.getBoxedLcpSolver().getType(),
               cs.getSecondaryBoxedLcpSolver().getType() if cs.getSecondaryBoxedLcpSolver() else "none")
        want = (type(solvers[primary]).__name__,
                type(solvers[secondary]).__name__ if secondary != "none" else "none")
        if got != want:
            raise Refused("DART did not take the LCP solvers %s: it has %s" % (want, got))

    def parked_wall(self, k):
        """A wall box far below the ground, touching nothing, until a `wall` request."""
        skel, joint, body, node = box_body("wall_%d" % (k + 1),
                                           (WALL_THICKNESS_M, WALL_WIDTH_M, WALL_WIDTH_M))
        place_weld(joint, np.eye(3), (0.0, 0.0, -1e3 - 200.0 * k))
        self.world.addSkeleton(skel)
        self.filter.addBodyNodePairToBlackList(body, self.ground_body)
        return {"skel": skel, "joint": joint, "body": body, "node": node}

    def load_robot(self, msg):
        text = msg["urdf"]
        if self.root == "held_level":
            text = hold_urdf(text, HOLD_LINK_MASS_KG, HOLD_LINK_INERTIA_KG_M2)
        robot = dart.utils.DartLoader().parseSkeletonString(text, "")
        if robot is None:
            raise Refused("DART's URDF loader refused the URDF")
        self.robot = robot
        self.world.addSkeleton(robot)
        roles = msg["roles"]
        self.links = {robot.getBodyNode(i).getName(): robot.getBodyNode(i)
                      for i in range(robot.getNumBodyNodes())}
        for name in [roles["bumper"]] + roles["wheels"] + msg["bodies"]:
            if name not in self.links:
                raise Refused("the URDF has no link `%s`" % name)
        self.bodies = [self.links[n] for n in msg["bodies"]]
        self.bumper = self.links[roles["bumper"]]
        self.wheels = [self.links[n] for n in roles["wheels"]]
        self.platform = self.links["platform"]
        joint = {robot.getJoint(i).getName(): robot.getJoint(i) for i in range(robot.getNumJoints())}
        self.steer = [joint[n] for n in msg["steering_joints"]]
        self.spin = [joint[n] for n in msg["wheel_joints"]]
        self.hold = [joint[n] for n in ("hold_x", "hold_y", "hold_z", "hold_yaw")] \
            if self.root == "held_level" else []
        self.passive(float(msg.get("joint_damping", 0.0)))
        self.filter_contacts()
        self.set_friction(float(msg["ground_friction"]))
        self.place(msg["pose"])

    def passive(self, damping):
        """No damping but the scene's, no springs, no limits enforced, no sleeping."""
        for i in range(self.robot.getNumJoints()):
            j = self.robot.getJoint(i)
            j.setLimitEnforcement(False)
            for k in range(j.getNumDofs()):
                j.setDampingCoefficient(k, 0.0 if j in self.hold else damping)
                j.setSpringStiffness(k, 0.0)
                j.setCoulombFriction(k, 0.0)
        # Sleeping came with dartpy 6.19 (6.18 binds no deactivation
        # options: nothing sleeps there).
        if hasattr(self.world, "getDeactivationOptions"):
            self.world.getDeactivationOptions().mEnabled = False

    def filter_contacts(self):
        """The bumper touches only walls, the wheels only the ground."""
        for body in self.links.values():
            if body not in self.wheels:
                self.filter.addBodyNodePairToBlackList(body, self.ground_body)
            for wall in self.walls:
                if body is not self.bumper:
                    self.filter.addBodyNodePairToBlackList(body, wall["body"])

    def shape_nodes(self, body):
        return [body.getShapeNode(i) for i in range(body.getNumShapeNodes())]

    def set_friction(self, mu):
        for w in self.wheels:
            for node in self.shape_nodes(w):
                node.getDynamicsAspect().setFrictionCoeff(mu)
                node.getDynamicsAspect().setRestitutionCoeff(0.0)
        self.ground_friction = mu

    def place(self, pose):
        """The platform frame at `position_m` with heading `heading_rad`, every joint at zero."""
        x, y, z = [float(v) for v in pose["position_m"]]
        h = float(pose["heading_rad"])
        q = np.zeros(self.robot.getNumDofs())
        if self.root == "held_level":
            for j, value in zip(self.hold, (x, y, z, h)):
                q[j.getIndexInSkeleton(0)] = value
        else:
            # FreeJoint coordinates: the rotation vector, then the translation.
            q[2] = h
            q[3:6] = [x, y, z]
        self.robot.setPositions(q)
        self.robot.setVelocities(np.zeros(self.robot.getNumDofs()))

    # --- reads ---------------------------------------------------------------

    def frame(self, body):
        """World pose of a link's frame, and its origin's linear and angular velocity."""
        tf = body.getWorldTransform()
        p = [float(v) for v in tf.translation()]
        q = quat_of(tf.rotation().tolist())
        v = [float(x) for x in body.getLinearVelocity()]
        w = [float(x) for x in body.getAngularVelocity()]
        return p, q, v, w

    def pair_impulse(self, body, other):
        """The last step's impulses between robot link `body` (first) and body `other`."""
        out = empty_pair()
        result = self.world.getLastCollisionResult()
        first, second = key(body), key(other)
        for k in range(result.getNumContacts()):
            c = result.getContact(k)
            a = key(c.collisionObject1.getShapeFrame().asShapeNode().getBodyNodePtr())
            b = key(c.collisionObject2.getShapeFrame().asShapeNode().getBodyNodePtr())
            if (a, b) == (first, second):
                sign = 1.0
            elif (b, a) == (first, second):
                sign = -1.0
            else:
                continue
            add_impulse(out, [float(x) for x in c.point],
                        [sign * float(x) * self.dt for x in c.force],
                        [float(x) for x in c.normal])
        return out

    def readings(self):
        bodies = [body_reading(name, self.frame(body))
                  for name, body in zip(self.msg["bodies"], self.bodies)]
        walls = [self.pair_impulse(self.bumper, self.walls[k]["body"]) if k < self.placed
                 else empty_pair() for k in range(MAX_WALLS)]
        return {
            "time_s": self.time_s,
            "bodies": bodies,
            "steering_rad": [float(j.getPosition(0)) for j in self.steer],
            "steering_rate_rad_per_s": [float(j.getVelocity(0)) for j in self.steer],
            "wheel_rate_rad_per_s": [float(j.getVelocity(0)) for j in self.spin],
            "kinetic_energy_j": float(self.robot.computeKineticEnergy()),
            "walls": walls,
            "wheels": [self.pair_impulse(w, self.ground_body) for w in self.wheels],
        }

    # --- drive ---------------------------------------------------------------

    def step(self, n):
        for _ in range(n):
            if self.push is not None:
                force, point = self.push
                self.platform.addExtForce(force, point, False, False)
                self.push = None
            self.world.step()
            self.time_s += self.dt

    def set_push(self, impulse, point):
        """Applied as a force over the next step."""
        self.push = (np.array([j / self.dt for j in impulse]), np.array(point))

    def set_dt(self, dt):
        self.dt = dt
        self.world.setTimeStep(dt)

    def set_velocity(self, nu):
        """The 12 velocities: platform frame origin velocity and angular velocity
        (platform frame), then steering and wheel rates."""
        dq = np.array(self.robot.getVelocities())
        if self.root == "held_level":
            r = np.array(self.platform.getWorldTransform().rotation())
            v_world = r @ np.array(nu[0:3])
            w_world = r @ np.array(nu[3:6])
            for j, rate in zip(self.hold, (v_world[0], v_world[1], v_world[2], w_world[2])):
                dq[j.getIndexInSkeleton(0)] = rate
        for j, rate in zip(self.steer + self.spin, nu[6:12]):
            dq[j.getIndexInSkeleton(0)] = rate
        self.robot.setVelocities(dq)
        if self.root == "free":
            # The root joint's own velocities are world-frame: set the frame's
            # angular, then its origin's linear velocity (each keeps the other).
            r = np.array(self.platform.getWorldTransform().rotation())
            root = self.robot.getRootJoint()
            root.setAngularVelocity(r @ np.array(nu[3:6]))
            root.setLinearVelocity(r @ np.array(nu[0:3]))

    def stop(self):
        self.robot.setVelocities(np.zeros(self.robot.getNumDofs()))

    def rest(self):
        """Settle on the wheels for REST_SETTLE_S with the joints and horizontal motion held; clock kept."""
        z0 = self.frame(self.platform)[0][2]
        steps = max(1, int(round(REST_SETTLE_S / self.dt)))
        for _ in range(steps):
            self.world.step()
            _, q, v, w = self.frame(self.platform)
            r = np.array(self.platform.getWorldTransform().rotation())
            vb, wb = r.T @ np.array(v), r.T @ np.array(w)
            self.set_velocity([0.0, 0.0, vb[2], wb[0], wb[1], 0.0] + [0.0] * 6)
        self.stop()
        self.world.setTime(0.0)
        p, _, _, _ = self.frame(self.platform)
        z = np.array(self.platform.getWorldTransform().rotation())[:, 2]
        return {"method": "settled", "steps": steps, "platform_drop_m": z0 - p[2],
                "platform_tilt_rad": [math.atan2(-z[1], z[2]), math.atan2(z[0], z[2])]}

    def set_wall(self, msg):
        """Every wall of the request's list, in its order; the others parked."""
        walls = check_walls(msg)
        for k, wall in enumerate(self.walls):
            if k < len(walls):
                self.one_wall(wall, walls[k])
            else:
                place_weld(wall["joint"], np.eye(3), (0.0, 0.0, -1e3 - 200.0 * k))
        self.placed = len(walls)

    def one_wall(self, wall, w):
        """The box's face through the wall's point, facing along its inward normal."""
        nx, ny = [float(v) for v in w["normal_in_world"]]
        px, py = [float(v) for v in w["point_m"]]
        # Box x along the normal, y along the wall, z up; its centre half a
        # thickness behind the face.
        rot = [[nx, -ny, 0.0], [ny, nx, 0.0], [0.0, 0.0, 1.0]]
        half = 0.5 * WALL_THICKNESS_M
        place_weld(wall["joint"], rot, (px - half * nx, py - half * ny, 0.0))
        aspect = wall["node"].getDynamicsAspect()
        # Products of restitution (the bumper's is 1) and minima of friction
        # (the request's is already combined with the bumper's).
        aspect.setRestitutionCoeff(float(w["restitution"]))
        aspect.setFrictionCoeff(float(w["friction"]))
        for node in self.shape_nodes(self.bumper):
            node.getDynamicsAspect().setRestitutionCoeff(1.0)
            node.getDynamicsAspect().setFrictionCoeff(OTHER_FRICTION)

    def record(self):
        cs = self.world.getConstraintSolver()
        unbound = "not bound by dartpy %s" % ENGINE_VERSION
        secondary = cs.getSecondaryBoxedLcpSolver() if BINDS_SECONDARY_SOLVER else None
        s = {
            "dt_s": self.dt,
            "options": self.opts,
            "collision_detector": type(cs.getCollisionDetector()).__name__,
            "constraint_solver": type(cs).__name__,
            "lcp_solver": type(cs.getBoxedLcpSolver()).__name__,
            "secondary_lcp_solver": (type(secondary).__name__ if secondary is not None
                                     else None if BINDS_SECONDARY_SOLVER else unbound),
            "friction": "two directions, each boxed by mu times the normal impulse (a pyramid); minimum of the two bodies' coefficients",
            "restitution": "product of the two bodies' coefficients (wall e times bumper 1), a velocity target above the bouncing threshold",
            "ground_friction_in_force": self.ground_friction,
            "rest_settle_s": REST_SETTLE_S,
            "joint_damping": float(self.msg.get("joint_damping", 0.0)),
            "limits_enforced": False,
            "split_impulse": bool(cs.isSplitImpulseEnabled()) if BINDS_SPLIT_IMPULSE else unbound,
            "sleeping": False,
            "root": self.root,
        }
        s.update(DART_CONTACT)
        if self.root == "held_level":
            s["hold"] = "prismatic x, y, z and a yaw joint from the world, each hold link %g kg" % HOLD_LINK_MASS_KG
        return {"engine": "dartpy", "version": ENGINE_VERSION, "multibody": "dart::dynamics::Skeleton (articulated body algorithm)",
                "settings": s}

    def save(self):
        return {"time_s": self.time_s,
                "positions": [float(x) for x in self.robot.getPositions()],
                "velocities": [float(x) for x in self.robot.getVelocities()]}

    def restore(self, state):
        self.time_s = float(state["time_s"])
        self.robot.setPositions(np.array(state["positions"], dtype=float))
        self.robot.setVelocities(np.array(state["velocities"], dtype=float))

    def close(self):
        # One skeleton at a time: dartpy 6.19 binds removeAllSkeletons but
        # cannot convert what it returns (a std::set) and raises TypeError.
        for i in reversed(range(self.world.getNumSkeletons())):
            self.world.removeSkeleton(self.world.getSkeleton(i))


if __name__ == "__main__":
    serve(Engine("dartpy", ENGINE_VERSION, ADAPTER, World, options=OPTIONS), sys.stdout)
