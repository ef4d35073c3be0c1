#!/usr/bin/env python3
"""DART: Dantzig's boxed LCP gives a contact friction while its normal impulse is zero.

Needs dartpy only (6.20.0). The robot is the three-caster robot of
caster-validate (`caster-robot-free.urdf` beside this script, written by
`caster export urdf --scene scenes/freeroot-fig08-headon-plastic.toml`: a
5 kg platform with a ball bumper, three 0.05 kg steering links, three
0.5 kg ball wheels), on a FreeJoint. The wheels' friction is mu = 1000 (the
ground's 1e9: DART takes the minimum), a plastic frictionless wall is put
in front of the bumper, and the robot rolls into it at 1 m/s, every wheel
spinning at v / r. In the step of the impact, wheel 3 (the one behind)
is lifted by the pitch the wall's impulse and the front wheels' friction
give the platform: its normal impulse is 0, so Coulomb's law allows it no
friction. Dantzig's solver (DART's default primary) gives it 0.22 N s.

Then the same with DART's PGS as the only solver: here it does not
converge in the impact step, whatever its iterations, and DART sets that
step's impulses to zero (it says so on stderr); with Dantzig as its
fallback, the step is Dantzig's again.

    python3 dantzig_friction_without_normal.py
"""
import math
import os

import dartpy as dart
import numpy as np

DT = 2.5e-4
MU = 1000.0
SPEED = 1.0
R_WHEEL = 0.025
# PGS's iterations (DART's default is 30): neither converges on this impact (DART
# then sets every impulse to zero and says so).
PGS_ITERATIONS = 1000
URDF = os.path.join(os.path.dirname(os.path.abspath(__file__)), "caster-robot-free.urdf")


def welded_box(world, name, size, rotation, translation):
    skel = dart.dynamics.Skeleton(name)
    joint, body = skel.createWeldJointAndBodyNodePair()
    node = body.createShapeNode(dart.dynamics.BoxShape(list(size)))
    node.createCollisionAspect()
    node.createDynamicsAspect()
    tf = dart.math.Isometry3()
    tf.set_rotation(np.array(rotation, dtype=float))
    tf.set_translation(list(translation))
    joint.setTransformFromParentBodyNode(tf)
    world.addSkeleton(skel)
    return body, node


def owner(c, k):
    """The skeleton and body names of contact `c`'s collision object `k` (1 or 2)."""
    obj = c.collisionObject1 if k == 1 else c.collisionObject2
    body = obj.getShapeFrame().asShapeNode().getBodyNodePtr()
    return body.getSkeleton().getName(), body.getName()


def touches(c, body):
    key = (body.getSkeleton().getName(), body.getName())
    return key in (owner(c, 1), owner(c, 2))


