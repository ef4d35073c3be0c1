//! MuJoCo's table of the scene format (`[mujoco]`): its contact and solver
//! settings, read by the `mujoco` subject only and part of the rest key.
//! They live with the boundary because a scene states them whether or not
//! the engine is built; the engine itself is `caster-mujoco`.

use serde::{Deserialize, Serialize};

use crate::settings::SettingsError;

/// MuJoCo's contact and solver settings for the subject: a scene's
/// `[mujoco]` table (keys left out keep these defaults; the Rapier subjects
/// ignore the table). Everything not named here is MuJoCo's default
/// (Newton solver, 100 iterations, tolerance 1e-8, the Euler integrator,
/// default `margin`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MujocoSettings {
    /// The wall contact's time constant `τ`, in time steps: its stiffness
    /// is `1/τ²` and its damping `2ζ/τ` per unit of effective mass. Two
    /// steps, the least MuJoCo accepts for a positive `solref` (its
    /// `refsafe` rule) and the stiffest contact it can integrate: a
    /// plastic contact then stops the bumper within two steps, as rigid
    /// as Rapier's, and a steady push after the impact (the casters turning)
    /// does not keep it creeping into the wall. (At 2 ms, eight steps of
    /// the shipped scenes, the creep of a pure damper under the 10 N that
    /// follows an oblique impact exceeded the end-of-compression threshold,
    /// and the impact never ended: measured on `nearsingular-plastic`.)
    pub wall_timeconst_steps: f64,
    /// The wall contact's time constant in seconds, whatever the step
    /// (`None`: `wall_timeconst_steps` steps). MuJoCo's own default is
    /// 0.02 s (`solref` `0.02 1`); it clamps a time constant below two steps
    /// to two (`refsafe`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_timeconst_s: Option<f64>,
    /// The wall contact's `solimp` (MuJoCo's default is
    /// `0.9 0.95 0.001 0.5 2`): impedance 0.9999 at any depth, the most
    /// MuJoCo allows (`mjMAXIMP`), so the contact follows its
    /// spring-damper to within 0.01 %. At 0.99 a hit that spins the robot
    /// came out with a residual bounce (`e_eff` 0.0074 on a plastic corner
    /// hit, +0.69 % of impulse) that grows as `1 − d` (0.079 at 0.9) and is
    /// 0.00007 at 0.9999 (`docs/engines.md`, "The bumper").
    pub wall_solimp: [f64; 5],
    /// The wheels' ground contact `solref` (MuJoCo's default, time
    /// constant 0.02 s and damping ratio 1).
    pub ground_solref: [f64; 2],
    /// The wheels' ground contact `solimp` (MuJoCo's default).
    pub ground_solimp: [f64; 5],
    /// The friction cone: `true` elliptic, `false` pyramidal (MuJoCo's
    /// default). Elliptic here: the wheels' friction coefficient is the
    /// scenes' 1000, which a pyramid's edges approximate poorly.
    pub elliptic_cone: bool,
    /// `impratio`, friction's impedance relative to the normal's
    /// (MuJoCo's default 1).
    pub impratio: f64,
    /// `noslip_iterations` (MuJoCo's default 0: soft friction lets a
    /// loaded wheel creep).
    pub noslip_iterations: u32,
}

impl Default for MujocoSettings {
    fn default() -> Self {
        Self {
            wall_timeconst_steps: 2.0,
            wall_timeconst_s: None,
            wall_solimp: [MAX_IMPEDANCE, MAX_IMPEDANCE, 0.001, 0.5, 2.0],
            ground_solref: [0.02, 1.0],
            ground_solimp: [0.9, 0.95, 0.001, 0.5, 2.0],
            elliptic_cone: true,
            impratio: 1.0,
            noslip_iterations: 0,
        }
    }
}

/// The least and the most impedance (`solimp`'s `d0` and `d_width`)
/// MuJoCo applies: it clamps any other value to these (`mjMINIMP`,
/// `mjMAXIMP`), so a scene asking for more is refused rather than run
/// with what it did not ask for.
pub const MIN_IMPEDANCE: f64 = 0.0001;
/// See [`MIN_IMPEDANCE`].
pub const MAX_IMPEDANCE: f64 = 0.9999;

/// The most `noslip_iterations` accepted (MuJoCo's own solver has 100
/// iterations by default; a noslip pass longer than that is a mistake).
pub const MAX_NOSLIP_ITERATIONS: u32 = 1000;

