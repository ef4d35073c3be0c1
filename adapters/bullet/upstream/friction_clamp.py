#!/usr/bin/env python3
"""Bullet: the combined friction coefficient is clamped to 10, silently.

Needs PyBullet only (3.2.7). A thin plate (1 kg, 0.4 m square, 4 mm thick,
so that friction cannot tip it) rests on the ground plane under gravity and
is set sliding at 1 m/s. Both bodies have lateral friction sqrt(mu), so
the combined coefficient Bullet computes (their product) is mu, and the
plate must stop after v^2 / (2 mu g) while friction / normal force = mu.
Bullet clamps the product to 10 (btManifoldResult::calculateCombinedFriction,
MAX_FRICTION): every mu >= 10 slides like mu = 10.

What a user can set instead: the plate's anisotropicFriction (s, s, s)
(changeDynamics) scales each friction row's direction by s, so the row's
bound, clamped to 10, acts s times: with lateral friction mu / s and
s = mu / 10 the friction is mu again. The friction on the plate is then the
rows' impulses along their (scaled) directions, not the impulses PyBullet
reports, which are per unit of direction.

    python3 friction_clamp.py
"""
import math
import pybullet as pb

DT, V, G = 1e-3, 1.0, 9.81


def run(mu, scale):
    """Slid distance and friction / normal force in the first sliding step,
    the plate's friction rows scaled by `scale` (1: Bullet's plain rows)."""
    c = pb.connect(pb.DIRECT)
    pb.setGravity(0, 0, -G, physicsClientId=c)
    pb.setPhysicsEngineParameter(fixedTimeStep=DT, physicsClientId=c)
    ground = pb.createMultiBody(0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c), physicsClientId=c)
    shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.2, 0.2, 0.002], physicsClientId=c)
    plate = pb.createMultiBody(1.0, shape, basePosition=[0, 0, 0.002], physicsClientId=c)
    lateral = math.sqrt(mu / scale)
    for body in (ground, plate):
        pb.changeDynamics(body, -1, lateralFriction=lateral, linearDamping=0.0, physicsClientId=c)
    if scale != 1.0:
        pb.changeDynamics(plate, -1, anisotropicFriction=[scale] * 3, physicsClientId=c)
    for _ in range(200):
        pb.stepSimulation(physicsClientId=c)
    x0 = pb.getBasePositionAndOrientation(plate, physicsClientId=c)[0][0]
    pb.resetBaseVelocity(plate, [V, 0, 0], [0, 0, 0], physicsClientId=c)
    pb.stepSimulation(physicsClientId=c)
    points = pb.getContactPoints(plate, ground, physicsClientId=c)
    friction = [sum(p[10] * p[11][k] + p[12] * p[13][k] for p in points) for k in range(3)]
    ratio = math.sqrt(sum(f * f for f in friction)) / sum(p[9] for p in points)
    for _ in range(1000):
        pb.stepSimulation(physicsClientId=c)
    x = pb.getBasePositionAndOrientation(plate, physicsClientId=c)[0][0]
    pb.disconnect(c)
    return x - x0, ratio


if __name__ == "__main__":
    print("a plate sliding at %.1f m/s on the ground, combined friction mu" % V)
    for mu in (5.0, 10.0, 30.0, 100.0):
        slid, ratio = run(mu, 1.0)
        scale = max(1.0, mu / 10.0)
        slid_s, ratio_s = run(mu, scale)
        print("mu %6.1f: slid %.2f mm (expected %.2f mm), friction / normal %.3f; "
              "rows scaled by %g: slid %.2f mm, friction / normal %.3f"
              % (mu, slid * 1e3, V * V / (2 * mu * G) * 1e3, ratio, scale, slid_s * 1e3, ratio_s))