def run(primary, primitive_shapes=None):
    """The impact step's wheel and wall impulses with `primary` as the only
    LCP solver; `primitive_shapes` sets FCL's primitive shape type (None:
    the release's default; `fcl_mesh_primitives.py`)."""
    world = dart.simulation.World()
    world.setTimeStep(DT)
    world.setGravity([0.0, 0.0, -9.81])
    cs = world.getConstraintSolver()
    if primitive_shapes is not None:
        cs.getCollisionDetector().setPrimitiveShapeType(primitive_shapes)
    if hasattr(cs, "getSecondaryBoxedLcpSolver"):
        solvers = {"dantzig": cs.getBoxedLcpSolver(), "pgs": cs.getSecondaryBoxedLcpSolver()}
        option = dart.constraint.PgsBoxedLcpSolverOption()
        option.mMaxIteration = PGS_ITERATIONS
        solvers["pgs"].setOption(option)
        cs.setSecondaryBoxedLcpSolver(None)  # DART ignores a primary that is the secondary
        cs.setBoxedLcpSolver(solvers[primary])
    elif primary != "dantzig":
        raise SystemExit("dartpy %s binds no choice of LCP solver" % dart.__version__)
    ground, gnode = welded_box(world, "ground", (100, 100, 1), np.eye(3), (0, 0, -0.5))
    gnode.getDynamicsAspect().setFrictionCoeff(1e9)
    robot = dart.utils.DartLoader().parseSkeletonString(open(URDF).read(), "")
    world.addSkeleton(robot)
    links = {robot.getBodyNode(i).getName(): robot.getBodyNode(i) for i in range(robot.getNumBodyNodes())}
    wheels = [links["wheel_%d" % i] for i in (1, 2, 3)]
    bumper = links["platform"]
    filt = cs.getCollisionOption().collisionFilter
    for body in links.values():
        if body not in wheels:
            filt.addBodyNodePairToBlackList(body, ground)
        for k in range(body.getNumShapeNodes()):
            body.getShapeNode(k).getDynamicsAspect().setFrictionCoeff(MU if body in wheels else 1e9)
    for i in range(robot.getNumJoints()):
        robot.getJoint(i).setLimitEnforcement(False)
    if hasattr(world, "getDeactivationOptions"):  # sleeping exists from 6.19
        world.getDeactivationOptions().mEnabled = False
    # The platform frame at its height on the wheels (FreeJoint: rotation vector, then translation).
    q = np.zeros(robot.getNumDofs())
    q[5] = 0.07
    robot.setPositions(q)
    # Settle on the wheels for 0.1 s, the horizontal motion and the joints held.
    for _ in range(400):
        world.step()
        dq = np.zeros(robot.getNumDofs())
        dq[0:2] = robot.getVelocities()[0:2]  # roll, pitch rates kept
        dq[5] = robot.getVelocities()[5]      # vertical kept
        robot.setVelocities(dq)
    robot.setVelocities(np.zeros(robot.getNumDofs()))
    x_front = float(bumper.getWorldTransform().translation()[0]) + 0.16
    wall, wnode = welded_box(world, "wall", (1, 100, 100), np.eye(3), (x_front + 0.5 + 0.25 * DT * SPEED, 0, 0))
    wnode.getDynamicsAspect().setFrictionCoeff(0.0)
    wnode.getDynamicsAspect().setRestitutionCoeff(0.0)
    for body in links.values():
        if body is not bumper:
            filt.addBodyNodePairToBlackList(body, wall)
    filt.addBodyNodePairToBlackList(ground, wall)
    # Rolling at 1 m/s along +x, every wheel spinning at v / r.
    root = robot.getRootJoint()
    dq = np.zeros(robot.getNumDofs())
    for name in ("spin_1", "spin_2", "spin_3"):
        j = robot.getJoint(name)
        dq[j.getIndexInSkeleton(0)] = SPEED / R_WHEEL
    robot.setVelocities(dq)
    root.setLinearVelocity(np.array([SPEED, 0.0, 0.0]))
    while True:
        world.step()
        res = world.getLastCollisionResult()
        contacts = [res.getContact(i) for i in range(res.getNumContacts())]
        hit = [c for c in contacts if touches(c, wall)]
        if hit:
            break
    rows = []
    for w in wheels:
        jn, jt = 0.0, 0.0
        for c in contacts:
            if touches(c, w):
                f = np.array(c.force) * DT
                n = np.array(c.normal)
                jn += abs(f @ n)
                jt += float(np.linalg.norm(f - (f @ n) * n))
        rows.append((w.getName(), jn, jt))
    wall_j = sum(abs(np.array(c.force) @ np.array(c.normal)) * DT for c in hit)
    return rows, wall_j


if __name__ == "__main__":
    for primary in ("dantzig", "pgs"):
        rows, wall_j = run(primary)
        print("%s: wall impulse in the impact step %.5f N s" % (primary, wall_j))
        for name, jn, jt in rows:
            flag = "  <- friction beyond mu * normal" if jt > MU * jn + 1e-12 else ""
            print("  %s: normal %.6f N s, friction %.6f N s%s" % (name, jn, jt, flag))
