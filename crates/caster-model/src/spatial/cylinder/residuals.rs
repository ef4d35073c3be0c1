//! A cylinder impact assembled from its mode and checked law by law on its
//! own numbers: the velocity after recomputed from the impulses, momentum
//! summed body by body, every end's sign, cone and rest.

use nalgebra::{DVector, Vector3};

use super::super::residuals::Residuals;
use super::super::{
    FrictionLaw, SpatialError, SpatialModel, SpatialWallContact, Velocity, planar_twist,
    roll_pitch_heave,
};
use super::family::deepest;
use super::{CHAINS, CylinderImpact, CylinderWheels, ENDS, EndImpulse, Trial};

/// Everything an impact is assembled from.
pub(super) struct Parts<'a> {
    pub model: &'a SpatialModel,
    pub wheels: &'a CylinderWheels,
    pub contact: &'a SpatialWallContact,
    pub mu: Option<f64>,
    pub nu_before: &'a Velocity,
    pub trial: &'a Trial,
    pub friction_needed: f64,
}

/// The impact, if it keeps every law.
///
/// # Errors
/// [`SpatialError::Residual`] naming the first law broken.
pub(super) fn assemble(p: &Parts<'_>) -> Result<CylinderImpact, SpatialError> {
    let (model, wheels) = (p.model, p.wheels);
    let wall = model.wall_row(p.contact);
    let v_n = (wall * p.nu_before)[0];
    let compression = -v_n / p.trial.wall_rate;
    let total = (1.0 + p.contact.restitution) * compression;
    let lambda = p.trial.fam.member(&deepest(&p.trial.fam, p.mu)?.x) * total;
    let impulses = end_impulses(p.trial, &lambda);
    let mut generalized = wall.transpose() * total;
    for i in 0..CHAINS {
        for (j, imp) in wheels.end_jacobians(model, i).iter().zip(&impulses[i]) {
            generalized += j.transpose() * imp;
        }
    }
    let nu_after = p.nu_before + model.solve(&generalized);
    let residuals = laws(p, &impulses, &nu_after, total);
    if let Some((law, value)) = residuals.broken() {
        return Err(SpatialError::Residual {
            law,
            value,
            modes: p.trial.name(),
        });
    }
    let ends = std::array::from_fn(|i| {
        let points = wheels.end_points(model, i);
        let jac = wheels.end_jacobians(model, i);
        std::array::from_fn(|e| EndImpulse {
            point_in_body_m: points[e].into(),
            impulse_n_s: impulses[i][e].into(),
            velocity_after_m_per_s: (jac[e] * nu_after).into(),
        })
    });
    Ok(CylinderImpact {
        law: p
            .mu
            .map_or(FrictionLaw::RollingHeld, |mu| FrictionLaw::Coulomb { mu }),
        width_m: wheels.width_m,
        friction_needed: p.friction_needed,
        wall_impulse_n_s: total,
        compression_impulse_n_s: compression,
        normal_velocity_before_m_per_s: v_n,
        mode: p.trial.name(),
        ends,
        velocity_before: (*p.nu_before).into(),
        velocity_after: nu_after.into(),
        twist_after: planar_twist(&nu_after),
        roll_pitch_heave_after: roll_pitch_heave(&nu_after),
        energy_lost_j: model.kinetic_energy_j(p.nu_before) - model.kinetic_energy_j(&nu_after),
        residuals,
    })
}

/// Each end's impulse, zero at the ends off the ground.
fn end_impulses(trial: &Trial, lambda: &DVector<f64>) -> [[Vector3<f64>; ENDS]; CHAINS] {
    let mut out = [[Vector3::zeros(); ENDS]; CHAINS];
    let mut next = 0;
    for (i, c) in trial.contacts.iter().enumerate() {
        for (e, slot) in out[i].iter_mut().enumerate() {
            if c.touches(e) {
                *slot = Vector3::new(lambda[next], lambda[next + 1], lambda[next + 2]);
                next += 3;
            }
        }
    }
    out
}

/// The laws, each relative as the ball wheels' are
/// ([`super::super::residuals`]).
fn laws(
    p: &Parts<'_>,
    impulses: &[[Vector3<f64>; ENDS]; CHAINS],
    nu_after: &Velocity,
    total: f64,
) -> Residuals {
    let (model, wheels) = (p.model, p.wheels);
    let wall = model.wall_row(p.contact);
    let v_n = (wall * p.nu_before)[0].abs();
    let j = total.abs().max(f64::MIN_POSITIVE);
    let mut worst = Worst::default();
    for i in 0..CHAINS {
        let jac = wheels.end_jacobians(model, i);
        for e in 0..ENDS {
            let imp = impulses[i][e];
            let dc = jac[e] * (nu_after - p.nu_before);
            let after = jac[e] * nu_after;
            worst.no_pull = worst.no_pull.max((-imp.z).max(0.0) / j);
            worst.no_sinking = worst.no_sinking.max((-after.z).max(0.0) / v_n);
            if p.trial.contacts[i].touches(e) {
                if let Some(mu) = p.mu {
                    worst.cone = worst.cone.max((imp.xy().norm() - mu * imp.z).max(0.0) / j);
                }
                worst.complementarity = worst.complementarity.max(dc.norm() / v_n);
            } else {
                worst.complementarity = worst.complementarity.max(imp.norm() / j);
            }
        }
    }
    let t0 = model.kinetic_energy_j(p.nu_before);
    let t1 = model.kinetic_energy_j(nu_after);
    let e = p.contact.restitution;
    let v_after = (wall * nu_after)[0];
    Residuals {
        momentum: momentum(p, impulses, nu_after, j),
        energy: ((t1 - t0) / t0).max(0.0),
        no_pull: worst.no_pull,
        no_sinking: worst.no_sinking,
        cone: worst.cone,
        // No end slips: the law has nothing to hold.
        maximum_dissipation: None,
        complementarity: Some(worst.complementarity),
        wall_compression: Some(((v_after + v_n) / (1.0 + e) - v_n).abs() / v_n),
    }
}

#[derive(Default)]
struct Worst {
    no_pull: f64,
    no_sinking: f64,
    cone: f64,
    complementarity: f64,
}

/// Linear and angular momentum about `C` summed over the seven bodies,
/// against the wall's and every end's impulse and moment.
fn momentum(
    p: &Parts<'_>,
    impulses: &[[Vector3<f64>; ENDS]; CHAINS],
    nu_after: &Velocity,
    j: f64,
) -> f64 {
    let model = p.model;
    let (l0, a0) = model.momentum(p.nu_before);
    let (l1, a1) = model.momentum(nu_after);
    let n = p.contact.normal_in_body;
    // `j` is the wall impulse (positive: the wall pushes).
    let wall = Vector3::new(n.x, n.y, 0.0) * j;
    let q_wall = p.contact.point_in_body;
    let mut force = wall;
    let mut moment = q_wall.cross(&wall);
    let mut arm = q_wall.norm();
    for i in 0..CHAINS {
        for (q, imp) in p.wheels.end_points(model, i).iter().zip(&impulses[i]) {
            force += imp;
            moment += q.cross(imp);
            arm = arm.max(q.norm());
        }
    }
    let linear = ((l1 - l0) - force).amax() / j;
    let angular = ((a1 - a0) - moment).amax() / (j * arm);
    linear.max(angular)
}
