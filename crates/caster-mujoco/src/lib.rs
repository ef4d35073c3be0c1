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

use serde::Serialize;

#[cfg(feature = "mujoco")]
mod robot;
#[cfg(feature = "mujoco")]
pub use robot::{MUJOCO_REST_SETTLE_S, MujocoRobot, head_on_bounce};
#[cfg(feature = "mujoco")]
mod subject;
#[cfg(feature = "mujoco")]
pub use subject::Mujoco;

/// The name of the MuJoCo subject ([`Mujoco`] when built with the cargo
/// feature `mujoco`); known whether or not it is built, so that its
/// snapshots and scene choices are recognised everywhere.
pub const MUJOCO_NAME: &str = "mujoco";

/// Why the MuJoCo subject is measured, not judged (known without the
/// engine, like its name).
pub const MUJOCO_MEASURED_BECAUSE: &str = "measured, not judged: MuJoCo's contacts are soft and it has no coefficient of restitution (the bounce is a spring-damper whose damping ratio is mapped from e); docs/engines.md gives its gaps and their causes";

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

pub use caster_subject::mujoco::{
    MAX_IMPEDANCE, MAX_NOSLIP_ITERATIONS, MIN_IMPEDANCE, MujocoSettings,
};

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

impl caster_subject::SettingsRecord for MujocoRecord {
    fn headline(&self) -> String {
        format!("mujoco: {} ({})", self.mujoco, self.loaded_from)
    }
    fn headline_keys(&self) -> &'static [&'static str] {
        &["mujoco", "loaded_from"]
    }
    fn root(&self) -> caster_sim::RootMode {
        self.root
    }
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
