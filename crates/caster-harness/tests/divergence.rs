//! A simulation that goes wrong ends its scene as failed with the reason,
//! never as a number: scenes that really diverge in Rapier (an absurd but
//! valid approach speed, a time step far too coarse for the contact, a
//! weight no soft contact can carry), and a non-finite value injected into
//! the engine's readings through a test-only subject (`Faulty`, a
//! `Subject` that wraps the Rapier robot and turns one reading to NaN from
//! the first step the wall carries an impulse).
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_registry::{
    NoObserver, RapierMultibody, Scene, SceneReport, Subject, run_scene, run_scene_on,
};
use caster_sim::{CombineRule, PairImpulse, RestRecord, SimError, SimState, WallMaterial};

/// Which reading a [`Faulty`] subject corrupts.
const ENERGY: u8 = 0;
const TWIST: u8 = 1;
const WALL_IMPULSE: u8 = 2;

/// The Rapier robot with one reading NaN once the wall is touched.
#[derive(Clone)]
struct Faulty<const FAULT: u8> {
    inner: RapierMultibody,
    touched: bool,
}

impl<const FAULT: u8> Faulty<FAULT> {
    fn corrupt(&self, reading: u8) -> bool {
        self.touched && FAULT == reading
    }
}

impl<const FAULT: u8> Subject for Faulty<FAULT> {
    const NAME: &'static str = "faulty-rapier-multibody";

    fn build(spec: &caster_registry::BuildSpec<'_>) -> Result<Self, SimError> {
        Ok(Self {
            inner: RapierMultibody::build(spec)?,
            touched: false,
        })
    }
    fn step(&mut self) -> Result<(), SimError> {
        self.inner.step()?;
        self.touched |= self.inner.wall_impulse(0).normal_n_s > 0.0;
        Ok(())
    }
    fn place_at_rest(&mut self) -> Result<RestRecord, SimError> {
        self.inner.place_at_rest()
    }
    fn stop(&mut self) {
        self.inner.stop();
    }
    fn set_dt(&mut self, dt_s: f64) -> Result<(), SimError> {
        self.inner.set_dt(dt_s)
    }
    fn time_s(&self) -> f64 {
        self.inner.time_s()
    }
    fn state(&self) -> SimState {
        let mut s = self.inner.state();
        if self.corrupt(TWIST) {
            s.twist_in_body[0] = f64::NAN;
        }
        s
    }
    fn kinetic_energy_j(&self) -> f64 {
        if self.corrupt(ENERGY) {
            f64::NAN
        } else {
            self.inner.kinetic_energy_j()
        }
    }
    fn wheel_slip_m_per_s(&self) -> [[f64; 2]; 3] {
        self.inner.wheel_slip_m_per_s()
    }
    fn bumper_radius_m(&self) -> f64 {
        self.inner.bumper_radius_m()
    }
    fn set_bumper_restitution(&mut self, restitution: f64, combine: CombineRule) {
        self.inner.set_bumper_restitution(restitution, combine);
    }
    fn add_wall(&mut self, point_m: [f64; 2], normal_in_world: [f64; 2], material: &WallMaterial) {
        self.inner.add_wall(point_m, normal_in_world, material);
    }
    fn wall_impulse(&self, wall: usize) -> PairImpulse {
        let mut j = self.inner.wall_impulse(wall);
        if self.corrupt(WALL_IMPULSE) {
            j.normal_n_s = f64::NAN;
        }
        j
    }
    fn wheel_ground_impulses(&self) -> [PairImpulse; 3] {
        self.inner.wheel_ground_impulses()
    }
    fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
        self.inner.set_twist(twist_in_body);
    }
    fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]) {
        self.inner.push_platform(impulse_in_world, point_in_world);
    }
    fn engine_record(&self) -> caster_registry::EngineReport {
        self.inner.engine_record()
    }
}

/// The shipped plastic head-on scene: passes on the real robot.
fn shipped() -> Scene {
    Scene::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenes/fig08-headon-plastic.toml"),
    )
    .unwrap()
}

fn scene(extra: &str) -> Scene {
    let text = format!(
        "description = \"divergence\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = 1.0\n[wall]\nrestitution = 0.0\n{extra}"
    );
    Scene::from_toml_str(&text, "divergence.toml").unwrap()
}

fn failed_with(r: &SceneReport, reason: &str) {
    assert!(!r.passed, "{} passed: {:?}", r.scene, r.failures);
    assert!(
        r.failures.iter().any(|f| f.contains(reason)),
        "{}: expected a failure saying {reason:?}, got {:?}",
        r.scene,
        r.failures
    );
}

#[test]
fn the_unfaulted_wrapper_changes_nothing() {
    let a = run_scene("s", &shipped());
    let mut b = run_scene_on::<Faulty<{ u8::MAX }>>("s", &shipped(), &mut NoObserver);
    assert!(a.passed);
    assert_eq!(b.subject, "faulty-rapier-multibody");
    b.subject = a.subject;
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
}

#[test]
fn non_finite_energy_is_a_divergence() {
    let r = run_scene_on::<Faulty<ENERGY>>("energy", &shipped(), &mut NoObserver);
    failed_with(&r, "the engine's kinetic energy is not a finite number");
    assert!(
        r.impulse_rel_error.is_none(),
        "no error is reported for a diverged run"
    );
}

#[test]
fn a_non_finite_twist_is_a_divergence_not_a_number() {
    let r = run_scene_on::<Faulty<TWIST>>("twist", &shipped(), &mut NoObserver);
    failed_with(&r, "the engine's platform twist is not a finite number");
    assert!(r.sim.is_none() && r.impulse_rel_error.is_none());
}

#[test]
fn a_non_finite_wall_impulse_is_a_divergence_not_a_number() {
    let r = run_scene_on::<Faulty<WALL_IMPULSE>>("impulse", &shipped(), &mut NoObserver);
    failed_with(&r, "the engine's wall impulse is not a finite number");
    assert!(r.sim.is_none() && r.impulse_rel_error.is_none());
}

/// 10⁶ m/s: the contact's position correction blows the energy up (measured:
/// from 3.7e12 J to 1.1e26 J within the impact).
#[test]
fn an_absurd_approach_speed_diverges_in_rapier() {
    let r = run_scene("speed", &{
        let mut s = scene("");
        s.approach.speed_m_per_s = 1e6;
        s
    });
    failed_with(&r, "the simulation gained energy: kinetic energy grew");
}

/// The coarsest step accepted (50 ms) for a contact whose stiffness wants
/// well under a millisecond: the impact is 10 % off the exact model, and
/// the scene fails saying by how much.
#[test]
fn a_time_step_far_too_coarse_for_the_contact_fails_with_its_error() {
    let r = run_scene(
        "coarse",
        &scene("[engine]\ndt_s = 0.05\nwheel_friction = 1000.0\n"),
    );
    failed_with(&r, "from the exact model");
}

/// A gravity of 10⁹ m/s²: no wheel load balances it within the contact's
/// reach, so the robot cannot be placed at rest, and the scene says so.
#[test]
fn a_weight_no_contact_can_carry_fails_at_placement() {
    let r = run_scene("heavy", &scene("[engine]\ngravity_m_per_s2 = 1e9\n"));
    failed_with(&r, "while placing the robot at rest");
}
