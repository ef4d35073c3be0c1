"""The subject protocol's adapter side, shared by the Python adapters.

docs/subject-protocol.md (version 4): one JSON object a line each way, one
reply for every request, in order, nothing else on the protocol's stream.
An adapter defines its engine's world (a class with the methods `handle`
calls) and calls `serve`. The harness's side is the crate `caster-process`.
"""

import base64
import json
import math
import struct
import sys
import time

PROTOCOL = 4
# The most walls a `wall` request places (caster_subject::MAX_WALLS).
MAX_WALLS = 2
# Links of the hold that keeps a held-level platform level (`hold_urdf`):
# tiny, so they add almost nothing to the platform's translational inertia
# (each adapter says so in its record).
HOLD_LINK_MASS_KG = 1e-6
HOLD_LINK_INERTIA_KG_M2 = 1e-9
# How long an adapter that settles (`"rest": "settled"`) steps the robot on
# its wheels before a scene (s), with every joint and the platform's
# horizontal motion held, the clock not advanced.
REST_SETTLE_S = 0.1


class Refused(Exception):
    """A request the adapter cannot honour: becomes an `ok: false` reply."""


# --- engine options (protocol version 4) ------------------------------------

class Opt:
    """One engine option an adapter takes in `build`: its engine default
    (`None`: the engine's own behaviour without the setting, such as a rigid
    contact) and its kind: `bool`, `int`, `float`, `str` (one of `choices`),
    `pair` (two numbers) or `vec5` (five numbers: MuJoCo's `solimp`)."""

    def __init__(self, default, kind, choices=None):
        self.default = default
        self.kind = kind
        self.choices = choices

    def check(self, name, value):
        """`value` as this option's kind, or `Refused` naming the option."""
        ok = {
            "bool": isinstance(value, bool),
            "int": isinstance(value, int) and not isinstance(value, bool),
            "float": isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value),
            "str": isinstance(value, str) and (self.choices is None or value in self.choices),
            "pair": numbers(value, 2),
            "vec5": numbers(value, 5),
        }[self.kind]
        if not ok:
            what = {"bool": "true or false", "int": "an integer", "float": "a finite number",
                    "str": "one of %s" % ", ".join(self.choices or []),
                    "pair": "a list of two finite numbers",
                    "vec5": "a list of five finite numbers"}[self.kind]
            raise Refused("option `%s` = %s: expected %s" % (name, json.dumps(value), what))
        if self.kind == "float":
            return float(value)
        if self.kind in ("pair", "vec5"):
            return [float(x) for x in value]
        return value


def numbers(value, n):
    """Whether `value` is a list of `n` finite numbers."""
    return isinstance(value, list) and len(value) == n \
        and all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in value)


def read_options(msg, known):
    """Every option of `known` (name: Opt) with the build request's value or
    its default; an option the adapter does not take is refused by name."""
    given = msg.get("options") or {}
    if not isinstance(given, dict):
        raise Refused("`options`: expected an object of option names and values")
    for name in given:
        if name not in known:
            raise Refused("no option `%s` (this adapter takes: %s)" % (name, ", ".join(sorted(known))))
    return {name: (opt.check(name, given[name]) if name in given else opt.default)
            for name, opt in known.items()}


# --- vectors (lists of three floats; quaternions x, y, z, w) ----------------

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


def empty_pair():
    """A pair impulse with nothing in it (a wall not placed)."""
    return {"normal_n_s": 0.0, "tangential_n_s": 0.0, "points": 0,
            "normal_on_first_in_world": [0.0, 0.0, 0.0],
            "tangential_on_first_in_world": [0.0, 0.0, 0.0],
            "moment_on_first_about_origin_in_world": [0.0, 0.0, 0.0]}


def add_point(out, r, normal, tangential):
    """Add one contact point's impulses on the robot (`normal`, `tangential`,
    world frame vectors, N·s) at the robot's point `r` to the pair `out`."""
    jn = math.sqrt(sum(x * x for x in normal))
    jt = math.sqrt(sum(x * x for x in tangential))
    if jn != 0.0 or jt != 0.0:
        out["points"] += 1
    out["normal_n_s"] += jn
    out["tangential_n_s"] += jt
    f = add(normal, tangential)
    for k in range(3):
        out["normal_on_first_in_world"][k] += normal[k]
        out["tangential_on_first_in_world"][k] += tangential[k]
    m = cross(r, f)
    for k in range(3):
        out["moment_on_first_about_origin_in_world"][k] += m[k]


def add_impulse(out, r, impulse, n):
    """`add_point` for an impulse on the robot (world vector, N·s) at its
    point `r`, split along the contact's unit normal `n` (either sense)."""
    jn = sum(impulse[i] * n[i] for i in range(3))
    normal = [jn * n[i] for i in range(3)]
    add_point(out, r, normal, [impulse[i] - normal[i] for i in range(3)])


def body_reading(name, frame):
    """One body of the readings from its frame: world position, orientation
    (x, y, z, w), the frame origin's velocity and the angular velocity."""
    p, q, v, w = frame
    return {"name": name, "position_m": p, "orientation_xyzw": q,
            "velocity_m_per_s": v, "angular_velocity_rad_per_s": w}


