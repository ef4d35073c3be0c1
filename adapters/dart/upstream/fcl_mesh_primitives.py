#!/usr/bin/env python3
"""DART: what changed at 6.20.0 for a robot on ball wheels is FCL's default
primitive shape type, MESH before, PRIMITIVE from 6.20.0.

Needs dartpy only (any release that binds
`FCLCollisionDetector.setPrimitiveShapeType`: 6.17.1 to 6.20.0 measured).
The robot and the impact are those of `dantzig_friction_without_normal.py`
(the three-caster robot of caster-validate, `caster-robot-free.urdf`,
rolling at 1 m/s into a plastic frictionless wall, wheel friction
mu = 1000), solved by Dantzig alone; here it runs twice, with FCL colliding
its spheres and boxes as tessellated meshes (MESH) and as exact primitives
(PRIMITIVE), and prints the release's default. The wall impulse of the
impact step and the wheels' friction are what caster-validate's scenes
measure (docs/upstream/dart-fcl-mesh-primitives.md).

    python3 fcl_mesh_primitives.py
"""
import dartpy as dart

from dantzig_friction_without_normal import MU, run

SHAPES = dart.collision.FCLCollisionDetector.PrimitiveShape

if __name__ == "__main__":
    default = dart.collision.FCLCollisionDetector().getPrimitiveShapeType()
    print("dartpy %s: FCL's default primitive shape type is %s" % (dart.__version__, default))
    for shapes in (SHAPES.MESH, SHAPES.PRIMITIVE):
        rows, wall_j = run("dantzig", shapes)
        print("%s: wall impulse in the impact step %.5f N s" % (shapes, wall_j))
        for name, jn, jt in rows:
            flag = "  <- friction beyond mu * normal" if jt > MU * jn + 1e-12 else ""
            print("  %s: normal %.6f N s, friction %.6f N s%s" % (name, jn, jt, flag))
