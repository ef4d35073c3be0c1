#!/usr/bin/env python3
"""Bullet: a contact found while the bodies are still apart spends the bounce.

Needs PyBullet only (3.2.7). One free ball (2 kg, radius 0.1 m, no gravity)
at 1.5 m/s into a static plane 0.12 m from its centre, restitution 0.8 (the
ball's 1 times the plane's 0.8), time step 1 ms, 100 steps. Prints the ball's
velocity after, for Bullet's default contact settings and for two changes.
Expected: -1.2 m/s (e times the approach speed).

    python3 speculative_contact_restitution.py
"""
import pybullet as pb

M, R, V, E, DT = 2.0, 0.1, 1.5, 0.8, 1e-3


def run(**params):
    c = pb.connect(pb.DIRECT)
    pb.setGravity(0, 0, 0, physicsClientId=c)
    pb.setPhysicsEngineParameter(fixedTimeStep=DT, restitutionVelocityThreshold=0.0,
                                 physicsClientId=c, **params)
    ball = pb.createMultiBody(M, pb.createCollisionShape(pb.GEOM_SPHERE, radius=R, physicsClientId=c),
                              basePosition=[0, 0, 1], physicsClientId=c)
    plane = pb.createCollisionShape(pb.GEOM_PLANE, planeNormal=[-1, 0, 0], physicsClientId=c)
    wall = pb.createMultiBody(0, plane, basePosition=[R + 0.02, 0, 0], physicsClientId=c)
    pb.changeDynamics(ball, -1, restitution=1.0, linearDamping=0, angularDamping=0, physicsClientId=c)
    pb.changeDynamics(wall, -1, restitution=E, physicsClientId=c)
    pb.resetBaseVelocity(ball, [V, 0, 0], [0, 0, 0], physicsClientId=c)
    steps = 0
    for _ in range(100):
        pb.stepSimulation(physicsClientId=c)
        if pb.getContactPoints(ball, wall, physicsClientId=c):
            steps += 1
    v = pb.getBaseVelocity(ball, physicsClientId=c)[0][0]
    pb.disconnect(c)
    return v, steps


if __name__ == "__main__":
    print("expected velocity after: %.4f m/s" % (-E * V))
    for label, params in [
        ("Bullet's defaults (contactBreakingThreshold 0.02 m, contactERP 0.2)", {}),
        ("contactBreakingThreshold 1e-4 m", {"contactBreakingThreshold": 1e-4}),
        ("contactBreakingThreshold 1e-4 m, contactERP 0", {"contactBreakingThreshold": 1e-4, "contactERP": 0.0}),
    ]:
        v, steps = run(**params)
        print("%-70s velocity after %+.4f m/s, %d steps with a contact point" % (label, v, steps))
