#!/usr/bin/env python3
"""The `mujoco-python` subject: MuJoCo through its Python bindings (the PyPI
wheel `mujoco`, any release) behind the caster-validate subject protocol.

The same robot, the same settings and the same steps as the in-process
`mujoco` subject (crates/caster-mujoco, MuJoCo 3.17.0 linked through
mujoco-rs), so that any other release of MuJoCo runs the scenes exactly as
that subject runs them and the two can be held to each other at the release
they share (docs/regression-gate.md):

- the robot is the MJCF `caster export mjcf` writes, which the harness sends
  in `build` because the handshake asks for it (`descriptions`), with the
  two parked wall geoms `caster-mujoco` adds (`with_parked_wall`);
- a change MuJoCo keeps in the model (the time step, a wall's pose, the
  contacts' solref) is made on a copy of the compiled model and the state
  carried to new data (`reconfigure`), as `MujocoRobot::reconfigure` does;
- a step is MuJoCo's split step, `mj_step2` then `mj_step1`, each step's
  contact impulses read between the halves (`mj_contactForce` times the
  step);
- the robot comes to rest as the in-process subject settles it: 1 s with
  the joints and the platform's horizontal motion held, the clock kept.

MuJoCo's own settings are options (protocol version 4), at MuJoCo's
defaults unless `build` sets them, by the names of the `mujoco` subject's
space (`settings/mujoco.space.toml`), so one settings profile serves both.
MuJoCo has no coefficient of restitution: the wall's e becomes the damping
ratio of a spring-damper contact, mapped as `caster_mujoco::wall_solref`
maps it (`damping_ratio_for_restitution` below is that function).
"""

import copy
import math
import os
import sys

ADAPTER = "caster_mujoco.py 1"

# The protocol's stream is a copy of stdout; descriptor 1 becomes stderr,
# so nothing a library prints reaches the harness as a reply.
PROTOCOL_OUT = os.fdopen(os.dup(1), "w")
os.dup2(2, 1)
sys.stdout = sys.stderr

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "protocol"))
from caster_protocol import (  # noqa: E402
    MAX_WALLS, Base, Engine, Opt, Refused, body_reading, check_walls, empty_pair, read_options, serve,
)

ENGINE_VERSION = mujoco.mj_versionString()

# crates/caster-mujoco/src/robot.rs: the settle, the parked walls.
REST_SETTLE_S = 1.0
PARKED_WALL_Z_M = -100.0
PARKED_WALL_QUAT = "0.7071067811865476 0 0 0.7071067811865476"
WALL_HALF_SIZE_M = (0.5, 50.0, 1.0)
WALL_BITS = (8, 4)
# caster_mujoco::MAX_DAMPING_RATIO and the bisection's length.
MAX_DAMPING_RATIO = 1000.0
BISECTIONS = 200
MIN_IMPEDANCE, MAX_IMPEDANCE = 0.0001, 0.9999
MAX_NOSLIP_ITERATIONS = 1000

SOLIMP_DEFAULT = [0.9, 0.95, 0.001, 0.5, 2.0]
# MuJoCo's own defaults (mj_defaultOption, mj_defaultSolRefImp), as
# `MujocoSettings::mujoco_defaults` states them: the `defaults` profile.
OPTIONS = {
    "wall_timeconst_s": Opt(0.02, "float"),
    "wall_solimp": Opt(SOLIMP_DEFAULT, "vec5"),
    "elliptic_cone": Opt(False, "bool"),
    "ground_solref": Opt([0.02, 1.0], "pair"),
    "ground_solimp": Opt(SOLIMP_DEFAULT, "vec5"),
    "impratio": Opt(1.0, "float"),
    "noslip_iterations": Opt(0, "int"),
}
# The time constant in steps where `wall_timeconst_s` would be unset (it
# never is here: MuJoCo's default is a time in seconds).
WALL_TIMECONST_STEPS = 2.0


# --- the restitution mapping (caster_mujoco, lib.rs) --------------------------

def restitution_for_damping_ratio(zeta):
    """The restitution of a push-only spring-damper contact of damping ratio zeta."""
    zeta = max(zeta, 0.0)
    s = math.sqrt(abs(1.0 - zeta * zeta))
    if s < 1e-9:
        return math.exp(-2.0)
    if zeta < 1.0:
        theta = math.pi - math.atan2(2.0 * zeta * s, 1.0 - 2.0 * zeta * zeta)
    else:
        theta = math.atanh(2.0 * zeta * s / (2.0 * zeta * zeta - 1.0))
    return math.exp(-zeta * theta / s)


