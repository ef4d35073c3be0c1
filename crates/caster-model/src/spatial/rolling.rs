//! Law 1, rolling held (μ → ∞): each wheel either stays and rolls (its
//! contact velocity stays zero in all three directions) or lifts (no contact
//! impulse). The robot rolls on the ground before the impact, so every
//! velocity and impulse is proportional to the wall impulse `Λ`: the mode is
//! one for the whole impact, found by trying all 2³ of them, and the wall's
//! Poisson restitution is Newton's, `Λ = −(1+e) v_n / (w Δν₁)`, with `Δν₁`
//! the response to a unit wall impulse in that mode.

use nalgebra::Vector3;

use super::rates::Mode;
use super::{
    FrictionLaw, ImpactParts, Root, Row, SpatialError, SpatialImpact, SpatialModel,
    SpatialWallContact, Velocity, mode_name, prepare_rolling, unit_response,
};
use crate::kinematics::CHAINS;

/// How negative, per unit wall impulse, a staying wheel's normal impulse may
/// be (and, relative to the wall's own velocity change, a lifted wheel's
/// separation velocity) and still count as zero. The quantities are ratios of
/// order one, computed to ~1e-15; a mode on the boundary (a wheel exactly
/// unloaded) is consistent both ways and gives the same velocities.
pub const MODE_SIGN_TOLERANCE: f64 = 1e-12;

/// Two consistent modes are the same solution when their post-impact
/// velocities agree to this, relative to the largest velocity.
pub const SAME_SOLUTION_TOLERANCE: f64 = 1e-9;

/// One mode tried: which wheels stay.
struct Trial {
    name: String,
    staying: [bool; CHAINS],
    dv: Velocity,
    wheel_impulses: [Vector3<f64>; CHAINS],
    hold: [f64; 3],
}

fn try_mode(
    model: &SpatialModel,
    wall: &Row,
    root: Root,
    staying: [bool; CHAINS],
) -> Result<Option<Trial>, SpatialError> {
    let mut rows = Vec::new();
    // Held level, the three normal rows are the one heave row of the hold.
    let per_wheel = if root == Root::HeldLevel { 2 } else { 3 };
    for (i, stays) in staying.iter().enumerate() {
        if *stays {
            let j = model.wheel_contact_jacobian(i);
            rows.extend((0..per_wheel).map(|k| j.fixed_rows::<1>(k).into_owned()));
        }
    }
    if root == Root::HeldLevel {
        rows.extend(SpatialModel::held_level_rows());
    }
    let (dv, lambda) = unit_response(model, wall, &rows)?;
    let wall_rate = (wall * dv)[0];
    let mut wheel_impulses = [Vector3::zeros(); CHAINS];
    let mut next = 0;
    for i in 0..CHAINS {
        if staying[i] {
            let normal = if per_wheel == 3 {
                lambda[next + 2]
            } else {
                0.0
            };
            wheel_impulses[i] = Vector3::new(lambda[next], lambda[next + 1], normal);
            next += per_wheel;
            if wheel_impulses[i].z < -MODE_SIGN_TOLERANCE {
                return Ok(None);
            }
        } else {
            let separation = (model.wheel_contact_jacobian(i).fixed_rows::<1>(2) * dv)[0];
            if separation < -MODE_SIGN_TOLERANCE * wall_rate {
                return Ok(None);
            }
        }
    }
    let hold = if root == Root::HeldLevel {
        [lambda[next], lambda[next + 1], lambda[next + 2]]
    } else {
        [0.0; 3]
    };
    let name = mode_name(staying.map(|s| if s { 'R' } else { 'L' }));
    Ok(Some(Trial {
        name,
        staying,
        dv,
        wheel_impulses,
        hold,
    }))
}

/// The modes to try: all 2³ for a free root; with the root held level every
/// wheel stays (the hold, not the ground, takes the impact's moment).
fn candidate_modes(root: Root) -> Vec<[bool; CHAINS]> {
    match root {
        Root::HeldLevel => vec![[true; CHAINS]],
        Root::Free => (0..8u8)
            .rev()
            .map(|bits| std::array::from_fn(|i| bits & (1 << i) != 0))
            .collect(),
    }
}

/// The impact under law 1.
///
/// # Errors
/// As [`super::impact`].
pub fn impact(
    model: &SpatialModel,
    nu_before: &Velocity,
    contact: &SpatialWallContact,
    root: Root,
) -> Result<SpatialImpact, SpatialError> {
    let (wall, v_n) = prepare_rolling(model, nu_before, contact)?;
    let mut consistent: Vec<Trial> = Vec::new();
    for staying in candidate_modes(root) {
        if let Some(trial) = try_mode(model, &wall, root, staying)? {
            consistent.push(trial);
        }
    }
    let Some(first) = consistent.first() else {
        return Err(SpatialError::NoSolution { at: String::new() });
    };
    let jump = |t: &Trial| t.dv * (-v_n / (wall * t.dv)[0]);
    let scale = nu_before.amax().max(jump(first).amax());
    if consistent
        .iter()
        .any(|t| (jump(t) - jump(first)).amax() > SAME_SOLUTION_TOLERANCE * scale)
    {
        return Err(SpatialError::NotUnique {
            compression_impulses_n_s: consistent.iter().map(|t| -v_n / (wall * t.dv)[0]).collect(),
            modes: consistent.into_iter().map(|t| t.name).collect(),
        });
    }
    let trial = &consistent[0];
    let compression = -v_n / (wall * trial.dv)[0];
    let total = (1.0 + contact.restitution) * compression;
    SpatialImpact::new(ImpactParts {
        model,
        contact,
        law: FrictionLaw::RollingHeld,
        root,
        nu_before: *nu_before,
        wall_impulse: total,
        compression,
        wheel_impulses: trial.wheel_impulses.map(|p| p * total),
        hold_impulses: trial.hold.map(|h| h * total),
        slipped: [false; CHAINS],
        modes: vec![trial.name.clone()],
        single_phase: Some(
            trial
                .staying
                .map(|s| if s { Mode::Stick } else { Mode::Lift }),
        ),
    })
}
