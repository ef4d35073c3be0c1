//! `caster model impulse --spatial`: the spatial impact model
//! (`caster_model::spatial`, `docs/spatial.md`) at one configuration.

use std::io::Write;

use caster_model::spatial::{
    self, FrictionLaw, Root, SpatialError, SpatialGeometry, SpatialImpact, SpatialModel,
    SpatialWallContact,
};
use caster_model::{ModelError, RobotParams, WallContact};
use clap::Args;
use nalgebra::Vector3;
use serde_json::json;

use crate::CliError;
use crate::args::Common;
use crate::model_output::{emit, header};

/// The spatial model's options of `caster model impulse`.
#[derive(Debug, Args)]
pub struct SpatialArgs {
    /// The spatial model: free root, wheels that can lift, ground friction
    /// (rolling held, or Coulomb with --mu).
    #[arg(long)]
    pub spatial: bool,
    /// Coulomb friction coefficient at the wheels (left out: rolling held, μ → ∞).
    #[arg(long, requires = "spatial", allow_hyphen_values = true)]
    pub mu: Option<f64>,
    /// The bumper's contact height above the ground (m); default the platform height r + h.
    #[arg(
        long = "bumper-height",
        value_name = "M",
        requires = "spatial",
        allow_hyphen_values = true
    )]
    pub bumper_height: Option<f64>,
    /// Platform roll and pitch inertia (kg·m²); default ¼ m_pl R².
    #[arg(
        long = "roll-pitch-inertia",
        value_name = "KG_M2",
        requires = "spatial",
        allow_hyphen_values = true
    )]
    pub roll_pitch_inertia: Option<f64>,
    /// Hold the root level (roll, pitch and heave held), as the simulation's held root.
    #[arg(long = "held-level", requires = "spatial")]
    pub held_level: bool,
}

fn refused(e: &SpatialError) -> CliError {
    match e {
        SpatialError::Model(ModelError::InvalidInput { .. }) => CliError::usage(e.to_string()),
        _ => CliError::failed(e.to_string()),
    }
}

/// The spatial impulse for the planar query's twist and contact.
pub fn impulse(
    common: &Common,
    args: &SpatialArgs,
    params: &RobotParams,
    twist: &[f64; 3],
    wall: &WallContact,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let params = RobotParams {
        bumper_height_m: args.bumper_height.or(params.bumper_height_m),
        ..*params
    };
    params
        .validate()
        .map_err(|e| CliError::usage(format!("--bumper-height: {e}")))?;
    let geometry = SpatialGeometry {
        platform_roll_pitch_inertia_kg_m2: args
            .roll_pitch_inertia
            .unwrap_or_else(|| params.platform_inertia_roll_pitch_kg_m2()),
    };
    let model =
        SpatialModel::new(&params, &geometry, &common.phi_rad()).map_err(|e| refused(&e.into()))?;
    let nu = model
        .rolling_velocity(&Vector3::from(*twist))
        .map_err(|e| refused(&e.into()))?;
    let contact = SpatialWallContact::at_bumper_height(&params, wall);
    let law = args
        .mu
        .map_or(FrictionLaw::RollingHeld, |mu| FrictionLaw::Coulomb { mu });
    let root = if args.held_level {
        Root::HeldLevel
    } else {
        Root::Free
    };
    let r = spatial::impact(&model, &nu, &contact, root, law).map_err(|e| refused(&e))?;
    let value = json!({
        "impact": r,
        "inputs": {
            "phi_deg": common.phi_deg,
            "twist_before": twist,
            "contact_point_in_body_m": <[f64; 3]>::from(contact.point_in_body),
            "normal_in_body": wall.normal_in_body.as_slice(),
            "restitution": wall.restitution,
            "bumper_height_m": params.bumper_contact_height_m(),
            "platform_roll_pitch_inertia_kg_m2": geometry.platform_roll_pitch_inertia_kg_m2,
            "wheel_contact_points_in_body_m": (0..3)
                .map(|i| <[f64; 3]>::from(model.wheel_contact_point(i)))
                .collect::<Vec<_>>(),
        },
    });
    let table = header(common, "Spatial wall impact") + &table(&r);
    emit(out, common.json, &value, &table)
}

fn table(r: &SpatialImpact) -> String {
    let law = match r.law {
        FrictionLaw::RollingHeld => "rolling held (μ → ∞)".to_owned(),
        FrictionLaw::Coulomb { mu } => format!("Coulomb, μ = {mu}"),
    };
    let [vx, vy, wz] = r.twist_after;
    let [roll, pitch, heave] = r.roll_pitch_heave_after;
    let mut t = format!(
        "  law              {law}, root {:?}\n  wall impulse     {:.8} N·s (compression {:.8})\n  v_n before       {:.8} m/s\n  modes            {}\n",
        r.root,
        r.wall_impulse_n_s,
        r.compression_impulse_n_s,
        r.normal_velocity_before_m_per_s,
        r.modes.join(" → ")
    );
    for (i, w) in r.wheels.iter().enumerate() {
        let fate = w.fate();
        t += &format!(
            "  wheel {}          normal {:.8} N·s, tangential ({:.8}, {:.8}) N·s, {fate}\n",
            i + 1,
            w.normal_n_s,
            w.tangential_n_s[0],
            w.tangential_n_s[1]
        );
    }
    t + &format!(
        "  twist after      ({vx:.8}, {vy:.8}, {wz:.8})\n  ω_x, ω_y         ({roll:.8}, {pitch:.8}) rad/s, heave {heave:.8} m/s\n  energy lost      {:.8} J\n  residuals        {} (each ≤ {:e})\n",
        r.energy_lost_j,
        residual_list(r),
        spatial::RESIDUAL_TOLERANCE
    )
}

/// The impact's own residuals, law by law, relative.
fn residual_list(r: &SpatialImpact) -> String {
    r.residuals
        .by_law()
        .iter()
        .map(|(law, v)| format!("{} {v:.1e}", law.name()))
        .collect::<Vec<_>>()
        .join(", ")
}