def damping_ratio_for_restitution(e):
    """The damping ratio whose push-only contact bounces with e (bisection)."""
    e = min(max(e, 0.0), 1.0)
    if e >= 1.0:
        return 0.0
    lo, hi = 0.0, MAX_DAMPING_RATIO
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        if restitution_for_damping_ratio(mid) > e:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def wall_solref(restitution, timeconst_s):
    """The wall's solref in MuJoCo's direct form (-K, -B)."""
    omega = 1.0 / timeconst_s
    if restitution > 0.0:
        zeta = damping_ratio_for_restitution(restitution)
        return [-omega * omega, -2.0 * zeta * omega]
    return [-0.0, -2.0 * omega]


def checked_settings(o):
    """The options as `MujocoSettings::validate` accepts them, or Refused by name."""
    def solimp_ok(s):
        d0, dw, width, mid, power = s
        imp = lambda x: MIN_IMPEDANCE <= x <= MAX_IMPEDANCE  # noqa: E731
        return imp(d0) and imp(dw) and width > 0.0 and 0.0 < mid < 1.0 and power >= 1.0
    checks = [
        ("wall_timeconst_s", o["wall_timeconst_s"] > 0.0, "a time constant > 0 (s)"),
        ("wall_solimp", solimp_ok(o["wall_solimp"]), "[d0, d_width, width, midpoint, power] in MuJoCo's ranges"),
        ("ground_solref", all(x > 0.0 for x in o["ground_solref"]), "[time constant > 0 (s), damping ratio > 0]"),
        ("ground_solimp", solimp_ok(o["ground_solimp"]), "[d0, d_width, width, midpoint, power] in MuJoCo's ranges"),
        ("impratio", o["impratio"] > 0.0, "a number > 0"),
        ("noslip_iterations", 0 <= o["noslip_iterations"] <= MAX_NOSLIP_ITERATIONS, "an integer in 0..=1000"),
    ]
    for name, ok, expected in checks:
        if not ok:
            raise Refused("option `%s` = %s: expected %s" % (name, o[name], expected))
    return o


def with_parked_wall(mjcf):
    """The exported MJCF with the wall geoms `wall` and `wall_2` parked out of reach."""
    close = "  </worldbody>\n"
    if mjcf.count(close) != 1:
        raise Refused("the MJCF has no single </worldbody> to add the wall before")
    hx, hy, hz = WALL_HALF_SIZE_M
    geoms = "".join(
        '    <geom name="%s" type="box" size="%s %s %s" pos="0 0 %s" quat="%s" contype="%d" conaffinity="%d"/>\n'
        % ("wall" if k == 0 else "wall_%d" % (k + 1), fmt(hx), fmt(hy), fmt(hz), fmt(PARKED_WALL_Z_M),
           PARKED_WALL_QUAT, WALL_BITS[0], WALL_BITS[1])
        for k in range(MAX_WALLS))
    return mjcf.replace(close, geoms + close, 1)


def fmt(x):
    """A number as Rust's `{}` writes it (0.5, 50, -100)."""
    return str(int(x)) if x == int(x) else repr(x)


# --- compatibility across releases ------------------------------------------

def full_mass_matrix(model, data):
    """The dense mass matrix: `mj_fullM(m, d, dst)` since MuJoCo 3.10.0,
    `mj_fullM(m, dst, d.qM)` before (the old form raises TypeError on the
    new bindings and the new one on the old; each release is tried once)."""
    global FULL_M_TAKES_DATA
    dst = np.zeros((model.nv, model.nv))
    if FULL_M_TAKES_DATA is None:
        try:
            mujoco.mj_fullM(model, data, dst)
            FULL_M_TAKES_DATA = True
            return dst
        except TypeError:
            FULL_M_TAKES_DATA = False
    if FULL_M_TAKES_DATA:
        mujoco.mj_fullM(model, data, dst)
    else:
        mujoco.mj_fullM(model, dst, data.qM)
    return dst


# Whether `check_contact_reads` passed in this process.
CONTACT_READS_CHECKED = False
# Which form of mj_fullM this release binds (None: not tried yet).
FULL_M_TAKES_DATA = None


