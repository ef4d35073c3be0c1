//! Cost of the analytic model's hot quantities (release): the operational
//! inertia and one wall impulse, for the paper's closed form and for the
//! independent Lagrangian model, plus the orthogonal complement, and the
//! spatial impact (model, rolling held, Coulomb), and both laws over the
//! Coulomb survey's random impacts from rolling, with the median and worst
//! impact printed.
//!
//! `cargo bench -p caster-model --bench model`

use std::hint::black_box;

use caster_model::lagrangian::LagrangianModel;
use caster_model::noc::NocModel;
use caster_model::operational::operational_inertia;
use caster_model::{ChainPower, RobotParams, WallContact, WheelDynamics, impulse, operational};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector3};

#[path = "../support/random_hits.rs"]
mod random_hits;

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
    onset(&mut g, params);
    g.finish();
}

/// Coulomb impacts whose wheels start to slip from rest, so that the onset
/// rays are solved ([`caster_model::spatial`]'s onset problem): the Fig. 11
/// hit of the slow-onset issue (travelling at 45° into a head-on wall, the
/// contact off the centre line; one wheel slips, two lift) and
/// the Fig. 9 head-on hit at a low bumper, which the old integration
/// crossed in some 300 000 mode switches. And one with a wheel sliding
/// before, whose rates turn and are integrated.
fn onset(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    params: &RobotParams,
) {
    use caster_model::spatial::{
        self, FrictionLaw, Root, SpatialGeometry, SpatialModel, SpatialWallContact,
    };
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let low_bumper = RobotParams {
        bumper_height_m: Some(0.06),
        ..*params
    };
    let cases = [
        (
            "coulomb_onset_fig11_mu_0.275",
            *params,
            [60.0, 135.0, 315.0],
            Vector3::new(s, s, 0.0),
            Vector2::new(0.133_137_084_989_847_6, 0.143_137_084_989_847_6),
            Vector2::new(-s, -s),
            0.275,
            0.0,
        ),
        (
            "coulomb_onset_fig09_mu_1.5",
            low_bumper,
            [45.0, 45.0, 45.0],
            Vector3::new(0.0, 1.0, 0.0),
            Vector2::new(0.0, 0.3),
            Vector2::new(0.0, -1.0),
            1.5,
            0.0,
        ),
        (
            "coulomb_sliding_fig08_mu_0.3",
            *params,
            [0.0, 0.0, 0.0],
            Vector3::new(0.0, 1.0, 0.0),
            Vector2::new(0.0, 0.3),
            Vector2::new(0.0, -1.0),
            0.3,
            0.5,
        ),
    ];
    for (name, p, phi_deg, u, point, normal, mu, extra_spin) in cases {
        let model = SpatialModel::new(
            &p,
            &SpatialGeometry::of(&p),
            &caster_model::deg_to_rad(&phi_deg),
        )
        .expect("valid parameters");
        let mut nu = model.rolling_velocity(&u).expect("a chain can roll");
        nu[spatial::spin(0)] += extra_spin;
        let wall = SpatialWallContact::at_bumper_height(
            &p,
            &WallContact {
                contact_in_body: point,
                normal_in_body: normal,
                restitution: 0.8,
            },
        );
        g.bench_function(name, |b| {
            b.iter(|| {
                spatial::impact(
                    black_box(&model),
                    black_box(&nu),
                    black_box(&wall),
                    Root::Free,
                    FrictionLaw::Coulomb { mu },
                )
            })
        });
    }
}

/// How many of the survey's random impacts the benchmark solves.
const RANDOM_IMPACTS: usize = 64;

/// Runs of each impact whose fastest is its time in the printed summary.
const SUMMARY_RUNS: usize = 5;

/// The survey's first random impacts from rolling (those not refused),
/// under rolling held and under Coulomb's law at each hit's μ: criterion
/// times all of them per iteration, and a summary prints each law's median
/// and worst impact (the fastest of a few runs each), in one run.
fn random_impacts(c: &mut Criterion) {
    use caster_model::spatial::FrictionLaw;
    use random_hits::{Stream, draw, solve};
    let mut rng = Stream(2026);
    let hits: Vec<_> = std::iter::repeat_with(|| draw(&mut rng))
        .filter(|hit| solve(hit, None).is_ok())
        .take(RANDOM_IMPACTS)
        .collect();
    let laws = [
        ("rolling_held", Some(FrictionLaw::RollingHeld)),
        ("coulomb", None),
    ];
    for (name, law) in laws {
        let mut each: Vec<f64> = hits
            .iter()
            .map(|hit| {
                (0..SUMMARY_RUNS)
                    .map(|_| {
                        let start = std::time::Instant::now();
                        let _ = black_box(solve(black_box(hit), law));
                        start.elapsed().as_secs_f64()
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        each.sort_by(f64::total_cmp);
        println!(
            "random_impacts/{name}: {} impacts from rolling, median {:.1} µs, worst {:.1} µs",
            each.len(),
            each[each.len() / 2] * 1e6,
            each[each.len() - 1] * 1e6
        );
    }
    let mut g = c.benchmark_group("random_impacts");
    for (name, law) in laws {
        g.bench_function(format!("{name}_all_{RANDOM_IMPACTS}"), |b| {
            b.iter(|| {
                for hit in &hits {
                    let _ = black_box(solve(black_box(hit), law));
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench, random_impacts);
criterion_main!(benches);
