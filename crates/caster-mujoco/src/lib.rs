//! # caster-mujoco
//!
//! The three-caster robot in MuJoCo, as a robotics researcher would run it:
//! the MJCF that `caster export mjcf` writes (`caster-export`), compiled by
//! MuJoCo 3.17.0 through the `mujoco-rs` crate. This is the `mujoco`
//! subject of the harness (`docs/engines.md`).
//!
//! The engine itself sits behind the cargo feature `mujoco`, because it
//! links the MuJoCo C library, which `scripts/install-mujoco.sh` installs
//! (from the PyPI wheel; `MUJOCO_DYNAMIC_LINK_DIR` to link,
//! `LD_LIBRARY_PATH` to run). Without the feature this crate holds what
//! needs no library: the subject's contact settings ([`MujocoSettings`]),
//! the mapping from a coefficient of restitution to MuJoCo's contact
//! parameters ([`wall_solref`]) and the settings record ([`MujocoRecord`]).
//!
//! MuJoCo has no coefficient of restitution. Its contacts are soft
//! constraints whose reference acceleration is a spring-damper,
//! `a_ref = −B·v − K·r` (the negative, "direct" form of `solref` sets `K`
//! and `B`; an impedance `d` near 1 from `solimp` makes the contact follow
//! it). A contact that only pushes releases the body when its force comes
//! back to zero, so its restitution is not the textbook
//! `exp(−ζπ/√(1−ζ²))` but [`restitution_for_damping_ratio`]'s; a bounce
//! with `e` asks for the damping ratio that inverts it
//! ([`damping_ratio_for_restitution`]). The `e` MuJoCo actually gives is
//! measured, not assumed (`docs/engines.md`).
#![warn(missing_docs)]

use caster_sim::SettingsError;
use serde::{Deserialize, Serialize};

#[cfg(feature = "mujoco")]
mod robot;
#[cfg(feature = "mujoco")]
pub use robot::{MUJOCO_REST_SETTLE_S, MujocoRobot, head_on_bounce};

/// The MuJoCo version the subject links (the `mj-` part of `mujoco-rs`'s
/// version, `=7.0.0+mj-3.17.0` in Cargo.toml; mujoco-rs refuses any other
/// library at model load).
pub const MUJOCO_VERSION: &str = "3.17.0";