class Base:
    """What every adapter's world keeps of its `build` request: the request,
    the time step, the root, the clock and the push for the next step."""

    def __init__(self, msg):
        self.msg = msg
        self.dt = float(msg["dt_s"])
        self.root = msg["root"]
        if self.root not in ("free", "held_level"):
            raise Refused("root `%s`: expected `free` or `held_level`" % self.root)
        self.time_s = 0.0
        self.push = None


def check_walls(msg):
    """The `wall` request's list of walls."""
    walls = msg.get("walls")
    if not isinstance(walls, list) or len(walls) > MAX_WALLS:
        raise ValueError("`walls`: expected a list of at most %d walls" % MAX_WALLS)
    return walls


# --- replies ------------------------------------------------------------------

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


class Engine:
    """What an adapter tells `serve`: its `hello` and its world's class.

    `options` (name: Opt) are the engine options the world takes in `build`
    (`read_options`); the handshake lists them with their defaults.

    The world is built from the `build` request and answers `readings()`,
    `rest()`, `step(n)`, `set_velocity(nu)`, `stop()`, `set_dt(dt)`,
    `set_wall(msg)`, `set_push(impulse, point)`, `record()`, `save()`,
    `restore(state)` and `close()`.

    `descriptions` are the robot descriptions the world reads besides the
    URDF (`mjcf`): the harness then sends each in `build` too. `precision`
    is the engine's (`float64`, or `float32` for an engine that keeps its
    state in single precision)."""

    def __init__(self, name, version, adapter, world, rest="settled", options=None, descriptions=None,
                 precision="float64"):
        self.hello = {"protocol": PROTOCOL, "engine": name, "version": version,
                      "adapter": adapter, "roots": ["free", "held_level"], "rest": rest,
                      "options": {k: o.default for k, o in (options or {}).items()}}
        if descriptions:
            self.hello["descriptions"] = list(descriptions)
        if precision != "float64":
            self.hello["precision"] = precision
        self.world = world
        self.packed = False


def handle(engine, world, msg):
    """One request: returns (world, reply body)."""
    op = msg.get("op")
    if op == "hello":
        engine.packed = bool(msg.get("packed_readings", False))
        return world, dict(engine.hello, packed_readings=engine.packed)
    if op == "build":
        if world is not None:
            world.close()
        world = engine.world(msg)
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
        world.set_dt(float(msg["dt_s"]))
        return world, {}
    if op == "wall":
        # Placing a wall moves nothing: no readings (the protocol's `wall`).
        world.set_wall(msg)
        return world, {}
    if op == "push":
        world.set_push([float(j) for j in msg["impulse_in_world"]],
                       [float(p) for p in msg["point_in_world"]])
        return world, {}
    if op == "record":
        return world, {"record": world.record()}
    if op == "save":
        return world, {"state": world.save()}
    if op == "restore":
        world.restore(msg["state"])
        return world, {"readings": world.readings()}
    raise Refused("unknown op `%s`" % op)


def serve(engine, out, requests=None):
    """Answer requests line by line from `requests` (stdin) on `out` until `bye`."""
    world = None
    engine_s = 0.0
    for line in (sys.stdin if requests is None else requests):
        if not line.strip():
            continue
        started = time.perf_counter()
        rid = None
        try:
            msg = json.loads(line)
            rid = msg.get("id")
            if msg.get("op") == "bye":
                out.write(json.dumps({"id": rid, "ok": True}) + "\n")
                out.flush()
                break
            world, body = handle(engine, world, msg)
            # The engine's time ends here: checking and writing the reply is
            # the protocol's.
            engine_s = time.perf_counter() - started
            numbers = flatten(body.pop("readings")) if engine.packed and "readings" in body else []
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
        except RuntimeError as e:
            # The engine's own failure (a C++ exception through its Python
            # binding: Drake's solver not converging, say): the request is
            # refused with the engine's words, and the next `build`
            # replaces the world.
            reply = {"id": rid, "ok": False, "error": "the engine failed: %s" % e}
        except AttributeError as e:
            # A call this engine release does not bind: the adapter does
            # not fit it (docs/regression-gate.md), said as such.
            reply = {"id": rid, "ok": False,
                     "error": "the adapter does not fit %s %s: %s" % (engine.hello["engine"], engine.hello["version"], e)}
        reply["engine_s"] = engine_s if reply["ok"] else time.perf_counter() - started
        out.write(json.dumps(reply, allow_nan=False) + "\n")
        out.flush()
    if world is not None:
        world.close()


def hold_urdf(text, mass_kg, inertia_kg_m2):
    """The URDF with the platform on a prismatic x, y, z and yaw chain from a
    link named `world` (the held-level root): each hold link `mass_kg`."""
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
            extra += link.format(n=child, m=mass_kg, i=inertia_kg_m2)
        extra += joint.format(n=name, t=kind, p=parent, c=child, a=axis,
                              lim=lim if kind == "prismatic" else "")
        parent = child
    head, sep, tail = text.partition('<robot name="caster">\n')
    if not sep:
        raise Refused("the URDF has no <robot name=\"caster\"> line to add the hold after")
    return head + sep + extra + tail
