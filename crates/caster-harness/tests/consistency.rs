//! The impact's residuals judge an impact by the laws of mechanics alone:
//! an impact that keeps them (the spatial model's exact Coulomb impact,
//! handed to the residuals as if an engine had reported it) has none, and
//! each way of breaking one (friction read backwards, a pulling wheel,
//! friction outside the cone, energy from nowhere) is caught by its law.
//! On the engine, the multibody's frictional free-root impact balances
//! its momentum in the 12 velocities.

use caster_model::RobotParams;
use caster_model::WallContact;
use caster_model::spatial::{
    self, FrictionLaw, Root, SpatialGeometry, SpatialModel, SpatialWallContact, Velocity,
};
use caster_registry::consistency::{
    self, ContactStep, ImpactLaw, ImpactLog, ImpactResiduals, ImpactSetting,
};
use caster_registry::episode::{Observation, Snapshot};
use caster_registry::scene::RestitutionMode;
use caster_sim::{ChainState, EngineSettings, PairImpulse, RootMode, SimState};
use nalgebra::{Vector2, Vector3};

/// An exact impact lasting this long: gravity's impulse in it (`M g dt`)
/// is below 1e-7 of the wall's.
const DT_S: f64 = 1e-9;

const PHI_RAD: [f64; 3] = [0.3, -0.5, 1.0];
const CONTACT_IN_BODY_M: [f64; 2] = [0.3, 0.05];
const MU: f64 = 0.6;
const C_POSITION_M: [f64; 3] = [0.0, 0.0, 0.1];

fn settings() -> EngineSettings {
    EngineSettings {
        root: RootMode::Free,
        wheel_friction: MU,
        ..EngineSettings::default()
    }
}

fn state(time_s: f64, nu: &Velocity) -> SimState {
    SimState {
        time_s,
        position_m: C_POSITION_M,
        heading_rad: 0.0,
        twist_in_body: [nu[0], nu[1], nu[5]],
        vertical_velocity_m_per_s: nu[2],
        chains: std::array::from_fn(|i| ChainState {
            phi_rad: PHI_RAD[i],
            eta_dot: nu[5] - nu[6 + i],
            theta_dot: nu[9 + i],
            phi_dot: nu[6 + i],
        }),
        spatial_velocity: nu.as_slice().try_into().unwrap_or([0.0; 12]),
    }
}

/// The spatial model's Coulomb impact (free root, plastic wall), as an
/// engine would report it in one step of [`DT_S`].
struct Exact {
    pre: Snapshot,
    step: ContactStep,
    /// The wall contact's normal velocity before (m/s).
    pre_normal_velocity_m_per_s: f64,
}