/// How the wall contact behaves in one scene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallContact {
    /// A pure damper (`K = 0`): nothing is stored, so nothing bounces back.
    /// Used when the scene is plastic or the harness applies the bounce.
    Plastic,
    /// A spring-damper with the damping ratio `ζ(e)` for this `e`.
    Bounce {
        /// The coefficient of restitution asked for.
        restitution: f64,
    },
}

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

    /// The wall time constant at time step `dt_s` (s).
    #[must_use]
    pub fn wall_timeconst_at(&self, dt_s: f64) -> f64 {
        self.wall_timeconst_steps * dt_s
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

/// The restitution of a linear spring-damper contact of damping ratio `ζ`
/// that only pushes: it releases the body when its force `B·v + K·x` comes
/// back to zero, before the penetration does, as MuJoCo's unilateral
/// contact does (the "no-tension" Kelvin–Voigt contact; Schwager and
/// Pöschel, Phys. Rev. E 2007). In closed form, with `s = √|1 − ζ²|`:
/// `e = exp(−ζθ/s)` with `θ = π − atan2(2ζs, 1 − 2ζ²)` below critical
/// damping and `θ = atanh(2ζs/(2ζ² − 1))` above it; `e = e⁻²` at `ζ = 1`.
/// It is larger than the classical `exp(−ζπ/√(1−ζ²))`, which lets the
/// contact pull the body back at the end (0.808 against 0.800 at the `ζ`
/// that gives the classical 0.8).
#[must_use]
pub fn restitution_for_damping_ratio(zeta: f64) -> f64 {
    let zeta = zeta.max(0.0);
    let s = (1.0 - zeta * zeta).abs().sqrt();
    if s < 1e-9 {
        return (-2.0_f64).exp();
    }
    let theta = if zeta < 1.0 {
        std::f64::consts::PI - (2.0 * zeta * s).atan2(1.0 - 2.0 * zeta * zeta)
    } else {
        (2.0 * zeta * s / (2.0 * zeta * zeta - 1.0)).atanh()
    };
    (-zeta * theta / s).exp()
}

/// The damping ratio whose push-only spring-damper contact bounces with
/// `e` ([`restitution_for_damping_ratio`], inverted by bisection: it
/// falls monotonically from 1 at `ζ = 0`). `e` is clamped to `[0, 1]`;
/// `e = 0` has no finite `ζ` (the subject uses a pure damper for it) and
/// gives [`MAX_DAMPING_RATIO`].
#[must_use]
pub fn damping_ratio_for_restitution(e: f64) -> f64 {
    let e = e.clamp(0.0, 1.0);
    if e >= 1.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, MAX_DAMPING_RATIO);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if restitution_for_damping_ratio(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The largest damping ratio the mapping returns (its restitution is 2e-7).
pub const MAX_DAMPING_RATIO: f64 = 1000.0;

/// The wall contact's `solref` in MuJoCo's direct form `(−K, −B)`, for a
/// contact of time constant `timeconst_s`: `K = 1/τ²` and `B = 2ζ(e)/τ`
/// for a bounce, `K = 0` and `B = 2/τ` for a plastic contact.
#[must_use]
pub fn wall_solref(contact: WallContact, timeconst_s: f64) -> [f64; 2] {
    let omega = 1.0 / timeconst_s;
    match contact {
        WallContact::Plastic => [-0.0, -2.0 * omega],
        WallContact::Bounce { restitution } => {
            let zeta = damping_ratio_for_restitution(restitution);
            [-omega * omega, -2.0 * zeta * omega]
        }
    }
}

/// What the MuJoCo subject runs with, for reports (`produced_by`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MujocoRecord {
    /// The MuJoCo library version, as the linked library reports it.
    pub mujoco: String,
    /// How the model was made.
    pub loaded_from: &'static str,
    /// Time step (s).
    pub dt_s: f64,
    /// The root: free or held level (slides along x, y, z and a hinge
    /// about z).
    pub root: caster_sim::RootMode,
    /// The wheels' collision shape.
    pub wheel_shape: caster_sim::WheelShape,
    /// Gravity (m/s²), world frame.
    pub gravity_m_per_s2: [f64; 3],
    /// `integrator` (MuJoCo's enum name).
    pub integrator: String,
    /// `cone` (MuJoCo's enum name).
    pub cone: String,
    /// `solver` (MuJoCo's enum name).
    pub solver: String,
    /// `iterations`.
    pub iterations: i32,
    /// `tolerance`.
    pub tolerance: f64,
    /// `noslip_iterations`.
    pub noslip_iterations: i32,
    /// `impratio`.
    pub impratio: f64,
    /// The wall contact in force.
    pub wall_contact: WallContact,
    /// The wall contact's `solref` in force (direct form `−K, −B`).
    pub wall_solref: [f64; 2],
    /// The wall contact's `solimp`.
    pub wall_solimp: [f64; 5],
    /// The wheels' ground contact `solref`.
    pub ground_solref: [f64; 2],
    /// The wheels' ground contact `solimp`.
    pub ground_solimp: [f64; 5],
    /// Wheel–ground friction coefficient (MuJoCo takes the larger of the
    /// two geoms').
    pub wheel_friction: f64,
    /// Joint damping (N·m·s/rad) on the steering and wheel joints.
    pub joint_damping: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mapping then inverting: 200 bisection steps on [0, 1000] leave the
    /// damping ratio exact to rounding; a wrong branch is off by order one.
    const ROUND_TRIP_TOL: f64 = 1e-12;
    /// The push-only contact integrated with steps of 1e-8 s (a contact of
    /// 2 ms lasts ~3e5 steps): explicit integration error about 1e-5; the
    /// textbook mapping is off by 8e-3 at e = 0.8.
    const INTEGRATED_E_TOL: f64 = 2e-4;

    /// The mapping and its inverse agree over (0, 1), and the ends are an
    /// undamped spring and (at e = e⁻²) critical damping.
    #[test]
    fn damping_ratio_and_restitution_are_inverse() {
        for k in 1..100 {
            let e = f64::from(k) / 100.0;
            let zeta = damping_ratio_for_restitution(e);
            let back = restitution_for_damping_ratio(zeta);
            assert!(
                (back - e).abs() < ROUND_TRIP_TOL,
                "e = {e}: ζ {zeta}, back {back}"
            );
        }
        assert_eq!(damping_ratio_for_restitution(1.0), 0.0);
        let critical = damping_ratio_for_restitution((-2.0_f64).exp());
        assert!((critical - 1.0).abs() < 1e-6, "{critical}");
    }

    /// Integrated finely, the push-only contact with the mapped solref
    /// (`ẍ = −Bẋ − Kx` while that pushes, released when it would pull)
    /// leaves at `e·v`: an independent check of the closed form, on both
    /// sides of critical damping.
    #[test]
    fn the_mapped_solref_bounces_with_e_in_the_push_only_dynamics() {
        for e in [0.05, 0.3, 0.5, 0.8, 0.95] {
            let [mk, mb] = wall_solref(WallContact::Bounce { restitution: e }, 0.002);
            let (k, b) = (-mk, -mb);
            let (mut x, mut v, dt) = (0.0_f64, -1.0_f64, 1e-8);
            // Penetration x < 0; the contact pushes while −Bv − Kx > 0.
            loop {
                let a = -b * v - k * x;
                if a <= 0.0 && v > 0.0 {
                    break;
                }
                v += a * dt;
                x += v * dt;
            }
            assert!((v - e).abs() < INTEGRATED_E_TOL, "e = {e}: left at {v}");
        }
    }

    /// The plastic contact stores nothing: no stiffness, only damping.
    #[test]
    fn the_plastic_contact_is_a_pure_damper() {
        let [k, b] = wall_solref(WallContact::Plastic, 0.002);
        assert_eq!(k, 0.0);
        assert!(b < 0.0);
    }

    #[test]
    fn the_time_constant_is_two_steps() {
        let s = MujocoSettings::default();
        assert_eq!(s.wall_timeconst_at(0.00025), 0.0005);
        assert_eq!(s.wall_timeconst_at(0.002), 0.004);
    }
}
