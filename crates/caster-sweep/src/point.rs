//! One point of a sweep, and the generator random samples draw with.

use serde::Serialize;

/// One point of a sweep: every input of its evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Point {
    /// The point's number (0-based, over the whole sweep).
    pub index: u64,
    /// The subject an engine point runs on (a name of `KNOWN_SUBJECTS`).
    pub subject: &'static str,
    /// `(φ1, φ2, φ3)` (degrees).
    pub phi_deg: [f64; 3],
    /// Rapier's stabilization iterations.
    pub stabilization_iterations: usize,
    /// Wheel friction.
    pub wheel_friction: f64,
    /// Impact time step (s).
    pub dt_s: f64,
    /// Direction of travel, body frame (degrees).
    pub direction_deg: f64,
    /// Wall incidence (degrees).
    pub incidence_deg: f64,
    /// Approach speed (m/s).
    pub speed_m_per_s: f64,
    /// Coefficient of restitution.
    pub restitution: f64,
    /// The bumper's contact height above the ground (m).
    pub bumper_height_m: f64,
    /// The platform's centre-of-mass height above the ground (m).
    pub platform_com_height_m: f64,
}

/// `splitmix64`: a tiny, well-mixed generator, enough for sampling and
/// fully specified here so a sample never changes with a dependency.
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64(pub(crate) u64);

impl SplitMix64 {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub(crate) fn unit(&mut self) -> f64 {
        let x = (self.next() >> 11) as f64;
        x * (1.0 / 9_007_199_254_740_992.0)
    }
}
