#!/usr/bin/env python3
"""Compile MuJoCo Warp's kernels for the CPU once (Warp keeps them in its
cache) by running caster_mujoco_warp.World on a robot with the shapes and
joints the exported MJCF has: a sphere bumper, sphere and cylinder
wheels on three chains, a box wall, the ground plane, both roots and both
cones; and on the conformance suite's ball. Run by
scripts/install-mujoco-warp.sh."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import caster_mujoco_warp as cmw  # noqa: E402

ROOTS = {
    "free": '<freejoint name="root"/>',
    "held_level": ''.join('<joint name="root_%s" type="%s" axis="%s"/>' % j for j in [
        ("x", "slide", "1 0 0"), ("y", "slide", "0 1 0"), ("z", "slide", "0 0 1"),
        ("yaw", "hinge", "0 0 1")]),
}
CHAIN = """<body name="link_{k}" pos="{x} 0 0"><joint name="steer_{k}" type="hinge" axis="0 0 -1"/>
  <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
  <body name="wheel_{k}" pos="0.025 0 -0.045"><joint name="spin_{k}" type="hinge" axis="0 1 0"/>
    <inertial pos="0 0 0" mass="0.5" diaginertia="1e-4 1e-4 1e-4"/>
    <geom name="wheel_{k}" {shape} contype="2" conaffinity="1" friction="1 0 0"/></body></body>"""


def mjcf(root):
    # Three chains, as the robot has: Warp specializes kernels by the
    # number of DoFs (12 free, 10 held level).
    chains = CHAIN.format(k=1, x=-0.05, shape='type="sphere" size="0.025"') + CHAIN.format(
        k=2, x=0.05, shape='type="sphere" size="0.025"') + CHAIN.format(
        k=3, x=0.0, shape='type="cylinder" size="0.025 0.0125" euler="1.5707963267948966 0 0"')
    return ('<mujoco model="caster"><compiler angle="radian"/><option timestep="0.001" gravity="0 0 -9.81"/>'
            '<worldbody><geom name="ground" type="plane" size="0 0 1" contype="1" conaffinity="2" friction="1 0 0"/>'
            '<body name="platform" pos="0 0 0.07">%s<inertial pos="0 0 0" mass="5" diaginertia="0.01 0.01 0.02"/>'
            '<geom name="bumper" type="sphere" size="0.16" contype="4" conaffinity="8" friction="0 0 0"/>%s'
            '</body>\n  </worldbody>\n</mujoco>\n' % (ROOTS[root], chains))


def build(root, elliptic):
    return {"urdf": "", "mjcf": mjcf(root), "root": root,
            "pose": {"position_m": [0.0, 0.0, 0.07], "heading_rad": 0.0}, "dt_s": 0.001,
            "gravity_m_per_s2": 9.81, "ground_friction": 1.0, "joint_damping": 0.0,
            "roles": {"bumper": "platform", "wheels": ["wheel_1", "wheel_2", "wheel_3"]},
            "bodies": ["platform", "wheel_1", "wheel_2", "wheel_3"],
            "steering_joints": ["steer_1", "steer_2", "steer_3"],
            "wheel_joints": ["spin_1", "spin_2", "spin_3"], "options": {"elliptic_cone": elliptic}}


# The conformance suite's ball (`plastic-hit-one-body`): one free body, no
# joints, no gravity.
BALL = ('<mujoco model="caster"><option timestep="0.001" gravity="0 0 0"/><worldbody>'
        '<geom name="ground" type="plane" size="0 0 1" contype="1" conaffinity="2"/>'
        '<body name="platform" pos="0 0 1"><freejoint name="root"/>'
        '<inertial pos="0 0 0" mass="2" diaginertia="0.008 0.008 0.008"/>'
        '<geom name="bumper" type="sphere" size="0.1" contype="4" conaffinity="8" friction="0 0 0"/>'
        '</body>\n  </worldbody>\n</mujoco>\n')


def ball():
    msg = dict(build("free", False), mjcf=BALL, roles={"bumper": "platform", "wheels": []},
               bodies=["platform"], steering_joints=[], wheel_joints=[])
    msg["pose"] = {"position_m": [0.0, 0.0, 1.0], "heading_rad": 0.0}
    world = cmw.World(msg)
    world.set_wall({"walls": [{"point_m": [0.11, 0.0], "normal_in_world": [-1.0, 0.0],
                               "restitution": 0.0, "friction": 0.0}]})
    world.set_velocity([1.5, 0, 0, 0, 0, 0])
    world.step(5)
    world.readings()


def main():
    ball()
    for root in ROOTS:
        for elliptic in (False, True):
            world = cmw.World(build(root, elliptic))
            world.set_wall({"walls": [{"point_m": [0.161, 0.0], "normal_in_world": [-1.0, 0.0],
                                       "restitution": 0.8, "friction": 0.5}]})
            world.set_velocity([1.0, 0, 0, 0, 0, 0, 0, 0, 0, 40.0, 40.0, 40.0])
            world.step(3)
            world.readings()
    return 0


if __name__ == "__main__":
    sys.exit(main())