def copy_state(src, dst):
    """MuJoCo's integration state (mjSTATE_INTEGRATION: time, positions,
    velocities, activations, the solver's warm start, controls, applied
    forces, mocap, user data), field by field so that every release has it."""
    dst.time = src.time
    for name in ("qpos", "qvel", "act", "qacc_warmstart", "ctrl", "qfrc_applied",
                 "xfrc_applied", "mocap_pos", "mocap_quat", "userdata"):
        getattr(dst, name)[...] = getattr(src, name)


PROBE = """<mujoco><worldbody><geom type="plane" size="1 1 1"/>
<body pos="0.2 0.3 0.049"><freejoint/><geom type="sphere" size="0.05"/></body></worldbody></mujoco>"""


def check_contact_reads():
    """A ball resting on a plane: its contact's normal must read (0, 0, 1)
    and its position the ball's (x, y). Under NumPy 2, MuJoCo 2.3.7's and
    3.0.1's bindings read `mjContact.frame` as zeros and `pos` strided
    (measured); such a pairing is refused rather than run with impulses
    that have lost their direction."""
    model = mujoco.MjModel.from_xml_string(PROBE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    c = data.contact[0] if data.ncon else None
    ok = c is not None and [float(x) for x in c.frame[:3]] == [0.0, 0.0, 1.0] \
        and abs(float(c.pos[0]) - 0.2) < 1e-9 and abs(float(c.pos[1]) - 0.3) < 1e-9
    if not ok:
        raise Refused("MuJoCo %s's bindings read a contact's frame or position wrong under NumPy %s "
                      "(a probe's normal %s, position %s): install this release with NumPy 1 "
                      "(scripts/install-mujoco-python.sh does)"
                      % (ENGINE_VERSION, np.__version__, None if c is None else [float(x) for x in c.frame[:3]],
                         None if c is None else [float(x) for x in c.pos]))


class Ids:
    """Every body, geom and DoF the adapter reads, by the exported names."""

    def __init__(self, model, root, msg):
        def one(kind, name):
            i = mujoco.mj_name2id(model, kind, name)
            if i < 0:
                raise Refused("the MJCF has no %s" % name)
            return i
        body = lambda n: one(mujoco.mjtObj.mjOBJ_BODY, n)  # noqa: E731
        geom = lambda n: one(mujoco.mjtObj.mjOBJ_GEOM, n)  # noqa: E731
        joint = lambda n: one(mujoco.mjtObj.mjOBJ_JOINT, n)  # noqa: E731
        dof = lambda n: int(model.jnt_dofadr[joint(n)])  # noqa: E731
        self.bodies = [body(n) for n in msg["bodies"]]
        self.platform = body(msg["roles"]["bumper"])
        self.wheel_geoms = [geom(n) for n in msg["roles"]["wheels"]]
        self.ground = geom("ground")
        self.walls = [geom("wall"), geom("wall_2")]
        self.bumper = [g for g in range(model.ngeom) if int(model.geom_bodyid[g]) == self.platform]
        self.platform_dof = dof("root" if root == "free" else "root_x")
        self.steer_dof = [dof(n) for n in msg["steering_joints"]]
        self.spin_dof = [dof(n) for n in msg["wheel_joints"]]
        self.steer_qpos = [int(model.jnt_qposadr[joint(n)]) for n in msg["steering_joints"]]


class World(Base):
    """The robot compiled from the MJCF, its data, and what a scene set."""

    def __init__(self, msg):
        super().__init__(msg)
        if "mjcf" not in msg:
            raise Refused("`build` has no `mjcf` (this adapter reads the MJCF the harness sends when "
                          "the handshake lists it in `descriptions`)")
        global CONTACT_READS_CHECKED
        if not CONTACT_READS_CHECKED:
            check_contact_reads()
            CONTACT_READS_CHECKED = True
        self.opts = checked_settings(read_options(msg, OPTIONS))
        self.gravity = float(msg["gravity_m_per_s2"])
        self.joint_damping = float(msg.get("joint_damping", 0.0))
        try:
            self.compiled = mujoco.MjModel.from_xml_string(with_parked_wall(msg["mjcf"]))
        except ValueError as e:
            raise Refused("MuJoCo %s refused the MJCF: %s" % (ENGINE_VERSION, e))
        self.ids = Ids(self.compiled, self.root, msg)
        self.walls = []
        self.push_pending = False
        self.chains = len(self.ids.wheel_geoms)
        self.last = self.no_impulses()
        self.data = mujoco.MjData(self.compiled)
        self.reconfigure()

    def no_impulses(self):
        return {"walls": [empty_pair() for _ in range(MAX_WALLS)],
                "wheels": [empty_pair() for _ in range(self.chains)]}

    # --- the model in force ----------------------------------------------

    def wall_restitution(self):
        """Every wall of a scene has the first one's material (as in process)."""
        return self.walls[0]["restitution"] if self.walls else 0.0

    def wall_timeconst_s(self):
        """`MujocoSettings::wall_timeconst_at`: never below two steps (refsafe)."""
        return max(self.opts["wall_timeconst_s"], 2.0 * self.dt)

    def reconfigure(self):
        """A configured copy of the compiled model; new data with the state carried over."""
        model = copy.copy(self.compiled)
        self.configure(model)
        data = mujoco.MjData(model)
        copy_state(self.data, data)
        mujoco.mj_step1(model, data)
        self.model, self.data = model, data

    def configure(self, model):
        o, ids = self.opts, self.ids
        opt = model.opt
        opt.timestep = self.dt
        opt.gravity[:] = [0.0, 0.0, -self.gravity]
        opt.cone = int(mujoco.mjtCone.mjCONE_ELLIPTIC if o["elliptic_cone"] else mujoco.mjtCone.mjCONE_PYRAMIDAL)
        opt.impratio = o["impratio"]
        # The wall is moved at run time: the midphase would prune its pairs
        # with bounds compiled where it was parked (caster-mujoco's reason).
        opt.disableflags = int(opt.disableflags) | int(mujoco.mjtDisableBit.mjDSBL_MIDPHASE)
        opt.noslip_iterations = o["noslip_iterations"]
        for j in ids.steer_dof + ids.spin_dof:
            model.dof_damping[j] = self.joint_damping
        solref = wall_solref(self.wall_restitution(), self.wall_timeconst_s())
        for g in ids.bumper + ids.walls:
            model.geom_solref[g] = solref
            model.geom_solimp[g] = o["wall_solimp"]
        for g in ids.wheel_geoms + [ids.ground]:
            model.geom_solref[g] = o["ground_solref"]
            model.geom_solimp[g] = o["ground_solimp"]
        for w, g in zip(self.walls, ids.walls):
            model.geom_pos[g] = w["centre_m"]
            half = 0.5 * w["yaw_rad"]
            model.geom_quat[g] = [math.cos(half), 0.0, 0.0, math.sin(half)]
            model.geom_friction[g] = [w["friction"], 0.0, 0.0]

    # --- readings ----------------------------------------------------------

    def frame(self, b):
        d = self.data
        w, x, y, z = (float(c) for c in d.xquat[b])
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, d, mujoco.mjtObj.mjOBJ_XBODY, b, vel, 0)
        return ([float(c) for c in d.xpos[b]], [x, y, z, w], [float(c) for c in vel[3:6]],
                [float(c) for c in vel[0:3]])

    def kinetic_energy(self):
        """½ q̇ᵀ M q̇ with MuJoCo's mass matrix, summed in the in-process order."""
        nv = self.model.nv
        m = full_mass_matrix(self.model, self.data)
        q = [float(v) for v in self.data.qvel]
        rows = m.tolist()
        e = 0.0
        for r in range(nv):
            for c in range(nv):
                e += q[r] * rows[r][c] * q[c]
        return 0.5 * e

    def readings(self):
        d = self.data
        names = self.msg["bodies"]
        return {
            "time_s": self.time_s,
            "bodies": [body_reading(n, self.frame(b)) for n, b in zip(names, self.ids.bodies)],
            "steering_rad": [float(d.qpos[i]) for i in self.ids.steer_qpos],
            "steering_rate_rad_per_s": [float(d.qvel[i]) for i in self.ids.steer_dof],
            "wheel_rate_rad_per_s": [float(d.qvel[i]) for i in self.ids.spin_dof],
            "kinetic_energy_j": self.kinetic_energy(),
            "walls": self.last["walls"],
            "wheels": self.last["wheels"],
        }

    def pair_of(self, g1, g2):
        """(which pair, the sign onto its first member) of a contact's geoms, or None."""
        def sign(first, second):
            if (g1, g2) == (first, second):
                return -1.0
            if (g1, g2) == (second, first):
                return 1.0
            return None
        for k, wall in enumerate(self.ids.walls):
            for part in self.ids.bumper:
                s = sign(part, wall)
                if s is not None:
                    return ("walls", k), s
        for i, w in enumerate(self.ids.wheel_geoms):
            s = sign(w, self.ids.ground)
            if s is not None:
                return ("wheels", i), s
        return None

    def step_impulses(self):
        """This step's contact impulses (between mj_step2 and mj_step1), as
        `MujocoRobot::step_impulses` adds them."""
        out = self.no_impulses()
        force = np.zeros(6)
        for k in range(self.data.ncon):
            c = self.data.contact[k]
            found = self.pair_of(int(c.geom1), int(c.geom2))
            if found is None:
                continue
            (kind, i), sign = found
            mujoco.mj_contactForce(self.model, self.data, k, force)
            add_contact(out[kind][i], [float(f) for f in force], [float(x) for x in c.frame],
                        [float(x) for x in c.pos], sign, self.dt)
        return out

    # --- drive -------------------------------------------------------------

    def advance(self):
        m, d = self.model, self.data
        mujoco.mj_step2(m, d)
        self.last = self.step_impulses()
        if self.push_pending:
            d.xfrc_applied[self.ids.platform] = 0.0
            self.push_pending = False
        mujoco.mj_step1(m, d)

    def check_finite(self):
        bad = self.data.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number > 0
        if bad or not np.all(np.isfinite(self.data.qvel)):
            raise Refused("MuJoCo diverged at t = %r s (a joint velocity)" % self.time_s)

    def step(self, n):
        for _ in range(n):
            self.advance()
            self.time_s += self.dt
            self.check_finite()

    def set_dt(self, dt):
        self.dt = dt
        self.reconfigure()

    def set_push(self, impulse, point):
        """A constant force over the next step, at the platform's centre of mass with its moment."""
        f = [j / self.dt for j in impulse]
        com = [float(c) for c in self.data.xipos[self.ids.platform]]
        r = [point[k] - com[k] for k in range(3)]
        t = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]]
        self.data.xfrc_applied[self.ids.platform] = f + t
        self.push_pending = True

    def platform_xmat(self):
        return [float(x) for x in self.data.xmat[self.ids.platform]]

    def set_velocity(self, nu):
        """The platform frame origin's velocity and angular velocity (body frame), then the joint rates."""
        ids, q = self.ids, self.data.qvel
        p = ids.platform_dof
        m = self.platform_xmat()
        world = lambda v: [m[3 * r] * v[0] + m[3 * r + 1] * v[1] + m[3 * r + 2] * v[2] for r in range(3)]  # noqa: E731
        q[:] = 0.0
        v = world(nu[0:3])
        if self.root == "held_level":
            q[p:p + 3] = v
            q[p + 3] = world(nu[3:6])[2]
        else:
            # A free joint's linear velocity is the world's, its angular the body's.
            q[p:p + 3] = v
            q[p + 3:p + 6] = nu[3:6]
        chains = len(ids.steer_dof)
        for i in range(chains):
            q[ids.steer_dof[i]] = nu[6 + i]
            q[ids.spin_dof[i]] = nu[6 + chains + i]
        mujoco.mj_step1(self.model, self.data)

    def stop(self):
        self.data.qvel[:] = 0.0
        mujoco.mj_step1(self.model, self.data)

    def hold_all_but_settling(self):
        ids, q = self.ids, self.data.qvel
        p = ids.platform_dof
        yaw = p + 3 if self.root == "held_level" else p + 5
        for k in [p, p + 1, yaw] + ids.steer_dof + ids.spin_dof:
            q[k] = 0.0
        mujoco.mj_step1(self.model, self.data)

    def rest(self):
        """Settle as `MujocoRobot::place_at_rest`: REST_SETTLE_S held, the clock kept."""
        b = self.ids.platform
        height = float(self.data.xpos[b][2])
        steps = int(math.floor(REST_SETTLE_S / self.dt + 0.5))
        for _ in range(steps):
            self.advance()
            self.hold_all_but_settling()
        self.stop()
        self.check_finite()
        m = self.platform_xmat()
        z = [m[2], m[5], m[8]]
        return {"method": "settled", "steps": steps, "platform_drop_m": height - float(self.data.xpos[b][2]),
                "platform_tilt_rad": [math.atan2(-z[1], z[2]), math.atan2(z[0], z[2])]}

    def set_wall(self, msg):
        """Every wall of the request, in its order: a box whose face passes through the point."""
        h = WALL_HALF_SIZE_M[0]
        walls = []
        for w in check_walls(msg):
            nx, ny = (float(x) for x in w["normal_in_world"])
            n = math.hypot(nx, ny)
            nx, ny = nx / n, ny / n
            px, py = (float(x) for x in w["point_m"])
            walls.append({"centre_m": [px - nx * h, py - ny * h, 1.0], "yaw_rad": math.atan2(ny, nx),
                          "friction": float(w["friction"]), "restitution": float(w["restitution"])})
        self.walls = walls
        self.reconfigure()

    def record(self):
        model, g = self.model, self.ids.walls[0]
        opt = model.opt
        name = lambda v, names: names[v] if 0 <= v < len(names) else "unknown (%d)" % v  # noqa: E731
        e = self.wall_restitution()
        return {"engine": "mujoco", "version": ENGINE_VERSION, "settings": {
            "loaded_from": "the exported MJCF (caster export mjcf) and two parked wall geoms, "
                           "compiled by MjModel.from_xml_string (the PyPI wheel mujoco %s)" % ENGINE_VERSION,
            "options": self.opts,
            "dt_s": float(opt.timestep),
            "root": self.root,
            "gravity_m_per_s2": [float(x) for x in opt.gravity],
            "integrator": name(int(opt.integrator), ["Euler", "RK4", "implicit", "implicitfast"]),
            "cone": name(int(opt.cone), ["pyramidal", "elliptic"]),
            "solver": name(int(opt.solver), ["PGS", "CG", "Newton"]),
            "iterations": int(opt.iterations),
            "tolerance": float(opt.tolerance),
            "noslip_iterations": int(opt.noslip_iterations),
            "impratio": float(opt.impratio),
            "wall_contact": {"bounce": {"restitution": e}} if e > 0.0 else "plastic",
            "wall_solref": [float(x) for x in model.geom_solref[g]],
            "wall_solimp": [float(x) for x in model.geom_solimp[g]],
            "ground_solref": [float(x) for x in model.geom_solref[self.ids.ground]],
            "ground_solimp": [float(x) for x in model.geom_solimp[self.ids.ground]],
            "wheel_friction": float(model.geom_friction[self.ids.wheel_geoms[0]][0]),
            "joint_damping": float(model.dof_damping[self.ids.steer_dof[0]]),
            "rest_settle_s": REST_SETTLE_S,
        }}

    def save(self):
        d = self.data
        state = {name: getattr(d, name).tolist() for name in (
            "qpos", "qvel", "act", "qacc_warmstart", "ctrl", "qfrc_applied", "xfrc_applied",
            "mocap_pos", "mocap_quat", "userdata")}
        state.update({"time": float(d.time), "time_s": self.time_s, "dt": self.dt, "walls": self.walls,
                      "push_pending": self.push_pending, "last": self.last})
        return state

    def restore(self, state):
        self.time_s, self.dt = float(state["time_s"]), float(state["dt"])
        self.walls, self.push_pending, self.last = state["walls"], state["push_pending"], state["last"]
        self.reconfigure()
        d = self.data
        d.time = state["time"]
        for name in ("qpos", "qvel", "act", "qacc_warmstart", "ctrl", "qfrc_applied", "xfrc_applied",
                     "mocap_pos", "mocap_quat", "userdata"):
            getattr(d, name)[...] = np.array(state[name], dtype=float).reshape(getattr(d, name).shape)
        mujoco.mj_step1(self.model, d)

    def close(self):
        pass


