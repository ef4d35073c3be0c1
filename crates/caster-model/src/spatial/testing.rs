//! Pseudo-random rate problems for the spatial model's unit tests.

use nalgebra::{DVector, Vector2};

use super::rates::{Problem, WALL};
use super::{Root, SpatialGeometry, SpatialModel, SpatialWallContact};
use crate::params::RobotParams;

/// A deterministic stream in `[0, 1)` (a 64-bit LCG): the same
/// configurations on every run.
pub(super) struct Stream(pub(super) u64);

impl Stream {
    pub(super) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// At rest in contact space, approaching the wall at 1 m/s.
pub(super) fn approaching(problem: &Problem) -> DVector<f64> {
    let mut c = DVector::zeros(problem.rows);
    c[WALL] = -1.0;
    c
}

/// A pseudo-random hit at rest for the onset tests: steering, the
/// wall's direction, the contact `offset_m` along the bumper and up to
/// ±2 cm off its height, μ from `mu_min` to `mu_min + 1`. The robot is
/// at rest in contact space, so the zero-velocity tolerance (1e-12)
/// decides nothing.
pub(super) fn random_problem(
    rng: &mut Stream,
    offset_m: f64,
    mu_min: f64,
) -> (Problem, [f64; 3], f64) {
    let params = RobotParams::default();
    let phi = [0, 1, 2].map(|_| rng.next() * std::f64::consts::TAU);
    let Ok(model) = SpatialModel::new(&params, &SpatialGeometry::of(&params), &phi) else {
        unreachable!("valid parameters")
    };
    let (s, c) = (rng.next() * std::f64::consts::TAU).sin_cos();
    let contact = SpatialWallContact {
        point_in_body: nalgebra::Vector3::new(
            0.3 * c - offset_m * s,
            0.3 * s + offset_m * c,
            0.04 * rng.next() - 0.02,
        ),
        normal_in_body: Vector2::new(-c, -s),
        restitution: 0.8,
    };
    let mu = mu_min + rng.next();
    let problem = Problem::new(&model, &model.wall_row(&contact), Root::Free, mu, 1e-12);
    (problem, phi, mu)
}