fn exact() -> Exact {
    let params = RobotParams::default();
    let geometry = SpatialGeometry::of(&params);
    let model = SpatialModel::new(&params, &geometry, &PHI_RAD).unwrap_or_else(|e| panic!("{e}"));
    let normal = Vector2::new(-1.0, 0.0);
    let contact = WallContact {
        contact_in_body: Vector2::from(CONTACT_IN_BODY_M),
        normal_in_body: normal,
        restitution: 0.0,
    };
    let contact3 = SpatialWallContact::at_bumper_height(&params, &contact);
    let nu0 = model
        .rolling_velocity(&Vector3::new(1.0, 0.2, 0.3))
        .unwrap_or_else(|e| panic!("{e}"));
    let imp = spatial::impact(
        &model,
        &nu0,
        &contact3,
        Root::Free,
        FrictionLaw::Coulomb { mu: MU },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let nu1 = Velocity::from(imp.velocity_after);
    let j = imp.wall_impulse_n_s;
    // Heading 0: the body frame is the world's, `C` at `C_POSITION_M`.
    let moment =
        |q: Vector3<f64>, p: Vector3<f64>| (Vector3::from(C_POSITION_M) + q).cross(&p).into();
    let wheels: [PairImpulse; 3] = std::array::from_fn(|i| {
        let w = &imp.wheels[i];
        let [tx, ty] = w.tangential_n_s;
        PairImpulse {
            normal_n_s: w.normal_n_s,
            normal_on_first_in_world: [0.0, 0.0, w.normal_n_s],
            tangential_n_s: tx.hypot(ty),
            tangential_on_first_in_world: [tx, ty, 0.0],
            moment_on_first_about_origin_in_world: moment(
                model.wheel_contact_point(i),
                Vector3::new(tx, ty, w.normal_n_s),
            ),
            points: 1,
        }
    });
    let wall = PairImpulse {
        normal_n_s: j,
        normal_on_first_in_world: [normal.x * j, normal.y * j, 0.0],
        moment_on_first_about_origin_in_world: moment(
            contact3.point_in_body,
            Vector3::new(normal.x * j, normal.y * j, 0.0),
        ),
        points: 1,
        ..PairImpulse::default()
    };
    let observation = Observation {
        now: Snapshot {
            state: state(DT_S, &nu1),
            kinetic_energy_j: model.kinetic_energy_j(&nu1),
        },
        wall,
        other_walls: PairImpulse::default(),
        wheels,
        wheel_slip_m_per_s: imp.wheels.map(|w| {
            let [x, y, _] = w.contact_velocity_after_m_per_s;
            [x, y]
        }),
        contact_normal_velocity_m_per_s: (model.wall_row(&contact3) * nu1)[0],
    };
    Exact {
        pre: Snapshot {
            state: state(0.0, &nu0),
            kinetic_energy_j: model.kinetic_energy_j(&nu0),
        },
        step: ContactStep {
            observation,
            push_n_s: 0.0,
        },
        pre_normal_velocity_m_per_s: (model.wall_row(&contact3) * nu0)[0],
    }
}

fn residuals_of(e: &Exact) -> ImpactResiduals {
    let params = RobotParams::default();
    let settings = settings();
    let setting = ImpactSetting {
        params: &params,
        settings: &settings,
        contact_in_body_m: CONTACT_IN_BODY_M,
        normal_in_world: [-1.0, 0.0],
        wall_friction: 0.0,
        mode: RestitutionMode::Plastic,
        restitution: 0.0,
    };
    let steps = [e.step];
    let log = ImpactLog {
        pre: &e.pre,
        steps: &steps,
        pre_normal_velocity_m_per_s: e.pre_normal_velocity_m_per_s,
    };
    consistency::residuals(&setting, &log).unwrap_or_else(|e| panic!("{e}"))
}

fn value(r: &ImpactResiduals, law: ImpactLaw) -> f64 {
    r.by_law()
        .into_iter()
        .find(|(l, _)| *l == law)
        .map_or(f64::NAN, |(_, v)| v)
}

/// The exact impact keeps every law: each residual is rounding (the
/// momentum balance to gravity's 1e-7 share of the short step).
#[test]
fn an_exact_impact_has_no_residuals() {
    let e = exact();
    let r = residuals_of(&e);
    assert!(r.broken().is_empty(), "{:?}", r.broken());
    assert!(r.momentum < 1e-6, "momentum {}", r.momentum);
    for law in [
        ImpactLaw::NoPull,
        ImpactLaw::Cone,
        ImpactLaw::Complementarity,
    ] {
        assert!(value(&r, law) < 1e-9, "{} {}", law.name(), value(&r, law));
    }
    assert!(
        r.newton_restitution.abs() < 1e-9,
        "{}",
        r.newton_restitution
    );
    assert_eq!(r.energy_gain, 0.0);
}

/// Friction read backwards (a wrong tangent basis) leaves the wheels'
/// friction unbalanced: the momentum balance catches it.
#[test]
fn friction_read_backwards_breaks_the_momentum_balance() {
    let mut e = exact();
    let friction: f64 = e
        .step
        .observation
        .wheels
        .iter()
        .map(|w| w.tangential_n_s)
        .sum();
    assert!(friction > 1e-3, "the impact must take friction: {friction}");
    for w in &mut e.step.observation.wheels {
        w.tangential_on_first_in_world = w.tangential_on_first_in_world.map(|t| -t);
    }
    let r = residuals_of(&e);
    assert!(
        r.momentum > ImpactLaw::Momentum.tolerance(),
        "momentum {}",
        r.momentum
    );
}

/// A pulling wheel breaks no-pull; friction beyond μ P_n breaks the cone.
#[test]
fn a_pulling_wheel_and_friction_beyond_the_cone_are_named() {
    let mut e = exact();
    let w = &mut e.step.observation.wheels[0];
    w.normal_n_s = -0.01;
    let r = residuals_of(&e);
    let broken: Vec<ImpactLaw> = r.broken().into_iter().map(|(l, _)| l).collect();
    assert!(broken.contains(&ImpactLaw::NoPull), "{broken:?}");
    let mut e = exact();
    let w = &mut e.step.observation.wheels[1];
    w.tangential_n_s = MU * w.normal_n_s * 1.01 + 1e-3;
    let r = residuals_of(&e);
    assert!(
        value(&r, ImpactLaw::Cone) > ImpactLaw::Cone.tolerance(),
        "{r:?}"
    );
}

/// Kinetic energy after above the energy before is a gain no restitution
/// law allows.
#[test]
fn energy_from_nowhere_is_named() {
    let mut e = exact();
    e.step.observation.now.kinetic_energy_j = e.pre.kinetic_energy_j * 1.01;
    let r = residuals_of(&e);
    assert!(r.energy_gain > 0.009, "{}", r.energy_gain);
    assert!(r.broken().iter().any(|(l, _)| *l == ImpactLaw::Energy));
}

/// On the engine: the multibody's frictional free-root impact, its every
/// step's contact impulses read (friction through Rapier's tangent
/// basis), balances its momentum in the 12 velocities within the law's
/// tolerance, inside its cone.
#[test]
fn the_multibody_balances_its_momentum_with_friction() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/freeroot-mu060-fig09-oblique30-harness.toml");
    let scene = caster_registry::Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let report = caster_registry::run_scene_as("mu060", &scene, "rapier-multibody");
    let r = report
        .residuals
        .unwrap_or_else(|| panic!("{:?}", report.failures));
    assert!(
        r.momentum <= ImpactLaw::Momentum.tolerance(),
        "momentum {}",
        r.momentum
    );
    assert!(
        value(&r, ImpactLaw::Cone) <= ImpactLaw::Cone.tolerance(),
        "{r:?}"
    );
}