impl MujocoSettings {
    /// MuJoCo's own defaults (`mj_defaultOption`, `mj_defaultSolRefImp`):
    /// the wall and ground contacts at `solref` `0.02 1` (the wall's damping
    /// ratio is still the scene's e, mapped) and `solimp`
    /// `0.9 0.95 0.001 0.5 2`, the pyramidal cone, `impratio` 1, no noslip
    /// iterations. What the `mujoco` subject's `defaults` profile runs; the
    /// `caster-mujoco` tests hold it to the library's own functions.
    #[must_use]
    pub fn mujoco_defaults() -> Self {
        let solimp = [0.9, 0.95, 0.001, 0.5, 2.0];
        Self {
            wall_timeconst_steps: 2.0,
            wall_timeconst_s: Some(0.02),
            wall_solimp: solimp,
            ground_solref: [0.02, 1.0],
            ground_solimp: solimp,
            elliptic_cone: false,
            impratio: 1.0,
            noslip_iterations: 0,
        }
    }

    /// The defaults (for `skip_serializing_if`: records of scenes without a
    /// `[mujoco]` table stay as they were before it existed).
    #[must_use]
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Check every field against what MuJoCo accepts.
    ///
    /// # Errors
    /// The first field out of range, named as the scene's `[mujoco]` key.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let err = |field, value: String, expected| {
            Err(SettingsError {
                field,
                value,
                expected,
            })
        };
        if !(self.wall_timeconst_steps.is_finite() && self.wall_timeconst_steps >= 2.0) {
            return err(
                "wall_timeconst_steps",
                self.wall_timeconst_steps.to_string(),
                "a number >= 2 (MuJoCo's refsafe rule clamps a time constant below two steps)",
            );
        }
        if let Some(t) = self.wall_timeconst_s
            && !(t.is_finite() && t > 0.0)
        {
            return err("wall_timeconst_s", t.to_string(), "a time constant > 0 (s)");
        }
        if let Some(why) = solimp_error(&self.wall_solimp) {
            return err("wall_solimp", format!("{:?}", self.wall_solimp), why);
        }
        let [timeconst, ratio] = self.ground_solref;
        if !(timeconst.is_finite() && timeconst > 0.0 && ratio.is_finite() && ratio > 0.0) {
            return err(
                "ground_solref",
                format!("{:?}", self.ground_solref),
                "[time constant > 0 (s), damping ratio > 0]",
            );
        }
        if let Some(why) = solimp_error(&self.ground_solimp) {
            return err("ground_solimp", format!("{:?}", self.ground_solimp), why);
        }
        if !(self.impratio.is_finite() && self.impratio > 0.0) {
            return err("impratio", self.impratio.to_string(), "a number > 0");
        }
        if self.noslip_iterations > MAX_NOSLIP_ITERATIONS {
            return err(
                "noslip_iterations",
                self.noslip_iterations.to_string(),
                "an integer in 0..=1000",
            );
        }
        Ok(())
    }

    /// The wall time constant at time step `dt_s` (s): `wall_timeconst_s`
    /// if set, else `wall_timeconst_steps` steps, and never below MuJoCo's
    /// two steps (its `refsafe` rule would clamp it there).
    #[must_use]
    pub fn wall_timeconst_at(&self, dt_s: f64) -> f64 {
        self.wall_timeconst_s
            .map_or(self.wall_timeconst_steps * dt_s, |t| t.max(2.0 * dt_s))
    }
}

/// What is wrong with a `solimp` `[d0, d_width, width, midpoint, power]`,
/// by MuJoCo's ranges: impedances in `[MIN_IMPEDANCE, MAX_IMPEDANCE]`,
/// width > 0, midpoint in (0, 1), power >= 1.
fn solimp_error(solimp: &[f64; 5]) -> Option<&'static str> {
    let [d0, dw, width, mid, power] = *solimp;
    let unit = |x: f64| x.is_finite() && x > 0.0 && x < 1.0;
    let impedance = |x: f64| (MIN_IMPEDANCE..=MAX_IMPEDANCE).contains(&x);
    let ok = impedance(d0)
        && impedance(dw)
        && width.is_finite()
        && width > 0.0
        && unit(mid)
        && power.is_finite()
        && power >= 1.0;
    (!ok).then_some(
        "[d0, d_width, width, midpoint, power] with d0 and d_width in [0.0001, 0.9999] (MuJoCo's impedance range), midpoint in (0, 1), width > 0 (m), power >= 1",
    )
}
