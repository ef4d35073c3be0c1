//! Every subject that reads its contacts right balances momentum: on a
//! frictional free-root impact (the wheels slide: friction is read in each
//! engine's own tangent directions) and on cylinder wheels (line contacts:
//! each contact's moment is read too), the generalized momentum balance in
//! the 12 velocities holds within its tolerance on every subject built and
//! available here, but the impulse-joint robot and Avian's seven XPBD-jointed
//! bodies, whose velocities do not keep their joints, so that the 12
//! velocities read from them do not balance: findings (`docs/validation.md`,
//! "Residuals of every impact"; `docs/engines.md`, "The Avian subject").

use caster_registry::consistency::ImpactLaw;
use caster_registry::{Scene, run_scene_as, subjects};

const SCENES: [&str; 2] = [
    "freeroot-mu060-fig09-oblique30-harness",
    "freeroot-cylinder-mu100-fig09-oblique30-harness",
];

#[test]
fn every_subject_with_exact_joints_balances_momentum_with_friction_and_line_contacts() {
    let running = subjects();
    for (var, subject) in [
        ("CASTER_REQUIRE_BULLET", "bullet"),
        ("CASTER_REQUIRE_DART", "dart"),
        ("CASTER_REQUIRE_DRAKE", "drake"),
        ("CASTER_REQUIRE_AVIAN", "avian"),
    ] {
        if std::env::var_os(var).is_some() {
            assert!(
                running.contains(&subject),
                "{subject} is required: {running:?}"
            );
        }
    }
    for id in SCENES {
        let path = format!("{}/../scenes/{id}.toml", env!("CARGO_MANIFEST_DIR"));
        let scene = Scene::from_file(path.as_ref()).unwrap_or_else(|e| panic!("{e}"));
        let jointed = ["rapier-impulse-joints", "avian"];
        for subject in running.iter().filter(|s| !jointed.contains(s)) {
            let report = run_scene_as(id, &scene, subject);
            let r = report
                .residuals
                .unwrap_or_else(|| panic!("{subject} {id}: {:?}", report.failures));
            assert!(
                ImpactLaw::Momentum.keeps(r.momentum),
                "{subject} {id}: momentum residual {}",
                r.momentum
            );
            assert!(
                ImpactLaw::NoPull.keeps(r.no_pull),
                "{subject} {id}: {}",
                r.no_pull
            );
        }
    }
}
