//! dimforge/rapier issue 656 on a non-root link
//! (`docs/upstream/rapier-issue-656.md`): the report says that a multibody
//! body hit off-centre ignores the angular-momentum change, while the
//! impulse-joint version is right. The robot's wall contact is always on
//! its root, so this is the smallest system that hits a *non-root* link.
//!
//! Two bodies in the plane `z = 0`, no gravity, no friction: a 5 kg root and
//! a 1 kg link on a revolute joint about z, both sliding at 1 m/s along x.
//! A ball on the link, off its centre, hits a plastic wall (e = 0). It is
//! run as a multibody rooted at the body that is *not* hit, as a multibody
//! rooted at the body that is hit, and on an impulse joint, and compared
//! with two things that need no engine:
//! - the exact impulse and velocities after the impact, from the
//!   constrained impact equations in maximal coordinates (Newton–Euler of
//!   both bodies, the joint's two velocity constraints, the contact);
//! - the angular momentum about the contact point, which a single impulse
//!   through that point cannot change, whatever the model.
//!
//! `cargo run --release -p caster-sim --example offcentre_link`
//! (needs nothing but `rapier3d-f64` and `nalgebra`).

use nalgebra::{DMatrix, DVector, Vector2};
use rapier3d_f64::prelude::*;

/// Masses (kg) of the body that is not hit (`A`) and the link that is (`B`).
pub const MASS_KG: [f64; 2] = [5.0, 1.0];
/// Moments of inertia about z (kg·m²); the other two axes never turn.
const IZZ_KG_M2: [f64; 2] = [0.1, 0.02];
/// Centres of mass in the world at the start (m): the chain lies along x.
const CENTRE_M: [[f64; 2]; 2] = [[0.0, 0.0], [0.5, 0.0]];
/// The joint, in the world at the start (m).
const HINGE_M: [f64; 2] = [0.3, 0.0];
/// The ball on `B`: its centre from `B`'s centre (m), off the line of
/// travel, and its radius (m).
const BALL_OFFSET_M: [f64; 2] = [0.1, 0.15];
/// The ball's radius (m).
const BALL_RADIUS_M: f64 = 0.05;
/// Both bodies' speed along x (m/s).
pub const SPEED_M_PER_S: f64 = 1.0;
/// The time step (s).
pub const DT_S: f64 = 1.0e-4;
/// Steps summed into the impact: the contact starts in the first and the
/// impulse of a plastic contact is taken within two; the rest is what the
/// chain's swinging presses afterwards (of order `m ω² r · 10 dt`).
pub const WINDOW_STEPS: usize = 10;

/// How the two bodies are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Formulation {
    /// A multibody rooted at `A`: the wall hits a non-root link.
    MultibodyRootNotHit,
    /// A multibody rooted at `B`: the wall hits the root.
    MultibodyRootHit,
    /// An impulse joint.
    ImpulseJoint,
}

impl Formulation {
    /// All three, in the order they are printed.
    pub const ALL: [Self; 3] = [
        Self::MultibodyRootNotHit,
        Self::MultibodyRootHit,
        Self::ImpulseJoint,
    ];

    /// A short name for tables.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::MultibodyRootNotHit => "multibody, hit on a non-root link",
            Self::MultibodyRootHit => "multibody, hit on its root",
            Self::ImpulseJoint => "impulse joint",
        }
    }
}

/// The planar state after the impact: each body's `(v_x, v_y, ω_z)`.
pub type Twists = [[f64; 3]; 2];

/// What one formulation gives, or what the exact model says.
#[derive(Debug, Clone, Copy)]
pub struct Impact {
    /// The wall's impulse (N·s).
    pub impulse_n_s: f64,
    /// The bodies' twists after the impact.
    pub after: Twists,
    /// The bodies' centres of mass after it (m); the exact impact moves nothing.
    pub centres_m: [[f64; 2]; 2],
}

/// The ball's contact point with the wall at the start (m): the ball's point
/// furthest along x.
#[must_use]
pub fn contact_point_m() -> [f64; 2] {
    [
        CENTRE_M[1][0] + BALL_OFFSET_M[0] + BALL_RADIUS_M,
        CENTRE_M[1][1] + BALL_OFFSET_M[1],
    ]
}

/// Both bodies sliding at [`SPEED_M_PER_S`] along x, not turning.
#[must_use]
pub fn before() -> Twists {
    [[SPEED_M_PER_S, 0.0, 0.0]; 2]
}

