#!/usr/bin/env python3
"""The `mujoco-warp` subject: MuJoCo Warp (the PyPI wheel `mujoco-warp`, on
NVIDIA Warp's CPU device, float32) behind the caster-validate subject
protocol, on the same MJCF, settings and split steps as `caster_mujoco.py`.

Everything but the steps is `caster_mujoco.World`'s: the MJCF the harness
sends, compiled by MuJoCo C (the `mujoco` module of `mujoco-core`, the
release MuJoCo Warp is built with), the same options, the wall's solref
mapped from e, the settle. A step is MuJoCo Warp's split step on the
device, `step2` then `step1` (the C adapter's `mj_step2` then `mj_step1`),
the device data copied into the host's `MjData` after each half
(`get_data_into`), so the contact impulses are read between the halves by
`mj_contactForce` exactly as the C adapter reads them, and every reading is
MuJoCo Warp's state. The robot comes to rest as the C adapter settles it,
by MuJoCo C on the host (`rest`: stepping the settle on the device from
Python would take minutes a scene). A change the C adapter makes to the host's data (a
velocity set, a push, a restore, a reconfigured model) is sent to the
device before the next step (`put_data`, `put_model`).

So this subject and `mujoco-python` run in the same environment
(`scripts/install-mujoco-warp.sh`: one MuJoCo release) differ only in who
steps: MuJoCo C in float64 or MuJoCo Warp in float32 (docs/engines.md,
"MuJoCo Warp").
"""

import copy
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
# Warp keeps its compiled kernels beside the environment's interpreter
# unless WARP_CACHE_PATH says where (scripts/install-mujoco-warp.sh fills it).
os.environ.setdefault("WARP_CACHE_PATH", os.path.join(sys.prefix, "warp-cache"))
import caster_mujoco as cm  # noqa: E402  (moves stdout off the protocol's stream first)

import warp as wp  # noqa: E402

wp.config.quiet = True
import mujoco_warp as mjw  # noqa: E402
from importlib.metadata import version  # noqa: E402

ADAPTER = "caster_mujoco_warp.py 1"
ENGINE_VERSION = version("mujoco-warp")
# Capacities per world: the robot has at most 3 wheel contacts (6 with
# cylinder wheels) and 2 walls' (a corner: a few each); far above.
NCONMAX = 64
NJMAX = 512


