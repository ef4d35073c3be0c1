//! Where the walls are, and what each step showed: the parts of a report
//! a recording reads step by step.

use serde::Serialize;

/// Where a wall and its contact are.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WallGeometry {
    /// Which wall: 0 the first, 1 the second (a repeated-impact scene's).
    pub index: usize,
    /// A point of the wall plane on the ground, world (m).
    pub point_m: [f64; 2],
    /// The wall normal, world, from the wall into the robot.
    pub normal_in_world: [f64; 2],
    /// Contact point on the bumper, body frame, from C (m).
    pub contact_in_body_m: [f64; 2],
    /// The bumper: its centre, radius (the inscribed circle's) and outline.
    #[serde(skip)]
    pub bumper: caster_subject::Bumper,
}

/// The phase of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Resting on the ground.
    Settle,
    /// Rolling towards the wall.
    Approach,
    /// The impact episode.
    Impact,
    /// After the impact (recordings only).
    After,
}

/// One step, as the harness saw it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepRecord {
    /// Step index since the robot was built.
    pub step: u64,
    /// Simulated time (s).
    pub time_s: f64,
    /// Phase.
    pub phase: Phase,
    /// The wall's normal impulse this step (N·s).
    pub wall_normal_impulse_n_s: f64,
    /// The harness's restitution push applied in this step (N·s).
    pub harness_push_n_s: f64,
}