/// The angular momentum about `point` (kg·m²/s) of the two bodies with
/// their centres at `centres_m`.
#[must_use]
pub fn angular_momentum_about(point: [f64; 2], centres_m: &[[f64; 2]; 2], twists: &Twists) -> f64 {
    (0..2)
        .map(|k| {
            let [vx, vy, w] = twists[k];
            let r = [centres_m[k][0] - point[0], centres_m[k][1] - point[1]];
            IZZ_KG_M2[k] * w + MASS_KG[k] * (r[0] * vy - r[1] * vx)
        })
        .sum()
}

/// The exact plastic impact. Maximal coordinates `u = (v_A, ω_A, v_B, ω_B)`
/// with `M = diag(m_A, m_A, I_A, m_B, m_B, I_B)`; the joint says
/// `v_A + ω_A × r_A = v_B + ω_B × r_B` (`A u = 0`, `r` from each centre to
/// the hinge); the contact's normal velocity is `g u` with
/// `g = (0, 0, 0, n, (p − c_B) × n)`. The impulse `J` along `−n` at `p`
/// and the joint's impulse `λ` solve `M Δu = −gᵀ J + Aᵀ λ`, `A Δu = 0`,
/// `g (u + Δu) = 0`.
#[must_use]
pub fn exact() -> Impact {
    let u0 = DVector::from_iterator(6, before().into_iter().flatten());
    let m = DMatrix::from_diagonal(&DVector::from_vec(vec![
        MASS_KG[0],
        MASS_KG[0],
        IZZ_KG_M2[0],
        MASS_KG[1],
        MASS_KG[1],
        IZZ_KG_M2[1],
    ]));
    let r_a = Vector2::new(HINGE_M[0] - CENTRE_M[0][0], HINGE_M[1] - CENTRE_M[0][1]);
    let r_b = Vector2::new(HINGE_M[0] - CENTRE_M[1][0], HINGE_M[1] - CENTRE_M[1][1]);
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(2, 6, &[
        1.0, 0.0, -r_a.y, -1.0, 0.0, r_b.y,
        0.0, 1.0, r_a.x, 0.0, -1.0, -r_b.x,
    ]);
    let p = contact_point_m();
    let arm = Vector2::new(p[0] - CENTRE_M[1][0], p[1] - CENTRE_M[1][1]);
    let n = Vector2::new(1.0, 0.0);
    let g = DVector::from_vec(vec![0.0, 0.0, 0.0, n.x, n.y, arm.x * n.y - arm.y * n.x]);
    // KKT: [M −Aᵀ; A 0] [Δu; λ] = [−g J; 0]; solve for J = 1 and scale.
    let mut kkt = DMatrix::zeros(8, 8);
    kkt.view_mut((0, 0), (6, 6)).copy_from(&m);
    kkt.view_mut((0, 6), (6, 2)).copy_from(&(-a.transpose()));
    kkt.view_mut((6, 0), (2, 6)).copy_from(&a);
    let mut rhs = DVector::zeros(8);
    rhs.rows_mut(0, 6).copy_from(&(-&g));
    let unit = kkt
        .lu()
        .solve(&rhs)
        .expect("the KKT matrix of a mass matrix and a full-rank joint is invertible");
    let du_per_j = unit.rows(0, 6).into_owned();
    // g (u0 + J du_per_j) = 0.
    let impulse_n_s = -g.dot(&u0) / g.dot(&du_per_j);
    let u = &u0 + &du_per_j * impulse_n_s;
    Impact {
        impulse_n_s,
        after: [[u[0], u[1], u[2]], [u[3], u[4], u[5]]],
        centres_m: CENTRE_M,
    }
}

