#!/usr/bin/env python3
"""The `newton-*` subjects: Newton 1.9.0 (on NVIDIA Warp, CPU device) behind the
caster-validate subject protocol, one subject per rigid solver.

The harness starts this script as a child process with the solver's name as
its one argument (`caster_newton.py steel`) and speaks the protocol of
docs/subject-protocol.md (version 4) over its stdin and stdout (the loop is
adapters/protocol/caster_protocol.py, shared with the other adapters).

The robot is the URDF that `caster export urdf` writes, read by Newton's
`ModelBuilder.add_urdf` into one articulation: a FREE joint at the root (free
root), or a D6 joint of three translations and a yaw (held-level root: no
hold links, no mass added). The ground is Newton's ground plane, each wall a
static box; contacts are Newton's `CollisionPipeline` (GJK/MPR, the default
broad phase) with the pairs the scenes leave out filtered by shape pair.
Newton computes in float32 (Warp's `float`): every reading is a float32
widened, so the subjects' agreement floor is float32's, as `rapier-urdf-f32`'s.

Newton combines the two shapes' friction and restitution by their mean
(Steel: `0.5 * (mu_a + mu_b)`; restitution the mean of both, clamped to
[0, 1], applied above the solver's `restitution_velocity_threshold`): the
adapter gives both shapes of a pair the coefficient in force, so the mean is
it. The impulses are the solver's own: the `CONTACT_F` observable (the force
on shape 0's body of each rigid contact, from the step's solved impulses
divided by dt) times dt. A solver that offers no `CONTACT_F` is refused at
`build`, never approximated.

Each solver's own settings are at Newton's defaults unless the build
request's `options` set them (`SOLVERS[...].options` lists each with its
default). Measured in docs/engines.md ("Newton").
"""

import math
import os
import sys

# The protocol's stream is a copy of stdout taken before Warp loads: Warp
# prints (its CUDA warning, its kernel builds) to file descriptor 1, which
# from here on is stderr's.
PROTOCOL_OUT = os.fdopen(os.dup(1), "w")
# Warp's compiled kernels are kept beside the interpreter's environment
# (scripts/install-newton.sh fills it once), unless WARP_CACHE_PATH says where.
os.environ.setdefault("WARP_CACHE_PATH", os.path.join(sys.prefix, "warp-cache"))
os.dup2(2, 1)
sys.stdout = sys.stderr

import numpy as np  # noqa: E402
import warp as wp  # noqa: E402

wp.config.quiet = True
import newton  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "protocol"))
from caster_protocol import (  # noqa: E402
    MAX_WALLS, Base, Engine, Opt, Refused, add_impulse, body_reading, check_walls,
    empty_pair, read_options, serve,
)

ADAPTER = "caster_newton.py 1"
ENGINE_VERSION = newton.__version__
DEVICE = "cpu"

# A wall's box: a metre thick, far wider than any scene; parked far below
# the ground until a `wall` request places it.
WALL_HALF_THICKNESS_M = 0.5
WALL_HALF_WIDTH_M = 50.0
PARK_Z_M = -1e3


class Solver:
    """One Newton rigid solver as a subject: how it is made, the options it
    takes (each at Newton's default) and whether it reports contact forces."""

    def __init__(self, cls, options, note):
        self.cls = cls
        self.options = options
        self.note = note

    def make(self, model, opts):
        given = {k: v for k, v in opts.items() if v is not None}
        return getattr(newton.solvers, self.cls)(model, **given)


SOLVERS = {
    # Reduced coordinates (CRBA, a factored joint-space mass matrix),
    # contacts as PGS rows in impulse space, restitution by the mean.
    "steel": Solver("SolverSteel", {
        "iterations": Opt(12, "int"),
        "friction_mode": Opt("fixed_normal", "str",
                             ["fixed_normal", "bisection", "bisection_desaxce", "coulomb_newton"]),
        "restitution_velocity_threshold": Opt(0.5, "float"),
        "baumgarte": Opt(0.2, "float"),
        "cfm": Opt(1e-6, "float"),
        "contact_warmstart": Opt(False, "bool"),
        "velocity_iterations": Opt(0, "int"),
    }, "reduced coordinates, PGS contact rows in impulse space"),
}


def heading_quat(h):
    return wp.quat_from_axis_angle(wp.vec3(0.0, 0.0, 1.0), float(h))


def quat_to_matrix(q):
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


