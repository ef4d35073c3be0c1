#!/usr/bin/env python3
"""Compile Warp's kernels for one Newton solver of caster_newton.py (once:
Warp keeps them in its cache) by building the robot at both roots, placing
a wall and stepping. `--solvers` prints the solvers' names. Run by
scripts/install-newton.sh."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import caster_newton as cn  # noqa: E402

HEAD = """<?xml version="1.0"?>
<robot name="caster">
  <link name="platform"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.02"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.16"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.16" length="0.02"/></geometry></collision>
  </link>
"""
CHAIN = """  <link name="link_{k}"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.05"/>
    <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>
  <link name="wheel_{k}"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.5"/>
    <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <collision><origin xyz="0 0 0" rpy="{rpy}"/><geometry>{shape}</geometry></collision></link>
  <joint name="steer_{k}" type="continuous"><parent link="platform"/><child link="link_{k}"/>
    <origin xyz="{x} 0 0" rpy="0 0 0"/><axis xyz="0 0 -1"/></joint>
  <joint name="spin_{k}" type="continuous"><parent link="link_{k}"/><child link="wheel_{k}"/>
    <origin xyz="0.025 0 -0.045" rpy="0 0 0"/><axis xyz="0 1 0"/></joint>
"""
# Every shape pair the scenes' robots have: ball and cylinder bumpers
# against a box wall, ball and cylinder wheels on the ground plane.
URDF = HEAD + "".join(CHAIN.format(k=k, x=x, rpy=rpy, shape=shape) for k, x, rpy, shape in [
    (1, -0.05, "0 0 0", '<sphere radius="0.025"/>'),
    (2, 0.05, "1.5707963267948966 0 0", '<cylinder radius="0.025" length="0.025"/>'),
]) + "</robot>\n"


def build(root):
    return {"urdf": URDF, "root": root, "pose": {"position_m": [0.0, 0.0, 0.07], "heading_rad": 0.0},
            "dt_s": 0.001, "gravity_m_per_s2": 9.81, "ground_friction": 1.0, "joint_damping": 0.0,
            "roles": {"bumper": "platform", "wheels": ["wheel_1", "wheel_2"]},
            "bodies": ["platform", "wheel_1", "wheel_2"], "steering_joints": ["steer_1", "steer_2"],
            "wheel_joints": ["spin_1", "spin_2"], "options": {}}


def main(argv):
    if argv[1:] == ["--solvers"]:
        cn.PROTOCOL_OUT.write("\n".join(cn.SOLVERS) + "\n")
        return 0
    solver = cn.SOLVERS[argv[1]]
    for root in ("free", "held_level"):
        world = cn.World(build(root), solver)
        world.set_wall({"walls": [{"point_m": [0.161, 0.0], "normal_in_world": [-1.0, 0.0],
                                   "restitution": 0.8, "friction": 0.5}]})
        world.set_velocity([1.0, 0, 0, 0, 0, 0, 0, 0, 40.0, 40.0])
        world.step(5)
        world.readings()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