def add_contact(acc, force, frame, pos, sign, dt):
    """One contact's impulse over a step, as caster-mujoco's `add_contact`."""
    jn = force[0] * dt
    jt = math.hypot(force[1], force[2]) * dt
    if jn != 0.0 or jt != 0.0:
        acc["points"] += 1
    acc["normal_n_s"] += jn
    acc["tangential_n_s"] += jt
    t1, t2 = force[1] * dt, force[2] * dt
    row = lambda r: frame[3 * r:3 * r + 3]  # noqa: E731
    n = [x * (sign * jn) for x in row(0)]
    t = [(row(1)[k] * t1 + row(2)[k] * t2) * sign for k in range(3)]
    f = [n[k] + t[k] for k in range(3)]
    mom = [pos[1] * f[2] - pos[2] * f[1], pos[2] * f[0] - pos[0] * f[2], pos[0] * f[1] - pos[1] * f[0]]
    for k in range(3):
        acc["normal_on_first_in_world"][k] += n[k]
        acc["tangential_on_first_in_world"][k] += t[k]
        acc["moment_on_first_about_origin_in_world"][k] += mom[k]


if __name__ == "__main__":
    serve(Engine("mujoco", ENGINE_VERSION, ADAPTER, World, options=OPTIONS, descriptions=["mjcf"]),
          PROTOCOL_OUT)