/// One run of the engine: the wall impulse summed over [`WINDOW_STEPS`]
/// and the bodies' twists after it.
#[must_use]
pub fn run(formulation: Formulation) -> Impact {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = DT_S;
    let bodies: Vec<RigidBodyHandle> = (0..2)
        .map(|k| {
            world.insert_body(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(CENTRE_M[k][0], CENTRE_M[k][1], 0.0))
                    .linvel(Vector::new(SPEED_M_PER_S, 0.0, 0.0))
                    .can_sleep(false)
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        MASS_KG[k],
                        Vector::splat(IZZ_KG_M2[k]),
                    )),
            )
        })
        .collect();
    let ball = world.insert_collider(
        ColliderBuilder::ball(BALL_RADIUS_M)
            .translation(Vector::new(BALL_OFFSET_M[0], BALL_OFFSET_M[1], 0.0))
            .density(0.0)
            .friction(0.0)
            .restitution(0.0),
        Some(bodies[1]),
    );
    join(&mut world, formulation, [bodies[0], bodies[1]]);
    let wall_x = contact_point_m()[0] + 0.25 * SPEED_M_PER_S * DT_S;
    let wall = world.insert_collider(
        ColliderBuilder::cuboid(0.5, 5.0, 5.0)
            .translation(Vector::new(wall_x + 0.5, 0.0, 0.0))
            .friction(0.0)
            .restitution(0.0),
        None,
    );
    let mut impulse_n_s = 0.0;
    for _ in 0..WINDOW_STEPS {
        world.step();
        if let Some(pair) = world.narrow_phase.contact_pair(ball, wall) {
            for m in pair.solver_manifolds() {
                impulse_n_s += m.points.iter().map(|p| p.data.impulse).sum::<f64>();
            }
        }
    }
    let body = |k: usize| &world.bodies[bodies[k]];
    let after = [0, 1].map(|k| [body(k).linvel().x, body(k).linvel().y, body(k).angvel().z]);
    let centres_m = [0, 1].map(|k| [body(k).translation().x, body(k).translation().y]);
    Impact {
        impulse_n_s,
        after,
        centres_m,
    }
}

/// Join `A` and `B` by a revolute joint about z at the hinge, as
/// `formulation` says; a multibody gets its starting velocity written into
/// its generalized velocities (Rapier ignores a multibody root's `linvel`)
/// and its default DoF damping removed.
fn join(world: &mut PhysicsWorld, formulation: Formulation, [a, b]: [RigidBodyHandle; 2]) {
    let anchor = |k: usize| {
        Vector::new(
            HINGE_M[0] - CENTRE_M[k][0],
            HINGE_M[1] - CENTRE_M[k][1],
            0.0,
        )
    };
    let (parent, child, anchors) = match formulation {
        Formulation::MultibodyRootNotHit | Formulation::ImpulseJoint => {
            (a, b, (anchor(0), anchor(1)))
        }
        Formulation::MultibodyRootHit => (b, a, (anchor(1), anchor(0))),
    };
    let joint = RevoluteJointBuilder::new(Vector::Z)
        .local_anchor1(anchors.0)
        .local_anchor2(anchors.1)
        .contacts_enabled(false);
    if formulation == Formulation::ImpulseJoint {
        world.insert_impulse_joint(parent, child, joint);
        return;
    }
    world.insert_multibody_joint(parent, child, joint);
    let set = &mut world.multibody_joints;
    if let Some(link) = set.rigid_body_link(parent).copied()
        && let Some(mb) = set.get_multibody_mut(link.multibody)
    {
        mb.damping_mut().fill(0.0);
        // The root's block is [v_x, v_y, v_z, ω_x, ω_y, ω_z]: sliding at
        // the common speed, the joint at rest.
        mb.generalized_velocity_mut().fill(0.0);
        mb.generalized_velocity_mut()[0] = SPEED_M_PER_S;
        mb.forward_kinematics(&world.bodies, true);
    }
}

#[cfg_attr(
    test,
    expect(
        dead_code,
        reason = "the test that includes this file has its own entry points"
    )
)]
fn main() {
    let exact = exact();
    let p = contact_point_m();
    let l_before = angular_momentum_about(p, &CENTRE_M, &before());
    println!(
        "exact: impulse {:.5} N·s, ω_A {:+.5}, ω_B {:+.5} rad/s; angular momentum about the contact point {l_before:+.6} kg·m²/s (conserved)\n",
        exact.impulse_n_s, exact.after[0][2], exact.after[1][2]
    );
    println!(
        "| formulation | impulse (N·s) | vs exact | ω_A (rad/s) | ω_B (rad/s) | ΔL about contact (kg·m²/s) |"
    );
    println!("|---|---|---|---|---|---|");
    for formulation in Formulation::ALL {
        let got = run(formulation);
        println!(
            "| {} | {:.5} | {:+.3} % | {:+.5} | {:+.5} | {:+.2e} |",
            formulation.name(),
            got.impulse_n_s,
            100.0 * (got.impulse_n_s / exact.impulse_n_s - 1.0),
            got.after[0][2],
            got.after[1][2],
            angular_momentum_about(p, &got.centres_m, &got.after) - l_before
        );
    }
}