/// A cylinder-wheel scene has no exact reference: the multibody's is
/// judged by its residuals, keeps every law judged there (its line
/// contacts' wrenches balance its momentum), and reports no reference.
#[test]
fn a_cylinder_wheel_scene_is_judged_by_its_residuals() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/freeroot-cylinder-mu100-fig09-oblique30-harness.toml");
    let scene = caster_registry::Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let report = caster_registry::run_scene_as("cylinder", &scene, "rapier-multibody");
    assert_eq!(report.judged_by, caster_registry::JudgedBy::Residuals);
    assert!(report.reference.is_none());
    assert!(report.passed, "{:?}", report.failures);
    let r = report.residuals.unwrap_or_else(|| panic!("no residuals"));
    assert!(
        r.momentum <= ImpactLaw::Momentum.tolerance(),
        "{}",
        r.momentum
    );
}

/// Where every caster heads the way the robot travels, each cylinder
/// rests on both ends and the cylinder model gives its sticking solution
/// beside the residuals; where a caster turns, its ends scrub and the
/// report says that is why the model has none. Either way the scene stays
/// judged by its residuals, with the reason.
#[test]
fn the_cylinder_model_is_shown_where_every_end_rests_and_says_why_not_elsewhere() {
    let run = |name: &str| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../../scenes/{name}.toml"));
        let scene = caster_registry::Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        caster_registry::run_scene_as(name, &scene, "rapier-multibody")
    };
    let resting = run("freeroot-cylinder-mu100-fig08-headon-harness");
    assert_eq!(resting.judged_by, caster_registry::JudgedBy::Residuals);
    let c = resting
        .cylinder
        .as_ref()
        .unwrap_or_else(|| panic!("no cylinder solution: {:?}", resting.no_reference));
    assert!(c.impact.residuals.broken().is_none());
    let sim = resting.sim.as_ref().map_or(f64::NAN, |s| s.impulse_n_s);
    let rel = resting.cylinder_rel_error.unwrap_or(f64::NAN);
    assert!(
        (rel - (sim - c.impact.wall_impulse_n_s) / c.impact.wall_impulse_n_s).abs() < 1e-12,
        "{rel}"
    );
    let why = resting.no_reference.clone().unwrap_or_default();
    assert!(why.contains("several solutions"), "{why}");
    let scrubbing = run("freeroot-cylinder-mu100-fig09-oblique30-harness");
    assert!(scrubbing.cylinder.is_none());
    let why = scrubbing.no_reference.unwrap_or_default();
    assert!(why.contains("scrubs before the impact"), "{why}");
}
