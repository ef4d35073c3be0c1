//! `caster model …`: one analytic quantity at one configuration.

use std::io::Write;

use caster_model::kinematics::{SingularPhi3, actuator_condition, actuator_singular_phi3};
use caster_model::noc::{NocModel, jp_condition};
use caster_model::{Formulation, ModelError, WallContact, formulation};
use clap::{Args, Subcommand};
use nalgebra::{Vector2, Vector3};
use serde_json::json;

use crate::CliError;
use crate::args::{Common, pair, triple, wheels};
use crate::model_output::{emit, header};

/// Arguments of `caster model`.
#[derive(Debug, Args)]
pub struct ModelArgs {
    #[command(subcommand)]
    query: Query,
}

#[derive(Debug, Subcommand)]
enum Query {
    /// Operational-space inertia [I_uu] at C, body frame (Eq. 45; Eq. 47 alone with --no-wheels).
    Inertia {
        #[command(flatten)]
        common: Common,
        /// The model without wheel dynamics (platform only).
        #[arg(long)]
        no_wheels: bool,
    },
    /// Each chain's joint rates (η̇, θ̇, φ̇) in rad/s for a platform twist (Eqs. 13–15).
    Rates {
        #[command(flatten)]
        common: Common,
        /// Platform twist v_x,v_y,ω at C, body frame (m/s, m/s, rad/s).
        #[arg(long, value_name = "VX,VY,WZ", value_parser = triple, allow_hyphen_values = true)]
        twist: [f64; 3],
    },
    /// Impulse of a wall impact at a contact point (Eqs. 59–62).
    Impulse(ImpulseArgs),
    /// Operational force (F_x, F_y, M_z) at C, body frame, for a motion (u, u̇) (Eq. 44).
    Force {
        #[command(flatten)]
        common: Common,
        /// Platform twist v_x,v_y,ω at C, body frame.
        #[arg(long, value_name = "VX,VY,WZ", value_parser = triple, allow_hyphen_values = true)]
        twist: [f64; 3],
        /// Its time derivative (body-frame components), m/s², m/s², rad/s².
        #[arg(long = "twist-rate", value_name = "AX,AY,ALPHA", value_parser = triple, allow_hyphen_values = true)]
        twist_rate: [f64; 3],
        /// The model without wheel dynamics (platform only).
        #[arg(long)]
        no_wheels: bool,
    },
    /// Actuator torques (τ_θ1, τ_θ2, τ_φ3) for a joint-space motion (Eq. 52; `--formulation noc` adds Eqs. 26–27).
    Torque(TorqueArgs),
    /// Conditioning of the actuator set (θ1, θ2, φ3) and of J_p (Eq. 23) here, and the singular φ3 for this φ1, φ2.
    Singularity {
        #[command(flatten)]
        common: Common,
    },
}

/// The arguments of `caster model impulse`.
#[derive(Debug, Args)]
struct ImpulseArgs {
    #[command(flatten)]
    common: Common,
    /// Platform twist before impact, v_x,v_y,ω at C, body frame.
    #[arg(long, value_name = "VX,VY,WZ", value_parser = triple, allow_hyphen_values = true)]
    twist: [f64; 3],
    /// Unit wall normal, body frame, pointing from the wall into the robot.
    #[arg(long, value_name = "NX,NY", value_parser = pair, allow_hyphen_values = true)]
    normal: [f64; 2],
    /// Contact point on the platform, body frame, from C (m).
    #[arg(long, value_name = "X,Y", value_parser = pair, allow_hyphen_values = true)]
    contact: [f64; 2],
    /// Coefficient of restitution e in [0, 1].
    #[arg(long, default_value_t = 0.8, allow_hyphen_values = true)]
    restitution: f64,
    /// The model without wheel dynamics (platform only).
    #[arg(long)]
    no_wheels: bool,
    #[command(flatten)]
    spatial: crate::model_spatial::SpatialArgs,
}

