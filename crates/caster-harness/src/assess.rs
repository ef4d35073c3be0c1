//! One impact assessed from what the engine did: the model's prediction at
//! the state measured just before it, the measurement, the errors, the
//! impact's residuals and the verdict. Pure: the run owns the engine and
//! hands over the impact and its steps. Every impact of a scene goes
//! through here, the first and, in a repeated-impact scene, each later one.

use caster_model::WallContact;
use caster_model::corner::plastic_corner;
use caster_model::operational::{WheelDynamics, operational_inertia};
use caster_model::planar::rotate;
use caster_subject::{EngineBounce, Precision, RootMode};
use nalgebra::{Vector2, Vector3};

use crate::consistency::{self, ContactStep, ImpactLog, ImpactResiduals, ImpactSetting};
use crate::cylinder::{self, predict_cylinder};
use crate::episode::Impact;
use crate::error::RunError;
use crate::judge::{by_residuals, judge, reference};
use crate::predict::{Errors, Predictions, compare, measure, predict, twist_error};
use crate::report::{CornerExact, CornerImpact, JudgedBy, Measured, Reference, WallGeometry};
use crate::scene::{Corner, RestitutionMode, Scene};
use crate::spatial::predict_spatial;

/// What one impact is assessed from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ImpactInput<'a> {
    /// The scene (robot, engine settings, wall material, tolerances).
    pub scene: &'a Scene,
    /// What the subject's own bounce is judged against.
    pub bounce: EngineBounce,
    /// What decides the verdict.
    pub judged_by: JudgedBy,
    /// The wall this impact met.
    pub wall: &'a WallGeometry,
    /// The impact: the states around it and its sums.
    pub impact: &'a Impact,
    /// Every step after the state before it.
    pub steps: &'a [ContactStep],
    /// The wall contact's normal velocity in the state before (m/s).
    pub pre_normal_velocity_m_per_s: f64,
    /// The engine's precision (the rounding laws' tolerances).
    pub precision: Precision,
}

/// One impact, assessed.
#[derive(Debug, Clone)]
pub(crate) struct Assessment {
    /// The models' predictions from the state before.
    pub predicted: Predictions,
    /// What the engine did.
    pub measured: Measured,
    /// The errors between them.
    pub errors: Errors,
    /// The impact's residuals.
    pub residuals: ImpactResiduals,
    /// What it is judged against (none when judged by its residuals).
    pub reference: Option<Reference>,
    /// Why the cylinder model has no solution here, where it was asked.
    pub no_cylinder: Option<String>,
    /// One line per check not met (empty: passed).
    pub failures: Vec<String>,
}

/// The wall's contact in the model, at the heading of `pre`.
pub(crate) fn wall_contact(scene: &Scene, wall: &WallGeometry, heading_rad: f64) -> WallContact {
    WallContact {
        contact_in_body: Vector2::from(wall.contact_in_body_m),
        normal_in_body: Vector2::from(rotate(-heading_rad, wall.normal_in_world)),
        restitution: scene.wall.restitution,
    }
}

/// Predict, measure, compare, take the residuals and judge one impact.
///
/// # Errors
/// A prediction the model cannot make, or residuals that cannot be measured.
pub(crate) fn assess(input: &ImpactInput<'_>) -> Result<Assessment, RunError> {
    let scene = input.scene;
    let pre = &input.impact.pre.state;
    let contact = wall_contact(scene, input.wall, pre.heading_rad);
    let phi_pre = pre.chains.map(|c| c.phi_rad);
    let u_pre = Vector3::from(pre.twist_in_body);
    let mut predicted = predict(&scene.robot, &phi_pre, &u_pre, &contact)?;
    if scene.engine.root == RootMode::Free {
        predicted.spatial = Some(predict_spatial(&scene.robot, &scene.engine, pre, &contact)?);
    }
    let mut no_cylinder = None;
    if cylinder::applies(&scene.engine) {
        match predict_cylinder(&scene.robot, &scene.engine, pre, &contact)? {
            Ok(c) => predicted.cylinder = Some(c),
            Err(why) => no_cylinder = Some(why),
        }
    }
    let measured = measure(&scene.robot, input.impact, &contact);
    let residuals = ImpactResiduals {
        precision: input.precision,
        ..consistency::residuals(&setting(input), &log(input))?
    };
    let errors = compare(&measured, &predicted, input.wall.bumper.radius_m);
    let failures = match input.judged_by {
        JudgedBy::Reference => judge(
            scene.mode(),
            input.bounce,
            scene.wall.restitution,
            &scene.tolerances,
            &measured,
            &predicted,
            &errors,
            &residuals,
        ),
        JudgedBy::Residuals => by_residuals(&residuals),
    };
    let reference = (input.judged_by == JudgedBy::Reference)
        .then(|| reference(scene.mode(), input.bounce, &predicted));
    Ok(Assessment {
        predicted,
        measured,
        errors,
        residuals,
        reference,
        no_cylinder,
        failures,
    })
}

