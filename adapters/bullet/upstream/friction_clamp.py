#!/usr/bin/env python3
"""Bullet: the combined friction coefficient is clamped to 10, silently.

Needs PyBullet only (3.2.7). A thin plate (1 kg, 0.4 m square, 4 mm thick,
so that friction cannot tip it) rests on the ground plane under gravity and
is set sliding at 1 m/s. Both bodies have lateral friction sqrt(mu), so
the combined coefficient Bullet computes (their product) is mu, and the
plate must stop after v^2 / (2 mu g) while friction / normal force = mu.
Bullet clamps the product to 10 (btManifoldResult::calculateCombinedFriction,
MAX_FRICTION): every mu >= 10 slides like mu = 10.

    python3 friction_clamp.py
"""
import math
import pybullet as pb

DT, V, G = 1e-3, 1.0, 9.81


def run(mu):
    c = pb.connect(pb.DIRECT)
    pb.setGravity(0, 0, -G, physicsClientId=c)
    pb.setPhysicsEngineParameter(fixedTimeStep=DT, physicsClientId=c)
    ground = pb.createMultiBody(0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c), physicsClientId=c)
    shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.2, 0.2, 0.002], physicsClientId=c)
    plate = pb.createMultiBody(1.0, shape, basePosition=[0, 0, 0.002], physicsClientId=c)
    for body in (ground, plate):
        pb.changeDynamics(body, -1, lateralFriction=math.sqrt(mu), linearDamping=0.0, physicsClientId=c)
    for _ in range(200):
        pb.stepSimulation(physicsClientId=c)
    x0 = pb.getBasePositionAndOrientation(plate, physicsClientId=c)[0][0]
    pb.resetBaseVelocity(plate, [V, 0, 0], [0, 0, 0], physicsClientId=c)
    pb.stepSimulation(physicsClientId=c)
    points = pb.getContactPoints(plate, ground, physicsClientId=c)
    ratio = sum(math.hypot(p[10], p[12]) for p in points) / sum(p[9] for p in points)
    for _ in range(1000):
        pb.stepSimulation(physicsClientId=c)
    x = pb.getBasePositionAndOrientation(plate, physicsClientId=c)[0][0]
    pb.disconnect(c)
    return x - x0, ratio


if __name__ == "__main__":
    print("a plate sliding at %.1f m/s on the ground, combined friction mu" % V)
    for mu in (5.0, 10.0, 30.0, 100.0):
        slid, ratio = run(mu)
        print("mu %6.1f: slid %.2f mm (expected %.2f mm); friction / normal force in the first step %.3f"
              % (mu, slid * 1e3, V * V / (2 * mu * G) * 1e3, ratio))