/// The arguments of `caster model torque`.
#[derive(Debug, Args)]
struct TorqueArgs {
    /// Steering angles (φ1, φ2, φ3) in degrees.
    #[arg(long = "phi-deg", value_name = "A,B,C", value_parser = triple, allow_hyphen_values = true)]
    phi_deg: [f64; 3],
    /// Actuator rates θ̇1,θ̇2,φ̇3 (rad/s).
    #[arg(long, value_name = "R1,R2,R3", value_parser = triple, allow_hyphen_values = true)]
    rates: [f64; 3],
    /// Actuator accelerations θ̈1,θ̈2,φ̈3 (rad/s²).
    #[arg(long, value_name = "A1,A2,A3", value_parser = triple, allow_hyphen_values = true)]
    accelerations: [f64; 3],
    /// Robot parameters (TOML).
    #[arg(long, value_name = "FILE")]
    params: Option<std::path::PathBuf>,
    /// `paper` (Eq. 52), `paper-as-printed`, `lagrangian`, or `noc` (Eqs. 26–27).
    #[arg(long, default_value = "paper")]
    formulation: String,
    /// The model without wheel dynamics (platform only).
    #[arg(long)]
    no_wheels: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

fn refused(e: &ModelError) -> CliError {
    match e {
        ModelError::InvalidInput { .. } => CliError::usage(e.to_string()),
        _ => CliError::failed(e.to_string()),
    }
}

/// Run `caster model …`.
pub fn run(args: &ModelArgs, out: &mut dyn Write) -> Result<(), CliError> {
    match &args.query {
        Query::Inertia { common, no_wheels } => inertia(common, no_wheels, out),
        Query::Rates { common, twist } => rates(common, twist, out),
        Query::Impulse(q) => impulse(q, out),
        Query::Force {
            common,
            twist,
            twist_rate,
            no_wheels,
        } => force(common, twist, twist_rate, no_wheels, out),
        Query::Torque(q) => torque(q, out),
        Query::Singularity { common } => singularity(common, out),
    }
}

/// `caster model inertia`.
fn inertia(common: &Common, no_wheels: &bool, out: &mut dyn Write) -> Result<(), CliError> {
    let params = common.robot()?;
    let w = wheels(*no_wheels);
    let i = formulation::inertia(common.formulation, &params, &common.phi_rad(), w)
        .map_err(|e| refused(&e))?;
    let rows: Vec<[f64; 3]> = (0..3).map(|r| [i[(r, 0)], i[(r, 1)], i[(r, 2)]]).collect();
    let value = json!({
        "inertia": rows,
        "phi_deg": common.phi_deg,
        "formulation": common.formulation.name(),
        "wheel_dynamics": w,
        "units": "kg (rows/columns v_x, v_y) and kg·m, kg·m² (ω)",
    });
    let mut table = header(
        common,
        if *no_wheels {
            "[I_uu] without wheel dynamics"
        } else {
            "[I_uu]"
        },
    );
    for r in &rows {
        table += &format!("  {:>14.8} {:>14.8} {:>14.8}\n", r[0], r[1], r[2]);
    }
    emit(out, common.json, &value, &table)
}

/// `caster model rates`.
fn rates(common: &Common, twist: &[f64; 3], out: &mut dyn Write) -> Result<(), CliError> {
    let params = common.robot()?;
    let rates = formulation::chain_rates(
        common.formulation,
        &params,
        &common.phi_rad(),
        &Vector3::from(*twist),
    )
    .map_err(|e| refused(&e))?;
    let chains: Vec<_> = rates
        .iter()
        .map(|r| json!({"eta_dot": r[0], "theta_dot": r[1], "phi_dot": r[2]}))
        .collect();
    let value = json!({
        "chains": chains,
        "phi_deg": common.phi_deg,
        "twist": twist,
        "formulation": common.formulation.name(),
        "units": "rad/s",
    });
    let mut table = header(common, "Joint rates (rad/s)");
    table += &format!("  {:<6} {:>14} {:>14} {:>14}\n", "chain", "η̇", "θ̇", "φ̇");
    for (i, r) in rates.iter().enumerate() {
        table += &format!(
            "  {:<6} {:>14.8} {:>14.8} {:>14.8}\n",
            i + 1,
            r[0],
            r[1],
            r[2]
        );
    }
    emit(out, common.json, &value, &table)
}

/// `caster model impulse`.
fn impulse(q: &ImpulseArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let ImpulseArgs {
        common,
        twist,
        normal,
        contact,
        restitution,
        no_wheels,
        spatial,
    } = q;
    let params = common.robot()?;
    let wall = WallContact {
        contact_in_body: Vector2::from(*contact),
        normal_in_body: Vector2::from(*normal),
        restitution: *restitution,
    };
    if spatial.spatial {
        if *no_wheels || common.formulation != Formulation::Paper {
            return Err(CliError::usage(
                "--spatial is its own model: it takes neither --no-wheels nor --formulation",
            ));
        }
        return crate::model_spatial::impulse(common, spatial, &params, twist, &wall, out);
    }
    let r = formulation::impulse(
        common.formulation,
        &params,
        &common.phi_rad(),
        &Vector3::from(*twist),
        &wall,
        wheels(*no_wheels),
    )
    .map_err(|e| refused(&e))?;
    let value = json!({
        "impulse_n_s": r.impulse_n_s,
        "twist_after": r.twist_after,
        "effective_mass_kg": r.effective_mass_kg,
        "energy_lost_j": r.energy_lost_j,
        "normal_velocity_before_m_per_s": r.normal_velocity_before_m_per_s,
        "twist_before": r.twist_before,
        "restitution": restitution,
        "phi_deg": common.phi_deg,
        "formulation": common.formulation.name(),
        "wheel_dynamics": wheels(*no_wheels),
    });
    let [vx, vy, wz] = r.twist_after;
    let table = header(common, "Wall impact")
        + &format!(
            "  impulse          {:.8} N·s\n  effective mass   {:.8} kg\n  v_n before       {:.8} m/s\n  twist after      ({vx:.8}, {vy:.8}, {wz:.8})\n  energy lost      {:.8} J\n",
            r.impulse_n_s, r.effective_mass_kg, r.normal_velocity_before_m_per_s, r.energy_lost_j
        );
    emit(out, common.json, &value, &table)
}

/// `caster model force`.
fn force(
    common: &Common,
    twist: &[f64; 3],
    twist_rate: &[f64; 3],
    no_wheels: &bool,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let params = common.robot()?;
    let f = formulation::operational_force(
        common.formulation,
        &params,
        &common.phi_rad(),
        &Vector3::from(*twist),
        &Vector3::from(*twist_rate),
        wheels(*no_wheels),
    )
    .map_err(|e| refused(&e))?;
    let value = json!({
        "force": [f.x, f.y, f.z],
        "twist": twist,
        "twist_rate": twist_rate,
        "phi_deg": common.phi_deg,
        "formulation": common.formulation.name(),
        "wheel_dynamics": wheels(*no_wheels),
        "units": "N, N, N·m",
    });
    let table = header(common, "Operational force")
        + &format!(
            "  F_x {:.8} N\n  F_y {:.8} N\n  M_z {:.8} N·m\n",
            f.x, f.y, f.z
        );
    emit(out, common.json, &value, &table)
}

/// `caster model torque`.
fn torque(q: &TorqueArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let TorqueArgs {
        phi_deg,
        rates,
        accelerations,
        params,
        formulation: name,
        no_wheels,
        json,
    } = q;
    let robot = match params {
        None => caster_model::RobotParams::default(),
        Some(p) => caster_model::RobotParams::from_toml_file(p)
            .map_err(|e| CliError::usage(e.to_string()))?,
    };
    let phi = caster_model::deg_to_rad(phi_deg);
    let (r, a) = (Vector3::from(*rates), Vector3::from(*accelerations));
    let tau = if name == "noc" {
        if *no_wheels {
            return Err(CliError::usage(
                "--formulation noc models all seven bodies; --no-wheels is not available with it",
            ));
        }
        NocModel::new(&robot, &phi)
            .map_err(|e| refused(&e))?
            .torque(&r, &a)
    } else {
        let f: Formulation =
            name.parse()
                .map_err(|e: caster_model::formulation::UnknownFormulation| {
                    CliError::usage(format!("{e}, or noc"))
                })?;
        formulation::actuator_torque(f, &robot, &phi, &r, &a, wheels(*no_wheels))
            .map_err(|e| refused(&e))?
    };
    let value = json!({
        "torque": [tau.x, tau.y, tau.z],
        "actuators": ["theta1", "theta2", "phi3"],
        "phi_deg": phi_deg,
        "formulation": name,
        "units": "N·m",
    });
    let [p1, p2, p3] = *phi_deg;
    let table = format!(
        "Actuator torques at φ = ({p1}°, {p2}°, {p3}°), formulation {name}\n  τ_θ1 {:.8} N·m\n  τ_θ2 {:.8} N·m\n  τ_φ3 {:.8} N·m\n",
        tau.x, tau.y, tau.z
    );
    emit(out, *json, &value, &table)
}

/// `caster model singularity`.
fn singularity(common: &Common, out: &mut dyn Write) -> Result<(), CliError> {
    let params = common.robot()?;
    let phi = common.phi_rad();
    let ca = actuator_condition(&params, &phi);
    let cj = jp_condition(&params, &phi);
    let singular = actuator_singular_phi3(&params, phi[0], phi[1]);
    let (kind, roots): (&str, Vec<f64>) = match &singular {
        SingularPhi3::Never => ("never", vec![]),
        SingularPhi3::At(r) => ("at", r.iter().map(|x| x.to_degrees()).collect()),
        SingularPhi3::Always => ("always", vec![]),
    };
    let finite = |x: f64| {
        if x.is_finite() {
            json!(x)
        } else {
            json!("inf")
        }
    };
    let value = json!({
        "actuator_condition": finite(ca),
        "jp_condition": finite(cj),
        "limit": caster_model::error::SINGULAR_CONDITION_LIMIT,
        "singular": ca.is_nan() || ca > caster_model::error::SINGULAR_CONDITION_LIMIT,
        "singular_phi3": {"kind": kind, "phi3_deg": roots},
        "phi_deg": common.phi_deg,
    });
    let roots_text = match singular {
        SingularPhi3::Never => "none".to_owned(),
        SingularPhi3::Always => "every φ3 (θ1 and θ2 rows are parallel)".to_owned(),
        SingularPhi3::At(_) => roots
            .iter()
            .map(|d| format!("{d:.6}°"))
            .collect::<Vec<_>>()
            .join(", "),
    };
    let [a, b, c] = common.phi_deg;
    let table = format!(
        "Actuator set (θ1, θ2, φ3) at φ = ({a}°, {b}°, {c}°)\n  cond [G_u^a]      {ca:.6e}\n  cond J_p (Eq. 23) {cj:.6e}\n  singular φ3 for φ1 = {a}°, φ2 = {b}°: {roots_text}\n"
    );
    emit(out, common.json, &value, &table)
}
