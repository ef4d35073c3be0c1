//! Random wall hits from rolling, shared by the Coulomb survey
//! (`examples/coulomb_survey.rs`) and the benchmark over random impacts
//! (`benches/model.rs`): steering, travel direction, yaw rate ±1 rad/s, the
//! wall's incidence ±1.2 rad, the contact ±10 cm off the bumper's centre
//! line, the bumper 2–12 cm high, μ in [0.05, 2], e in [0, 1]; drawn from a
//! fixed 64-bit LCG, so a run is reproducible bit for bit.

use caster_model::spatial::{
    self, FrictionLaw, Root, SpatialError, SpatialGeometry, SpatialModel, SpatialWallContact,
};
use caster_model::{RobotParams, WallContact};
use nalgebra::{Vector2, Vector3};

/// The wall contact's distance from `C` along the normal (m).
const BUMPER_REACH_M: f64 = 0.3;

/// A deterministic stream in `[0, 1)`.
pub struct Stream(pub u64);

impl Stream {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// One random hit from rolling.
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    pub phi: [f64; 3],
    pub travel: f64,
    pub yaw_rate: f64,
    pub incidence: f64,
    pub offset: f64,
    pub bumper: f64,
    pub mu: f64,
    pub e: f64,
}

/// A hit drawn from `rng`.
pub fn draw(rng: &mut Stream) -> Hit {
    let tau = std::f64::consts::TAU;
    Hit {
        phi: [0, 1, 2].map(|_| rng.between(0.0, tau)),
        travel: rng.between(0.0, tau),
        yaw_rate: rng.between(-1.0, 1.0),
        incidence: rng.between(-1.2, 1.2),
        offset: rng.between(-0.1, 0.1),
        bumper: rng.between(0.02, 0.12),
        mu: rng.between(0.05, 2.0),
        e: rng.next(),
    }
}

/// The impact of `hit` under `law` (Coulomb's at the hit's μ if `None`).
pub fn solve(hit: &Hit, law: Option<FrictionLaw>) -> Result<spatial::SpatialImpact, SpatialError> {
    let Hit {
        phi,
        travel,
        yaw_rate,
        incidence,
        offset,
        bumper,
        mu,
        e,
    } = *hit;
    let params = RobotParams {
        bumper_height_m: Some(bumper),
        ..RobotParams::default()
    };
    let model = SpatialModel::new(&params, &SpatialGeometry::of(&params), &phi)?;
    let (s, c) = travel.sin_cos();
    let nu = model.rolling_velocity(&Vector3::new(c, s, yaw_rate))?;
    let (si, ci) = (travel + incidence).sin_cos();
    let normal = Vector2::new(-ci, -si);
    let tangent = Vector2::new(-normal.y, normal.x);
    let contact = SpatialWallContact::at_bumper_height(
        &params,
        &WallContact {
            contact_in_body: -normal * BUMPER_REACH_M + tangent * offset,
            normal_in_body: normal,
            restitution: e,
        },
    );
    spatial::impact(
        &model,
        &nu,
        &contact,
        Root::Free,
        law.unwrap_or(FrictionLaw::Coulomb { mu }),
    )
}
