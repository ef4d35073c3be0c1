//! Cost of the analytic model's hot quantities (release): the operational
//! inertia and one wall impulse, for the paper's closed form and for the
//! independent Lagrangian model, plus the orthogonal complement, and the
//! spatial impact (model, rolling held, Coulomb).
//!
//! `cargo bench -p caster-model --bench model`

use std::hint::black_box;

use caster_model::lagrangian::LagrangianModel;
use caster_model::noc::NocModel;
use caster_model::operational::operational_inertia;
use caster_model::{ChainPower, RobotParams, WallContact, WheelDynamics, impulse, operational};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector3};

fn bench(c: &mut Criterion) {
    let params = RobotParams::default();
    let phi = caster_model::deg_to_rad(&[60.0, 135.0, 315.0]);
    let u = Vector3::new(0.0, -1.0, 0.0);
    let contact = WallContact {
        contact_in_body: Vector2::new(0.0, -0.15),
        normal_in_body: Vector2::new(0.0, 1.0),
        restitution: 0.8,
    };
    let mut g = c.benchmark_group("paper");
    g.bench_function("operational_inertia", |b| {
        b.iter(|| {
            operational_inertia(black_box(&params), black_box(&phi), WheelDynamics::Included)
        });
    });
    g.bench_function("impulse", |b| {
        b.iter(|| {
            impulse::impulse(
                black_box(&params),
                black_box(&phi),
                black_box(&u),
                black_box(&contact),
                WheelDynamics::Included,
            )
        });
    });
    g.bench_function("operational_force", |b| {
        let ud = Vector3::new(0.1, 0.2, 0.3);
        b.iter(|| {
            operational::operational_force(
                black_box(&params),
                black_box(&phi),
                black_box(&u),
                black_box(&ud),
                WheelDynamics::Included,
                ChainPower::Corrected,
            )
        });
    });
    g.finish();
    let mut g = c.benchmark_group("independent");
    let model = LagrangianModel::new(&params, WheelDynamics::Included);
    let q = LagrangianModel::coordinates(&phi, [0.0; 3]);
    g.bench_function("lagrangian_operational_inertia", |b| {
        b.iter(|| model.operational_inertia(black_box(&q)))
    });
    g.bench_function("lagrangian_impulse", |b| {
        b.iter(|| model.impulse(black_box(&q), black_box(&u), black_box(&contact)))
    });
    g.bench_function("noc_model", |b| {
        b.iter(|| NocModel::new(black_box(&params), black_box(&phi)))
    });
    g.finish();
    spatial(c, &params, &phi, &u, &contact);
}

/// The spatial impact: building the 12×12 model, rolling held (2³ modes,
/// closed form) and Coulomb (Darboux–Keller integration) at μ = 0.3 and 1.
fn spatial(
    c: &mut Criterion,
    params: &RobotParams,
    phi: &[f64; 3],
    u: &Vector3<f64>,
    contact: &WallContact,
) {
    use caster_model::spatial::{
        self, FrictionLaw, Root, SpatialGeometry, SpatialModel, SpatialWallContact,
    };
    let mut g = c.benchmark_group("spatial");
    let geometry = SpatialGeometry::of(params);
    g.bench_function("model", |b| {
        b.iter(|| SpatialModel::new(black_box(params), black_box(&geometry), black_box(phi)))
    });
    let model = SpatialModel::new(params, &geometry, phi).expect("valid parameters");
    let nu = model.rolling_velocity(u).expect("a chain can roll");
    let wall = SpatialWallContact::at_bumper_height(params, contact);
    for (name, law) in [
        ("rolling_held", FrictionLaw::RollingHeld),
        ("coulomb_mu_0.3", FrictionLaw::Coulomb { mu: 0.3 }),
        ("coulomb_mu_1", FrictionLaw::Coulomb { mu: 1.0 }),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                spatial::impact(
                    black_box(&model),
                    black_box(&nu),
                    black_box(&wall),
                    Root::Free,
                    law,
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