fn setting<'a>(input: &ImpactInput<'a>) -> ImpactSetting<'a> {
    let scene = input.scene;
    ImpactSetting {
        params: &scene.robot,
        settings: &scene.engine,
        contact_in_body_m: input.wall.contact_in_body_m,
        normal_in_world: input.wall.normal_in_world,
        wall_friction: scene.wall.friction,
        mode: scene.mode(),
        restitution: scene.wall.restitution,
    }
}

fn log<'a>(input: &ImpactInput<'a>) -> ImpactLog<'a> {
    ImpactLog {
        pre: &input.impact.pre,
        steps: input.steps,
        pre_normal_velocity_m_per_s: input.pre_normal_velocity_m_per_s,
    }
}

/// A corner impact: each wall's share as the engine reports it, and for a
/// plastic wall with the root held level the exact two-contact model's
/// (`caster_model::corner`) from the state before, with the failure lines
/// of each wall's impulse and the twist against it.
pub(crate) fn assess_corner(
    scene: &Scene,
    corner: Corner,
    walls: [&WallGeometry; 2],
    impact: &Impact,
    wall_impulses_n_s: [f64; 2],
) -> Result<CornerImpact, RunError> {
    let pre = &impact.pre.state;
    let mut out = CornerImpact {
        angle_deg: corner.angle_deg,
        offset_steps: corner.offset_steps,
        second_normal_in_body: rotate(-pre.heading_rad, walls[1].normal_in_world),
        wall_impulses_n_s,
        exact: None,
        failures: Vec::new(),
    };
    let plastic = scene.mode() == RestitutionMode::Plastic;
    if !plastic || scene.engine.root != RootMode::HeldLevel {
        return Ok(out);
    }
    let phi = pre.chains.map(|c| c.phi_rad);
    let inertia = operational_inertia(&scene.robot, &phi, WheelDynamics::Included);
    let [a, b] = walls.map(|w| wall_contact(scene, w, pre.heading_rad));
    let u = Vector3::from(pre.twist_in_body);
    let exact = plastic_corner(&inertia, &u, [&a, &b]).map_err(RunError::Model)?;
    let total: f64 = exact.impulses_n_s.iter().sum();
    let t = &scene.tolerances;
    for k in 0..2 {
        let rel = (wall_impulses_n_s[k] - exact.impulses_n_s[k]) / total;
        if rel.abs() > t.impulse_rel {
            out.failures.push(format!(
                "wall {}'s impulse {:.6} N·s is {:+.4} % of the corner's from the exact two-contact model ({:.6} N·s); tolerance {} %",
                k + 1,
                wall_impulses_n_s[k],
                100.0 * rel,
                exact.impulses_n_s[k],
                100.0 * t.impulse_rel
            ));
        }
    }
    let twist_rel = twist_error(
        impact.post.state.twist_in_body,
        exact.twist_after,
        pre.twist_in_body,
        walls[0].bumper.radius_m,
    );
    if twist_rel > t.twist_rel {
        out.failures.push(format!(
            "post-impact twist is {:.4} % of |v_C⁻| from the exact two-contact model's (ω scaled by the bumper radius); tolerance {} %",
            100.0 * twist_rel,
            100.0 * t.twist_rel
        ));
    }
    out.exact = Some(CornerExact {
        impulses_n_s: exact.impulses_n_s,
        twist_after: exact.twist_after,
        twist_rel_error: twist_rel,
    });
    Ok(out)
}