class World(cm.World):
    """`caster_mujoco.World` stepped by MuJoCo Warp."""

    def __init__(self, msg):
        self.device_data = None
        self.device_model = None
        self.settling_on_host = False
        super().__init__(msg)

    # --- host to device ------------------------------------------------------

    def reconfigure(self):
        super().reconfigure()
        # The C adapter disables MuJoCo's midphase (its bounding volumes are
        # compiled where a wall was parked); MuJoCo Warp has no midphase to
        # disable (it refuses the flag) and bounds each geom where it is.
        device = copy.copy(self.model)
        device.opt.disableflags = int(device.opt.disableflags) & ~int(cm.mujoco.mjtDisableBit.mjDSBL_MIDPHASE)
        self.device_model = mjw.put_model(device)
        self.changed_on_host()

    def on_device(self):
        """The device's data, sent from the host's if the host changed it."""
        if self.device_data is None:
            self.device_data = mjw.put_data(self.model, self.data, nconmax=NCONMAX, njmax=NJMAX)
            # `put_data` sends the state, not what `mj_step1` derived from
            # it (the contacts and constraints): the device derives its own.
            mjw.step1(self.device_model, self.device_data)
        return self.device_data

    def changed_on_host(self):
        """The host's data is the state: the device's is sent again before a step."""
        self.device_data = None
        self.host_stale = False

    # --- the split step --------------------------------------------------------
    #
    # The host's data is brought up to date from the device only when
    # something reads or changes it (`fresh`): a settle's steps and every
    # step of a `step n` but its last run on the device alone, and the
    # contact impulses are read only where the protocol returns them (after
    # a request's last step), which halves a step's cost.

    def pull(self):
        """The device's data into the host's `MjData`. `get_data_into`
        fills each contact's `geom` pair but not the older `geom1` and
        `geom2` the C adapter reads (MuJoCo C fills both): they are set
        from it."""
        mjw.get_data_into(self.data, self.model, self.device_data)
        for k in range(self.data.ncon):
            c = self.data.contact[k]
            c.geom1, c.geom2 = int(c.geom[0]), int(c.geom[1])
        self.host_stale = False

    def fresh(self):
        """The host's data, as the device's state is."""
        if getattr(self, "host_stale", False):
            self.pull()

    def advance(self, impulses=True):
        if self.settling_on_host:
            cm.World.advance(self)
            return
        m, d = self.device_model, self.on_device()
        mjw.step2(m, d)
        if impulses:
            self.pull()
            self.last = self.step_impulses()
        if self.push_pending:
            self.data.xfrc_applied[self.ids.platform] = 0.0
            d.xfrc_applied.zero_()
            self.push_pending = False
        mjw.step1(m, d)
        self.host_stale = True

    def step(self, n):
        for k in range(n):
            self.advance(impulses=k == n - 1)
            self.time_s += self.dt
        self.check_finite()

    def check_finite(self):
        self.fresh()
        super().check_finite()

    def hold_all_but_settling(self):
        """As the C adapter's, on the host while it settles, else on the device."""
        if self.settling_on_host:
            cm.World.hold_all_but_settling(self)
            return
        ids = self.ids
        p = ids.platform_dof
        yaw = p + 3 if self.root == "held_level" else p + 5
        d = self.on_device()
        q = d.qvel.numpy()
        for k in [p, p + 1, yaw] + ids.steer_dof + ids.spin_dof:
            q[0, k] = 0.0
        d.qvel.assign(q)
        mjw.step1(self.device_model, d)
        self.host_stale = True

    def rest(self):
        """The C adapter's settle (REST_SETTLE_S held, the clock kept), by
        MuJoCo C on the host: the same compiled model in float64. MuJoCo
        Warp would take the same steps one at a time from Python, 5-12 ms
        each here: the free-root scenes' 1 s at 31.25 us is 32 000 of them,
        more than 3 min a scene (measured). The impacts are MuJoCo Warp's;
        its first steps start from MuJoCo C's rest."""
        self.fresh()
        self.settling_on_host = True
        try:
            record = super().rest()
        finally:
            self.settling_on_host = False
        self.changed_on_host()
        record["settled_by"] = "MuJoCo C %s on the host (the same model, float64)" % cm.ENGINE_VERSION
        return record

    # --- what reads or changes the host's data -------------------------------

    def readings(self):
        self.fresh()
        return super().readings()

    def set_velocity(self, nu):
        self.fresh()
        super().set_velocity(nu)
        self.changed_on_host()

    def stop(self):
        self.fresh()
        super().stop()
        self.changed_on_host()

    def set_push(self, impulse, point):
        self.fresh()
        super().set_push(impulse, point)
        self.changed_on_host()

    def set_dt(self, dt):
        self.fresh()
        super().set_dt(dt)

    def set_wall(self, msg):
        self.fresh()
        super().set_wall(msg)

    def save(self):
        self.fresh()
        return super().save()

    def restore(self, state):
        super().restore(state)
        self.changed_on_host()

    def record(self):
        r = super().record()
        r["engine"] = "mujoco-warp"
        r["version"] = ENGINE_VERSION
        s = r["settings"]
        s["stepped_by"] = "MuJoCo Warp %s (warp-lang %s, device cpu, float32): step2 then step1, " \
            "the device data copied to the host's MjData after each" % (ENGINE_VERSION, wp.config.version)
        s["compiled_by"] = "MuJoCo C %s (mujoco-core)" % cm.ENGINE_VERSION
        s["nconmax"], s["njmax"] = NCONMAX, NJMAX
        return r


if __name__ == "__main__":
    cm.serve(cm.Engine("mujoco-warp", ENGINE_VERSION, ADAPTER, World, options=cm.OPTIONS,
                       descriptions=["mjcf"], precision="float32"), cm.PROTOCOL_OUT)
