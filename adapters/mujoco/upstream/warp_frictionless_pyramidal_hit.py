#!/usr/bin/env python3
"""MuJoCo Warp and MuJoCo C part on a frictionless ball hitting a wall under
the pyramidal cone: the smallest reproduction (only the PyPI wheels
`mujoco-warp` and the `mujoco-core` it is built with; Warp's CPU device).

A 2 kg ball of radius 0.1 m, no gravity, flies at 1.5 m/s into a fixed box;
both geoms have friction 0 (a frictionless hit: the wall's impulse is the
ball's momentum, m v = 3 N s, for a plastic contact, up to 2 m v with a
bounce). The same compiled model is stepped 300 times at 1 ms by MuJoCo C
(`mj_step`) and by MuJoCo Warp (`step`), and the wall's impulse summed from
`mj_contactForce` (the Warp data copied to the host with `get_data_into`).
Measured on 4.2.0 (docs/upstream/mujoco-warp-frictionless-pyramidal-hit.md).

    python warp_frictionless_pyramidal_hit.py
"""

import mujoco
import mujoco_warp as mjw
import numpy as np
import warp as wp

BALL = """
<mujoco>
  <option timestep="0.001" gravity="0 0 0" cone="{cone}"/>
  <worldbody>
    <geom name="wall" type="box" size="0.5 50 1" pos="0.6 0 1" friction="0 0 0"/>
    <body name="ball" pos="0 0 1">
      <freejoint/>
      <inertial pos="0 0 0" mass="2" diaginertia="0.008 0.008 0.008"/>
      <geom type="sphere" size="0.1" friction="0 0 0"/>
    </body>
  </worldbody>
</mujoco>
"""


def impulse(model, data):
    force = np.zeros(6)
    total = 0.0
    for k in range(data.ncon):
        mujoco.mj_contactForce(model, data, k, force)
        total += force[0] * model.opt.timestep
    return total


def run(cone, warp):
    model = mujoco.MjModel.from_xml_string(BALL.format(cone=cone))
    data = mujoco.MjData(model)
    data.qvel[0] = 1.5
    mujoco.mj_forward(model, data)
    if warp:
        m, d = mjw.put_model(model), mjw.put_data(model, data)
    total = 0.0
    for _ in range(300):
        if warp:
            mjw.step(m, d)
            mjw.get_data_into(data, model, d)
        else:
            mujoco.mj_step(model, data)
        total += impulse(model, data)
    return total, float(data.qvel[0])


if __name__ == "__main__":
    wp.config.quiet = True
    print("MuJoCo C", mujoco.mj_versionString(), "and MuJoCo Warp (Warp %s, cpu)" % wp.config.version)
    for cone in ("pyramidal", "elliptic"):
        for warp in (False, True):
            j, v = run(cone, warp)
            print("%-9s %-11s wall impulse %.6g N s, ball velocity after %.6g m/s (m v = 3 N s)"
                  % (cone, "MuJoCo Warp" if warp else "MuJoCo C", j, v))