class World(Base):
    """One Newton model with the robot, the ground plane and the walls, and a solver."""

    def __init__(self, msg, solver):
        super().__init__(msg)
        self.kind = solver
        self.opts = read_options(msg, solver.options)
        self.gravity = float(msg["gravity_m_per_s2"])
        self.mu = float(msg["ground_friction"])
        self.damping = float(msg.get("joint_damping", 0.0))
        builder = self.builder(msg)
        self.model = builder.finalize(device=DEVICE)
        self.index(msg)
        self.solver = solver.make(self.model, self.opts)
        if "contact_f" not in {str(k) for k in self.solver.supported_observables} and \
                newton.solvers.SolverBase.ObservableKind.CONTACT_F not in self.solver.supported_observables:
            raise Refused("Newton's %s reports no contact forces (no CONTACT_F observable)" % solver.cls)
        self.pipe = newton.CollisionPipeline(self.model)
        self.contacts = self.pipe.contacts()
        self.obs = self.solver.observables(
            {newton.solvers.SolverBase.ObservableKind.CONTACT_F}, contacts=self.contacts)
        self.control = self.model.control()
        self.state = self.model.state()
        self.next = self.model.state()
        self.placed = 0
        self.stepped = False
        self.place(msg["pose"])

    # --- the model -----------------------------------------------------------

    def builder(self, msg):
        b = newton.ModelBuilder(up_axis=newton.Axis.Z, gravity=(0.0, 0.0, -self.gravity))
        cfg = b.default_shape_cfg
        # No torsional or rolling friction (the scenes have none): sliding only.
        cfg.mu_torsional = 0.0
        cfg.mu_rolling = 0.0
        cfg.restitution = 0.0
        cfg.mu = self.mu
        b.default_joint_cfg.armature = 0.0
        if self.root == "free":
            b.add_urdf(msg["urdf"], floating=True, enable_self_collisions=False)
        else:
            Dof = newton.ModelBuilder.JointDofConfig
            b.add_urdf(msg["urdf"], enable_self_collisions=False, base_joint={
                "joint_type": newton.JointType.D6,
                "linear_axes": [Dof(axis=newton.Axis.X), Dof(axis=newton.Axis.Y), Dof(axis=newton.Axis.Z)],
                "angular_axes": [Dof(axis=newton.Axis.Z)],
            })
        self.robot_shapes = list(range(b.shape_count))
        self.robot_set = set(self.robot_shapes)
        self.ground = b.add_ground_plane(cfg=newton.ModelBuilder.ShapeConfig(
            mu=self.mu, restitution=0.0, mu_torsional=0.0, mu_rolling=0.0))
        self.wall_shapes = [b.add_shape_box(
            body=-1, xform=self.parked(k), hx=WALL_HALF_THICKNESS_M, hy=WALL_HALF_WIDTH_M,
            hz=WALL_HALF_WIDTH_M, cfg=newton.ModelBuilder.ShapeConfig(
                mu=0.0, restitution=0.0, mu_torsional=0.0, mu_rolling=0.0))
            for k in range(MAX_WALLS)]
        self.filter(b, msg)
        return b

    @staticmethod
    def parked(k):
        return wp.transform((0.0, 0.0, PARK_Z_M - 200.0 * k), wp.quat_identity())

    def filter(self, b, msg):
        """The bumper touches only walls, the wheels only the ground; nothing else touches."""
        labels = {b.body_label[i].rsplit("/", 1)[-1]: i for i in range(b.body_count)}
        bumper = labels[msg["roles"]["bumper"]]
        wheels = {labels[n] for n in msg["roles"]["wheels"]}
        for s in self.robot_shapes:
            body = b.shape_body[s]
            if body != bumper:
                for w in self.wall_shapes:
                    b.add_shape_collision_filter_pair(s, w)
            if body not in wheels:
                b.add_shape_collision_filter_pair(s, self.ground)
        for w in self.wall_shapes:
            b.add_shape_collision_filter_pair(w, self.ground)
        self.bumper_shapes = [s for s in self.robot_shapes if b.shape_body[s] == bumper]
        self.wheel_shapes = [[s for s in self.robot_shapes if b.shape_body[s] == labels[n]]
                             for n in msg["roles"]["wheels"]]

    def index(self, msg):
        """Bodies and joints by their URDF names; the material arrays."""
        m = self.model
        bodies = {label.rsplit("/", 1)[-1]: i for i, label in enumerate(m.body_label)}
        joints = {label.rsplit("/", 1)[-1]: i for i, label in enumerate(m.joint_label)}
        for name in [msg["roles"]["bumper"]] + msg["roles"]["wheels"] + msg["bodies"]:
            if name not in bodies:
                raise Refused("the URDF has no link `%s`" % name)
        self.bodies = [bodies[n] for n in msg["bodies"]]
        self.platform = bodies["platform"]
        qd_start = m.joint_qd_start.numpy()
        q_start = m.joint_q_start.numpy()
        for name in msg["steering_joints"] + msg["wheel_joints"]:
            if name not in joints:
                raise Refused("the URDF has no joint `%s`" % name)
        self.steer_qd = [int(qd_start[joints[n]]) for n in msg["steering_joints"]]
        self.spin_qd = [int(qd_start[joints[n]]) for n in msg["wheel_joints"]]
        self.steer_q = [int(q_start[joints[n]]) for n in msg["steering_joints"]]
        roots = [j for j, label in enumerate(m.joint_label) if m.joint_parent.numpy()[j] == -1]
        self.root_q = int(q_start[roots[0]])
        self.root_qd = int(qd_start[roots[0]])
        self.com = m.body_com.numpy().astype(float)
        self.passive()

    def passive(self):
        """No damping but the scene's on the six chain joints, no drives, no limits."""
        m = self.model
        damping = m.joint_damping.numpy()
        damping[:] = 0.0
        for k in self.steer_qd + self.spin_qd:
            damping[k] = self.damping
        m.joint_damping.assign(damping)
        for name in ("joint_target_ke", "joint_target_kd", "joint_armature"):
            arr = getattr(m, name)
            arr.assign(np.zeros_like(arr.numpy()))

    # --- placement -----------------------------------------------------------

    def place(self, pose):
        """The platform frame at `position_m` with heading `heading_rad`, every joint at zero."""
        x, y, z = [float(v) for v in pose["position_m"]]
        h = float(pose["heading_rad"])
        q = np.zeros(self.model.joint_coord_count, dtype=np.float32)
        if self.root == "free":
            qz = heading_quat(h)
            q[self.root_q:self.root_q + 7] = [x, y, z, qz[0], qz[1], qz[2], qz[3]]
        else:
            q[self.root_q:self.root_q + 4] = [x, y, z, h]
        self.set_joints(q, np.zeros(self.model.joint_dof_count, dtype=np.float32))

    def set_joints(self, q, qd):
        for s in (self.state, self.next):
            s.joint_q.assign(q)
            s.joint_qd.assign(qd)
            newton.eval_fk(self.model, s.joint_q, s.joint_qd, s)
        self.stepped = False
        self.__dict__.pop("_frames", None)

    # --- reads ---------------------------------------------------------------

    def frames(self):
        """Every body's world pose (x, y, z, w) and its frame origin's velocity."""
        if not hasattr(self, "_frames"):
            bq = self.state.body_q.numpy().astype(float)
            bqd = self.state.body_qd.numpy().astype(float)
            out = []
            for i in range(len(bq)):
                p, q = bq[i, :3], bq[i, 3:7]
                v_com, w = bqd[i, :3], bqd[i, 3:6]
                # body_qd's linear part is the centre of mass's velocity.
                v = v_com - np.cross(w, quat_to_matrix(q) @ self.com[i])
                out.append((list(p), list(q), list(v), list(w)))
            self._frames = out
        return self._frames

    def pair_impulses(self):
        """The last step's impulses: per wall and per wheel, on the robot."""
        walls = [empty_pair() for _ in range(MAX_WALLS)]
        wheels = [empty_pair() for _ in self.wheel_shapes]
        if not self.stepped:
            return walls, wheels
        c = self.contacts
        n = int(c.rigid_contact_count.numpy()[0])
        if n == 0:
            return walls, wheels
        s0 = c.rigid_contact_shape0.numpy()[:n]
        s1 = c.rigid_contact_shape1.numpy()[:n]
        p0 = c.rigid_contact_point0.numpy()[:n].astype(float)
        p1 = c.rigid_contact_point1.numpy()[:n].astype(float)
        m0 = c.rigid_contact_margin0.numpy()[:n].astype(float)
        m1 = c.rigid_contact_margin1.numpy()[:n].astype(float)
        normal = c.rigid_contact_normal.numpy()[:n].astype(float)
        force = self.obs.contact_f.numpy()[:n].astype(float)
        body_q = self.contact_body_q
        shape_body = self.model.shape_body.numpy()
        for k in range(n):
            a, b = int(s0[k]), int(s1[k])
            robot_first = a in self.robot_set
            robot, other = (a, b) if robot_first else (b, a)
            if robot not in self.robot_set:
                continue
            nk = normal[k]
            if robot_first:
                r = self.to_world(body_q, shape_body[a], p0[k]) + m0[k] * nk
                impulse = force[k, :3] * self.dt
            else:
                r = self.to_world(body_q, shape_body[b], p1[k]) - m1[k] * nk
                impulse = -force[k, :3] * self.dt
            if other in self.wall_shapes:
                out = walls[self.wall_shapes.index(other)]
            elif other == self.ground:
                out = next((wheels[i] for i, ws in enumerate(self.wheel_shapes) if robot in ws), None)
                if out is None:
                    continue
            else:
                continue
            add_impulse(out, [float(x) for x in r], [float(x) for x in impulse], [float(x) for x in nk])
        return walls, wheels

    @staticmethod
    def to_world(body_q, body, p):
        if body < 0:
            return np.array(p)
        t = body_q[body]
        return t[:3] + quat_to_matrix(t[3:7]) @ p

    def readings(self):
        frames = self.frames()
        walls, wheels = self.pair_impulses()
        qd = self.state.joint_qd.numpy().astype(float)
        q = self.state.joint_q.numpy().astype(float)
        return {
            "time_s": self.time_s,
            "bodies": [body_reading(name, frames[i]) for name, i in zip(self.msg["bodies"], self.bodies)],
            "steering_rad": [float(q[k]) for k in self.steer_q],
            "steering_rate_rad_per_s": [float(qd[k]) for k in self.steer_qd],
            "wheel_rate_rad_per_s": [float(qd[k]) for k in self.spin_qd],
            "kinetic_energy_j": self.kinetic_energy(),
            "walls": walls[:MAX_WALLS],
            "wheels": wheels,
        }

    def kinetic_energy(self):
        """½ Σ (m |v_com|² + ωᵀ I ω), from Newton's body velocities and inertias."""
        bq = self.state.body_q.numpy().astype(float)
        bqd = self.state.body_qd.numpy().astype(float)
        mass = self.model.body_mass.numpy().astype(float)
        inertia = self.model.body_inertia.numpy().astype(float)
        e = 0.0
        for i in range(len(bq)):
            r = quat_to_matrix(bq[i, 3:7])
            w_body = r.T @ bqd[i, 3:6]
            v = bqd[i, :3]
            e += 0.5 * (mass[i] * float(v @ v) + float(w_body @ inertia[i] @ w_body))
        return e

    # --- drive ---------------------------------------------------------------

    def step(self, n):
        for _ in range(n):
            self.state.clear_forces()
            if self.push is not None:
                self.apply_push(*self.push)
                self.push = None
            self.contact_body_q = self.state.body_q.numpy().astype(float)
            self.pipe.collide(self.state, self.contacts)
            self.solver.step(self.state, self.next, self.control, self.contacts, self.dt,
                             observables=self.obs)
            self.state, self.next = self.next, self.state
            self.time_s += self.dt
        self.stepped = n > 0 or self.stepped
        self.__dict__.pop("_frames", None)

    def apply_push(self, force, point):
        """The push as a world wrench at the platform's centre of mass, for one step."""
        bq = self.state.body_q.numpy().astype(float)[self.platform]
        com = bq[:3] + quat_to_matrix(bq[3:7]) @ self.com[self.platform]
        torque = np.cross(np.array(point) - com, force)
        f = self.state.body_f.numpy()
        f[self.platform] = list(force) + list(torque)
        self.state.body_f.assign(f)

    def set_push(self, impulse, point):
        """Applied as a force over the next step."""
        self.push = (np.array([j / self.dt for j in impulse]), np.array(point))

    def set_dt(self, dt):
        self.dt = dt

    def set_velocity(self, nu):
        """The 12 velocities: platform frame origin velocity and angular velocity
        (platform frame), then steering and wheel rates."""
        qd = self.state.joint_qd.numpy()
        bq = self.state.body_q.numpy().astype(float)[self.platform]
        r = quat_to_matrix(bq[3:7])
        v_world = r @ np.array(nu[0:3])
        w_world = r @ np.array(nu[3:6])
        if self.root == "free":
            # The FREE joint's velocity: the centre of mass's, then ω (world).
            v_com = v_world + np.cross(w_world, r @ self.com[self.platform])
            qd[self.root_qd:self.root_qd + 6] = list(v_com) + list(w_world)
        else:
            qd[self.root_qd:self.root_qd + 4] = [v_world[0], v_world[1], v_world[2], w_world[2]]
        for k, rate in zip(self.steer_qd + self.spin_qd, nu[6:]):
            qd[k] = rate
        self.set_joints(self.state.joint_q.numpy(), qd)

    def stop(self):
        self.set_joints(self.state.joint_q.numpy(), np.zeros(self.model.joint_dof_count, dtype=np.float32))

    def rest(self):
        """Placed: the pose the harness sends has the wheels on the ground (rest placed)."""
        self.stop()
        return {"method": "placed", "steps": 0, "platform_drop_m": 0.0, "platform_tilt_rad": [0.0, 0.0]}

    def set_wall(self, msg):
        """Every wall of the request's list, in its order; the others parked."""
        walls = check_walls(msg)
        xf = self.model.shape_transform.numpy()
        mu = self.model.shape_material_mu.numpy()
        e = self.model.shape_material_restitution.numpy()
        for k, s in enumerate(self.wall_shapes):
            if k < len(walls):
                xf[s], mu[s], e[s] = self.wall_transform(walls[k]), float(walls[k]["friction"]), \
                    float(walls[k]["restitution"])
            else:
                t = self.parked(k)
                xf[s] = [t.p[0], t.p[1], t.p[2], 0.0, 0.0, 0.0, 1.0]
        # The bumper takes the first wall's coefficients too: Newton's mean
        # of the pair is then the request's.
        for s in self.bumper_shapes:
            if walls:
                mu[s], e[s] = float(walls[0]["friction"]), float(walls[0]["restitution"])
        self.model.shape_transform.assign(xf)
        self.model.shape_material_mu.assign(mu)
        self.model.shape_material_restitution.assign(e)
        self.solver.notify_model_changed(newton.ModelFlags.SHAPE_PROPERTIES)
        self.placed = len(walls)

    @staticmethod
    def wall_transform(w):
        """The box's face through the wall's point, facing along its inward normal."""
        nx, ny = [float(v) for v in w["normal_in_world"]]
        px, py = [float(v) for v in w["point_m"]]
        h = math.atan2(ny, nx)
        q = heading_quat(h)
        return [px - WALL_HALF_THICKNESS_M * nx, py - WALL_HALF_THICKNESS_M * ny, 0.0,
                q[0], q[1], q[2], q[3]]

    def record(self):
        s = {
            "dt_s": self.dt,
            "solver": self.kind.cls,
            "solver_kind": self.kind.note,
            "options": self.opts,
            "device": DEVICE,
            "precision": "float32 (Warp)",
            "warp_version": wp.config.version,
            "collision": "newton.CollisionPipeline (defaults)",
            "friction": "Coulomb per the solver; mean of the two shapes' coefficients (both set to the one in force)",
            "restitution": "mean of the two shapes' coefficients (both set to the wall's), per the solver",
            "ground_friction_in_force": self.mu,
            "joint_damping": self.damping,
            "joint_armature": 0.0,
            "torsional_friction_m": 0.0,
            "rolling_friction_m": 0.0,
            "limits_enforced": False,
            "root": self.root,
            "rest": "placed at the harness's pose (no settling)",
        }
        if self.root == "held_level":
            s["hold"] = "a D6 root joint: translations x, y, z and a rotation about z (no hold links)"
        return {"engine": "newton", "version": ENGINE_VERSION,
                "multibody": "newton articulation (%s)" % self.kind.cls, "settings": s}

    def save(self):
        return {"time_s": self.time_s,
                "positions": [float(x) for x in self.state.joint_q.numpy()],
                "velocities": [float(x) for x in self.state.joint_qd.numpy()]}

    def restore(self, state):
        self.time_s = float(state["time_s"])
        self.set_joints(np.array(state["positions"], dtype=np.float32),
                        np.array(state["velocities"], dtype=np.float32))

    def close(self):
        pass


def main(argv):
    if len(argv) != 2 or argv[1] not in SOLVERS:
        sys.stderr.write("usage: caster_newton.py SOLVER (one of %s)\n" % ", ".join(SOLVERS))
        return 2
    solver = SOLVERS[argv[1]]
    engine = Engine("newton-" + argv[1], ENGINE_VERSION, ADAPTER + " " + argv[1],
                    lambda msg: World(msg, solver), rest="placed", options=solver.options,
                    precision="float32")
    serve(engine, PROTOCOL_OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
