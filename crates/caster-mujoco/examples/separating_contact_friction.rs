//! The smallest reproduction of MuJoCo holding a contact that separates
//! (`docs/upstream/mujoco-separating-contact-friction.md`): a weightless
//! ball touching the floor moves along it at `v_t` and away from it at
//! `v_n ≥ 0`.
//!
//! Under Coulomb's law with Signorini's condition the floor gives nothing:
//! nothing presses the ball on it, so there is no normal force and no
//! friction, and the ball keeps its velocity exactly. MuJoCo's contact is
//! the convex relaxation of that law: it leaves a contact free only when the
//! contact's velocity lies in the dual of the friction cone, `v_n ≥ μ |v_t|`
//! (the "top zone" of its elliptic cone, `N ≥ μ T` in
//! `engine_core_constraint.c`). A ball that separates more slowly than
//! `μ |v_t|`, or slides along the floor without separating, is braked and
//! pushed off it.
//!
//! `cargo run -p caster-mujoco --features mujoco --example separating_contact_friction`

use mujoco_rs::prelude::*;

/// The ball's speed along the floor (m/s).
pub const SLIDE_M_PER_S: f64 = 1.0;
/// The ball's radius (m) and mass (kg).
const RADIUS_M: f64 = 0.05;
const MASS_KG: f64 = 1.0;
/// How far the ball starts inside the floor (m): enough for MuJoCo to make
/// the contact, too little for its spring (`k r`, of order 3e-6 m/s² here)
/// to count beside the damping term of the reference (`b v`, 100 s⁻¹ × v).
const PENETRATION_M: f64 = 1e-9;
/// Time step (s) and how many steps are run (the ball leaves the floor in
/// the first one or two).
pub const DT_S: f64 = 0.001;
const STEPS: usize = 20;

/// Which of MuJoCo's friction cones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cone {
    /// `cone="elliptic"`.
    Elliptic,
    /// `cone="pyramidal"` (MuJoCo's default).
    Pyramidal,
}

impl Cone {
    fn xml(self) -> &'static str {
        match self {
            Self::Elliptic => "elliptic",
            Self::Pyramidal => "pyramidal",
        }
    }
}

/// The scene: a floor and a free ball, no gravity.
fn xml(mu: f64, cone: Cone) -> String {
    format!(
        r#"<mujoco>
  <option timestep="{DT_S}" gravity="0 0 0" cone="{}"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" friction="{mu} 0 0"/>
    <body name="ball" pos="0 0 {}">
      <freejoint/>
      <geom type="sphere" size="{RADIUS_M}" mass="{MASS_KG}" friction="{mu} 0 0"/>
    </body>
  </worldbody>
</mujoco>"#,
        cone.xml(),
        RADIUS_M - PENETRATION_M
    )
}

/// What one run shows.
#[derive(Debug, Clone, Copy)]
pub struct Outcome {
    /// Steps in which MuJoCo applied a contact force (`mj_contactForce` ≠ 0).
    pub steps_with_force: usize,
    /// The floor's impulse on the ball along the floor, `m Δv_t` (N·s);
    /// Coulomb's law gives 0.
    pub tangential_impulse_n_s: f64,
    /// The floor's impulse on the ball away from it, `m Δv_n` (N·s);
    /// Coulomb's law gives 0.
    pub normal_impulse_n_s: f64,
}

/// Start the ball at `(v_t, 0, v_n)` on the floor and run it.
///
/// # Errors
/// MuJoCo refusing the model (its message).
pub fn run(mu: f64, separation_m_per_s: f64, cone: Cone) -> Result<Outcome, String> {
    let model = MjModel::from_xml_string(&xml(mu, cone)).map_err(|e| e.to_string())?;
    let mut data = MjData::new(Box::new(model));
    data.qvel_mut()[0] = SLIDE_M_PER_S;
    data.qvel_mut()[2] = separation_m_per_s;
    let mut steps_with_force = 0;
    for _ in 0..STEPS {
        data.step();
        let ncon = usize::try_from(data.ncon()).unwrap_or(0);
        if (0..ncon).any(|k| data.contact_force(k).iter().any(|f| *f != 0.0)) {
            steps_with_force += 1;
        }
    }
    Ok(Outcome {
        steps_with_force,
        tangential_impulse_n_s: MASS_KG * (data.qvel()[0] - SLIDE_M_PER_S),
        normal_impulse_n_s: MASS_KG * (data.qvel()[2] - separation_m_per_s),
    })
}

/// The separation speeds tried, as multiples of `μ v_t` (the dual cone's
/// edge); with μ = 0, as multiples of `v_t`.
pub const SEPARATION_OVER_EDGE: [f64; 6] = [0.0, 0.5, 0.99, 1.01, 1.5, 3.0];

#[cfg_attr(
    test,
    expect(
        dead_code,
        reason = "a test that includes this file has its own entry points"
    )
)]
fn main() -> Result<(), String> {
    println!(
        "| cone | μ | v_n (m/s) | v_n / (μ v_t) | steps with force | floor impulse along (N·s) | floor impulse away (N·s) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for cone in [Cone::Elliptic, Cone::Pyramidal] {
        for mu in [0.0, 0.5, 1.0, 2.0] {
            for ratio in SEPARATION_OVER_EDGE {
                let edge = if mu > 0.0 {
                    mu * SLIDE_M_PER_S
                } else {
                    SLIDE_M_PER_S
                };
                let v_n = ratio * edge;
                let o = run(mu, v_n, cone)?;
                let shown = if mu > 0.0 {
                    format!("{ratio}")
                } else {
                    "—".into()
                };
                println!(
                    "| {} | {mu} | {v_n:.3} | {shown} | {} | {:+.5} | {:+.5} |",
                    cone.xml(),
                    o.steps_with_force,
                    o.tangential_impulse_n_s,
                    o.normal_impulse_n_s
                );
            }
        }
    }
    Ok(())
}
