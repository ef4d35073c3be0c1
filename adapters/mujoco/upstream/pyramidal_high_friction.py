#!/usr/bin/env python3
"""MuJoCo's pyramidal friction cone cannot carry a body whose friction is
high: the smallest reproduction (only the PyPI wheel `mujoco`).

A 1 kg ball rests on a plane at MuJoCo's default contact (solref 0.02 1,
solimp 0.9 0.95 0.001) for 1 s at a 0.25 ms step. With the elliptic cone
it sinks 0.37 mm, whatever its friction. With the default pyramidal cone
it sinks as far at mu = 1, 1.8 m at mu = 10 and 4.906 m at mu = 1000,
which is free fall (g t^2 / 2 = 4.903 m): the pyramid's edges are
n +- mu t, their regularization grows with mu^2, and the contact holds no
weight (measured on 2.3.7, 3.17.0 and 4.2.0 alike) (docs/upstream/mujoco-pyramidal-high-friction.md).

    python pyramidal_high_friction.py
"""

import mujoco

BALL = """
<mujoco>
  <option timestep="0.00025"/>
  <worldbody>
    <geom type="plane" size="0 0 1" friction="{mu} 0 0"/>
    <body pos="0 0 0.025">
      <freejoint/>
      <geom type="sphere" size="0.025" mass="1" friction="{mu} 0 0"/>
    </body>
  </worldbody>
</mujoco>
"""


def sink_after_one_second(mu, cone):
    model = mujoco.MjModel.from_xml_string(BALL.format(mu=mu))
    model.opt.cone = cone
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    z0 = data.qpos[2]
    for _ in range(4000):
        mujoco.mj_step(model, data)
    return z0 - data.qpos[2]


if __name__ == "__main__":
    print("MuJoCo", mujoco.mj_versionString())
    for cone, name in ((mujoco.mjtCone.mjCONE_PYRAMIDAL, "pyramidal"),
                       (mujoco.mjtCone.mjCONE_ELLIPTIC, "elliptic")):
        for mu in (1.0, 10.0, 1000.0):
            print("%-9s mu = %6g: sinks %.6g m in 1 s" % (name, mu, sink_after_one_second(mu, int(cone))))
