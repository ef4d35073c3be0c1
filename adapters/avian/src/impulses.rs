//! What every contact gave in one step, summed over the substeps.
//!
//! Avian's solver (a soft-step TGS) applies, in each substep, the clamped
//! accumulated impulse of each contact point (warm start, then the biased
//! solve and the relaxation add to it), and after the substeps a
//! restitution pass adds to the last one. Its `ContactPoint::normal_impulse`
//! does not report that total (its `total_impulse` adds the accumulated
//! impulse after the biased solve and again after the relaxation), and it
//! reports no friction total at all. So this module reads the solver's
//! constraints itself: the accumulated normal and tangent impulses after
//! every substep's relaxation, and the restitution pass's increment after
//! it. The impulse `p` of a constraint acts on its `body2` (`-p` on `body1`).

use std::collections::BTreeMap;

use avian3d::dynamics::solver::constraint_graph::ConstraintGraph;
use avian3d::math::Vector;
use avian3d::prelude::*;
use bevy::prelude::*;

/// One contact point's impulse over the step, as it acts on `body2`.
#[derive(Debug, Clone, Copy, Default)]
pub struct PointSum {
    pub normal: Vector,
    pub tangential: Vector,
    /// The contact point on `body1` and on `body2` (world, at the step's start).
    pub at_1: Vector,
    pub at_2: Vector,
    /// The last substep's accumulated normal impulse (for the restitution increment).
    last_normal: f64,
}

/// (body1, body2, constraint index in its colour, colour, point index).
pub type PointKey = (Entity, Entity, usize, usize, usize);

/// Every contact point's sums over the step, in a fixed order (a `BTreeMap`:
/// the readings add them up in the same order every run).
#[derive(Resource, Default)]
pub struct StepImpulses {
    pub points: BTreeMap<PointKey, PointSum>,
}

type Bodies<'w, 's> = Query<
    'w,
    's,
    (
        &'static Position,
        &'static Rotation,
        &'static ComputedCenterOfMass,
    ),
>;

fn com_of(bodies: &Bodies, e: Entity) -> Vector {
    bodies
        .get(e)
        .map_or(Vector::ZERO, |(p, r, c)| p.0 + r.0 * c.0)
}

/// After each substep's relaxation: add the impulse the substep applied.
pub fn add_substep(graph: Res<ConstraintGraph>, bodies: Bodies, mut sums: ResMut<StepImpulses>) {
    for (colour, group) in graph.colors.iter().enumerate() {
        for (k, c) in group.contact_constraints.iter().enumerate() {
            let t = c.tangent_directions();
            let (com1, com2) = (com_of(&bodies, c.body1), com_of(&bodies, c.body2));
            for (i, point) in c.points.iter().enumerate() {
                let jn = point.normal_part.impulse;
                let jt = point
                    .tangent_part
                    .as_ref()
                    .map_or(Default::default(), |p| p.impulse);
                let sum = sums
                    .points
                    .entry((c.body1, c.body2, colour, k, i))
                    .or_default();
                sum.normal += jn * c.normal;
                sum.tangential += jt.x * t[0] + jt.y * t[1];
                sum.at_1 = com1 + point.anchor1;
                sum.at_2 = com2 + point.anchor2;
                sum.last_normal = jn;
            }
        }
    }
}

/// After the restitution pass: add its increment to the last substep's.
pub fn add_restitution(graph: Res<ConstraintGraph>, mut sums: ResMut<StepImpulses>) {
    for (colour, group) in graph.colors.iter().enumerate() {
        for (k, c) in group.contact_constraints.iter().enumerate() {
            for (i, point) in c.points.iter().enumerate() {
                if let Some(sum) = sums.points.get_mut(&(c.body1, c.body2, colour, k, i)) {
                    sum.normal += (point.normal_part.impulse - sum.last_normal) * c.normal;
                    sum.last_normal = point.normal_part.impulse;
                }
            }
        }
    }
}
