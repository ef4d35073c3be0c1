#!/usr/bin/env python3
"""Where MuJoCo puts the contact of a cylinder lying on a box, release by
release: the smallest reproduction (only the PyPI wheel `mujoco`).

A cylinder (radius 30 mm, half-length 225 mm: one edge of the robot's
rounded-triangle bumper) lies with its axis along x on the top face of a
box, sunk 0.1 mm into it: a line contact 450 mm long. Cylinder-box is a
pair without a primitive collider, so MuJoCo's generic convex collider
answers it, and where along the line it puts the contact, and how many
contacts, depends on which collider a release uses: libccd until 3.2.7,
MuJoCo's native convex collision detection by default from 3.3.0 (the
`nativeccd` flag, `mjDSBL_NATIVECCD` to turn it off), and later its
multiple-contact variants (docs/upstream/mujoco-native-ccd-contact-point.md).

    python cylinder_box_contact_point.py
"""

import mujoco

XML = """
<mujoco>
  <option gravity="0 0 0"/>
  <worldbody>
    <geom name="box" type="box" size="1 1 1"/>
    <body pos="0 0 {z}">
      <freejoint/>
      <geom type="cylinder" size="0.03 0.225" euler="0 90 0"/>
    </body>
  </worldbody>
</mujoco>
"""
DEPTH_M = 1e-4


def contacts(disable_native):
    model = mujoco.MjModel.from_xml_string(XML.format(z=1 + 0.03 - DEPTH_M))
    if disable_native:
        model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_NATIVECCD)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return ["x = %+.4f m (depth %.3g mm)" % (c.pos[0], -1e3 * c.dist) for c in data.contact[:data.ncon]]


if __name__ == "__main__":
    print("MuJoCo", mujoco.mj_versionString())
    print("  default:       ", "; ".join(contacts(False)))
    if hasattr(mujoco.mjtDisableBit, "mjDSBL_NATIVECCD"):
        print("  nativeccd off: ", "; ".join(contacts(True)))
