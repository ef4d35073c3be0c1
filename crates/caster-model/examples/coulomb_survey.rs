//! Coulomb impacts from rolling over pseudo-random configurations, each
//! checked by its own residuals: how many are one mode, how many the model
//! refuses and why, and the largest residual of each law. The figures in
//! `docs/spatial.md` ("A reference that proves itself") come from
//!
//! ```sh
//! cargo run --release -p caster-model --example coulomb_survey -- 3000
//! ```
//!
//! It also prints a digest of every solved impact, to show that a change
//! meant to be exact (a faster onset scan) leaves every impact unchanged.
//!
//! The configurations are the property test's (`tests/coulomb_onset.rs`):
//! steering, travel direction, yaw rate ±1 rad/s, the wall's incidence
//! ±1.2 rad, the contact ±10 cm off the bumper's centre line, the bumper
//! 2–12 cm high, μ in [0.05, 2], e in [0, 1]; drawn from a fixed 64-bit
//! LCG, so a run is reproducible bit for bit.

use std::collections::BTreeMap;
use std::time::Instant;

use caster_model::ModelError;
use caster_model::spatial::{RESIDUAL_TOLERANCE, SpatialError};

#[path = "../support/random_hits.rs"]
mod random_hits;
use random_hits::{Stream, draw, solve};

/// FNV-1a over bytes: a digest of the solved impacts' debug text (which
/// prints every float shortest round-trip, so equal text is equal bits),
/// to compare two builds of the model.
struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

fn main() {
    let count: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let mut rng = Stream(2026);
    let mut outcomes: BTreeMap<String, usize> = BTreeMap::new();
    let mut worst: BTreeMap<&'static str, f64> = BTreeMap::new();
    let mut multi_phase = 0;
    let mut slowest = (0.0f64, String::new());
    let mut times: Vec<f64> = Vec::with_capacity(count);
    let mut digest = Fnv1a::default();
    for _ in 0..count {
        let hit = draw(&mut rng);
        let start = Instant::now();
        let result = solve(&hit, None);
        let seconds = start.elapsed().as_secs_f64();
        times.push(seconds);
        let key = match &result {
            Ok(s) => {
                digest.write(format!("{s:?}").as_bytes());
                multi_phase += usize::from(s.modes.len() != 1);
                for (law, value) in s.residuals.by_law() {
                    let w = worst.entry(law.name()).or_insert(0.0);
                    *w = w.max(value);
                }
                if seconds > slowest.0 {
                    slowest = (seconds, format!("{}, {hit:?}", s.modes.join(" → ")));
                }
                "solved".to_owned()
            }
            Err(SpatialError::Model(ModelError::NotApproaching { .. })) => {
                "not approaching".to_owned()
            }
            Err(other) => format!("refused: {other}"),
        };
        *outcomes.entry(key).or_insert(0) += 1;
    }
    println!("{count} random Coulomb impacts from rolling");
    for (what, n) in &outcomes {
        println!("  {n:>6}  {what}");
    }
    println!("  {multi_phase:>6}  solved with more than one mode");
    println!(
        "digest of every solved impact (equal digests: equal impacts, bit for bit): {:016x}",
        digest.0
    );
    println!("largest residual of each law (tolerance {RESIDUAL_TOLERANCE:e}):");
    for (law, value) in &worst {
        println!("  {law:<20} {value:.2e}");
    }
    times.sort_by(f64::total_cmp);
    let quantile = |q: f64| times[((times.len() - 1) as f64 * q) as usize] * 1e3;
    println!(
        "solve time (wall clock, this machine's load included): median {:.3} ms, 99th percentile {:.3} ms",
        quantile(0.5),
        quantile(0.99)
    );
    println!("slowest solve: {:.3} ms ({})", slowest.0 * 1e3, slowest.1);
}
