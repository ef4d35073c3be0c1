#!/usr/bin/env python3
"""Smallest reproduction (Drake only): a discrete MultibodyPlant's point
contact with zero Hunt-Crossley dissipation loses energy at an impact, by
an amount set by the stiffness and the time step, not by the dissipation.

A 6.65 kg ball (the caster robot's mass) with gravity off moves at 1 m/s
into a box wall with point contact of stiffness k (combined) and dissipation
d = 0, so the continuous contact is perfectly elastic (e = 1). The ball's
speed after the contact, over its speed before, is printed for each discrete
approximation, stiffness and time step, with omega*dt (omega = sqrt(k/m)).

Run: target/drake-1.51.1/bin/python adapters/drake/upstream/drake_discrete_restitution.py
(docs/upstream/drake-discrete-contact-restitution.md has its output).
"""
import math

from pydrake.geometry import AddContactMaterial, Box, ProximityProperties, Sphere
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction, MultibodyPlantConfig
from pydrake.multibody.tree import SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

MASS_KG = 6.65
RADIUS_M = 0.16
SPEED_M_PER_S = 1.0


def restitution(approximation, stiffness, dt):
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=dt, contact_model="point", discrete_contact_approximation=approximation), builder)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    props = ProximityProperties()
    # Both geometries carry 2k: Drake combines stiffnesses in series (k).
    AddContactMaterial(dissipation=0.0, point_stiffness=2.0 * stiffness,
                       friction=CoulombFriction(0.0, 0.0), properties=props)
    ball = plant.AddRigidBody("ball", SpatialInertia(MASS_KG, [0, 0, 0], UnitInertia.SolidSphere(RADIUS_M)))
    plant.RegisterCollisionGeometry(ball, RigidTransform(), Sphere(RADIUS_M), "ball", props)
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform([-0.5 - RADIUS_M - 0.01, 0, 0]),
                                    Box(1.0, 10.0, 10.0), "wall", props)
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    pc = plant.GetMyMutableContextFromRoot(context)
    plant.SetFreeBodyPose(pc, ball, RigidTransform())
    plant.SetFreeBodySpatialVelocity(pc, ball, SpatialVelocity([0, 0, 0], [-SPEED_M_PER_S, 0, 0]))
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    steps = int(round(0.05 / dt))
    for k in range(1, steps + 1):
        simulator.AdvanceTo(k * dt)
    v = plant.EvalBodySpatialVelocityInWorld(pc, ball).translational()[0]
    return v / SPEED_M_PER_S


if __name__ == "__main__":
    print("approximation  k (N/m)   dt (s)     omega*dt  e (d = 0)")
    for approximation in ("lagged", "tamsi", "sap"):
        for stiffness in (1e5, 1e6, 1e7):
            for dt in (2.5e-4, 6.25e-5):
                wdt = math.sqrt(stiffness / MASS_KG) * dt
                print("%-13s  %-8.0e  %-9.3g  %-8.3f  %.4f"
                      % (approximation, stiffness, dt, wdt, restitution(approximation, stiffness, dt)))
