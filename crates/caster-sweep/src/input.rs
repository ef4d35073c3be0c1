//! The inputs a sweep can vary, as one fixed set: each with its name in
//! files and CSV columns, its default, its domain and what it changes.

use caster_model::RobotParams;
use caster_registry::KNOWN_SUBJECTS;
use caster_sim::EngineSettings;

use crate::{Axes, AxisSpec, Point};

/// The highest bumper or platform centre of mass a sweep may give the
/// robot (m): far above any of a 7 cm tall robot, still a finite, checked
/// domain.
pub const MAX_HEIGHT_M: f64 = 1.0;

/// One input of a sweep point. [`Input::ALL`] is the point-numbering order,
/// outermost first (points that share a robot at rest are consecutive, so a
/// small rest cache serves a whole grid), and the order of the CSV's
/// input columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Input {
    /// The subject an engine point runs on: its position in
    /// [`KNOWN_SUBJECTS`] (`caster subject list` order), written by name in
    /// the file (`[axes] subject = ["rapier-multibody", "dart"]`).
    Subject,
    /// `φ1` (degrees).
    Phi1,
    /// `φ2` (degrees).
    Phi2,
    /// `φ3` (degrees).
    Phi3,
    /// Rapier's stabilization iterations (a whole number).
    StabilizationIterations,
    /// Wheel friction coefficient.
    WheelFriction,
    /// Engine time step at impact (s).
    ImpactStep,
    /// Direction of travel of `C`, body frame (degrees).
    Direction,
    /// Wall incidence (degrees, 0 = head-on).
    Incidence,
    /// Approach speed of `C` (m/s).
    Speed,
    /// Coefficient of restitution `e`.
    Restitution,
    /// The bumper's contact height above the ground (m).
    BumperHeight,
    /// The platform's centre-of-mass height above the ground (m).
    PlatformComHeight,
}

impl Input {
    /// Every input, outermost first.
    pub const ALL: [Self; 13] = [
        Self::Subject,
        Self::Phi1,
        Self::Phi2,
        Self::Phi3,
        Self::StabilizationIterations,
        Self::WheelFriction,
        Self::ImpactStep,
        Self::Direction,
        Self::Incidence,
        Self::Speed,
        Self::Restitution,
        Self::BumperHeight,
        Self::PlatformComHeight,
    ];

    /// Its position in [`Input::ALL`] (and among the CSV's columns).
    #[must_use]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Its key in `[axes]` and its CSV column.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Subject => "subject",
            Self::Phi1 => "phi1_deg",
            Self::Phi2 => "phi2_deg",
            Self::Phi3 => "phi3_deg",
            Self::StabilizationIterations => "stabilization_iterations",
            Self::WheelFriction => "wheel_friction",
            Self::ImpactStep => "dt_s",
            Self::Direction => "direction_deg",
            Self::Incidence => "incidence_deg",
            Self::Speed => "speed_m_per_s",
            Self::Restitution => "restitution",
            Self::BumperHeight => "bumper_height_m",
            Self::PlatformComHeight => "platform_com_height_m",
        }
    }

    /// An engine setting: only `compare = "engine"` may vary it.
    #[must_use]
    pub const fn is_engine_setting(self) -> bool {
        matches!(
            self,
            Self::Subject | Self::StabilizationIterations | Self::WheelFriction | Self::ImpactStep
        )
    }

    /// Whether it changes the settled robot (the steering angles and the
    /// engine settings that settle); the others change only the impact.
    /// Points are grouped by these. A placed robot also depends on the
    /// impact step (it is placed at that step), so a sweep over `dt_s`
    /// places once per value within a group: a placement, not a settle.
    #[must_use]
    pub const fn changes_settling(self) -> bool {
        matches!(
            self,
            Self::Subject
                | Self::Phi1
                | Self::Phi2
                | Self::Phi3
                | Self::StabilizationIterations
                | Self::WheelFriction
        )
    }

    /// A steering angle.
    #[must_use]
    pub const fn is_steering(self) -> bool {
        matches!(self, Self::Phi1 | Self::Phi2 | Self::Phi3)
    }

    /// An angle of the configuration or the approach (a heat-map axis
    /// before any other).
    #[must_use]
    pub const fn is_angle(self) -> bool {
        matches!(
            self,
            Self::Phi1 | Self::Phi2 | Self::Phi3 | Self::Direction | Self::Incidence
        )
    }

    /// A whole number (random samples draw integers for it).
    #[must_use]
    pub const fn is_whole(self) -> bool {
        matches!(self, Self::Subject | Self::StabilizationIterations)
    }

    /// Its value when the sweep file leaves it out: steering angles and
    /// direction 0°, head-on, 1 m/s, e = 0.8, the `[engine]` table's
    /// settings, the robot's bumper height.
    #[must_use]
    pub fn default_in(self, engine: &EngineSettings, robot: &RobotParams) -> f64 {
        match self {
            Self::Subject => subject_index(engine.subject.name().unwrap_or(KNOWN_SUBJECTS[0])),
            Self::Phi1 | Self::Phi2 | Self::Phi3 | Self::Direction | Self::Incidence => 0.0,
            Self::StabilizationIterations => engine.stabilization_iterations as f64,
            Self::WheelFriction => engine.wheel_friction,
            Self::ImpactStep => engine.dt_s,
            Self::Speed => 1.0,
            Self::Restitution => caster_registry::scene::DEFAULT_RESTITUTION,
            Self::BumperHeight => robot.bumper_contact_height_m(),
            Self::PlatformComHeight => robot.platform_height_m() + robot.platform_com_offset_m(),
        }
    }

    /// `Ok` if `v` is in its domain, else what was expected.
    ///
    /// # Errors
    /// The domain, in words.
    pub fn check(self, v: f64) -> Result<(), &'static str> {
        let (ok, expected) = match self {
            Self::Subject => (
                v >= 0.0 && v.fract() == 0.0 && v < KNOWN_SUBJECTS.len() as f64,
                "a subject of `caster subject list`",
            ),
            Self::Phi1 | Self::Phi2 | Self::Phi3 | Self::Direction => {
                (v.is_finite(), "finite numbers")
            }
            Self::Incidence => (
                v.is_finite() && v.abs() < 80.0,
                "an incidence in (-80, 80) degrees",
            ),
            Self::Speed => (v.is_finite() && v > 0.0, "numbers > 0"),
            Self::ImpactStep => (
                v > 0.0 && v <= caster_sim::settings::MAX_DT_S,
                "time steps in (0, 0.05] s",
            ),
            Self::Restitution => ((0.0..=1.0).contains(&v), "numbers in [0, 1]"),
            Self::BumperHeight | Self::PlatformComHeight => (
                v.is_finite() && v > 0.0 && v <= MAX_HEIGHT_M,
                "heights in (0, 1] m",
            ),
            Self::WheelFriction => (v.is_finite() && v >= 0.0, "numbers >= 0"),
            Self::StabilizationIterations => (
                v.is_finite()
                    && v >= 1.0
                    && v.fract() == 0.0
                    && v <= caster_sim::settings::MAX_SOLVER_ITERATIONS as f64,
                "whole numbers from 1 to 64",
            ),
        };
        if ok { Ok(()) } else { Err(expected) }
    }

    /// How the sweep file writes it, if it does (the subject axis, written
    /// by name, is resolved on its own: [`Axes::subject`]).
    #[must_use]
    pub fn spec(self, axes: &Axes) -> Option<&AxisSpec> {
        match self {
            Self::Subject => None,
            Self::Phi1 => axes.phi1_deg.as_ref(),
            Self::Phi2 => axes.phi2_deg.as_ref(),
            Self::Phi3 => axes.phi3_deg.as_ref(),
            Self::StabilizationIterations => axes.stabilization_iterations.as_ref(),
            Self::WheelFriction => axes.wheel_friction.as_ref(),
            Self::ImpactStep => axes.dt_s.as_ref(),
            Self::Direction => axes.direction_deg.as_ref(),
            Self::Incidence => axes.incidence_deg.as_ref(),
            Self::Speed => axes.speed_m_per_s.as_ref(),
            Self::Restitution => axes.restitution.as_ref(),
            Self::BumperHeight => axes.bumper_height_m.as_ref(),
            Self::PlatformComHeight => axes.platform_com_height_m.as_ref(),
        }
    }

    /// Its value at a point.
    #[must_use]
    pub fn of(self, p: &Point) -> f64 {
        match self {
            Self::Subject => subject_index(p.subject),
            Self::Phi1 => p.phi_deg[0],
            Self::Phi2 => p.phi_deg[1],
            Self::Phi3 => p.phi_deg[2],
            Self::StabilizationIterations => p.stabilization_iterations as f64,
            Self::WheelFriction => p.wheel_friction,
            Self::ImpactStep => p.dt_s,
            Self::Direction => p.direction_deg,
            Self::Incidence => p.incidence_deg,
            Self::Speed => p.speed_m_per_s,
            Self::Restitution => p.restitution,
            Self::BumperHeight => p.bumper_height_m,
            Self::PlatformComHeight => p.platform_com_height_m,
        }
    }

    /// `settings` with this input (an engine setting) set to `v`.
    #[must_use]
    pub fn set_in(self, settings: EngineSettings, v: f64) -> EngineSettings {
        let mut s = settings;
        match self {
            // checked whole and in 1..=MAX_SOLVER_ITERATIONS before it is used
            Self::StabilizationIterations => s.stabilization_iterations = v as usize,
            Self::WheelFriction => s.wheel_friction = v,
            Self::ImpactStep => s.dt_s = v,
            _ => {}
        }
        s
    }
}

/// A known subject's position in [`KNOWN_SUBJECTS`], as an axis value
/// (the multibody's, 0, for a name outside it: every name here comes from
/// the registry).
#[must_use]
pub fn subject_index(name: &str) -> f64 {
    KNOWN_SUBJECTS.iter().position(|s| *s == name).unwrap_or(0) as f64
}

/// The subject at axis value `v` ([`Input::check`]ed: a whole index).
#[must_use]
pub fn subject_at(v: f64) -> &'static str {
    // checked whole and below KNOWN_SUBJECTS.len() when the file was read
    KNOWN_SUBJECTS
        .get(v as usize)
        .copied()
        .unwrap_or(KNOWN_SUBJECTS[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_order_of_all_is_the_index_order() {
        for (k, input) in Input::ALL.iter().enumerate() {
            assert_eq!(input.index(), k);
        }
    }

    #[test]
    fn settling_inputs_come_first_so_a_group_of_consecutive_points_shares_a_robot() {
        let first_impact_only = Input::ALL
            .iter()
            .position(|i| !i.changes_settling())
            .unwrap_or(Input::ALL.len());
        assert!(
            Input::ALL[first_impact_only..]
                .iter()
                .all(|i| !i.changes_settling())
        );
        assert_eq!(first_impact_only, 6);
    }
}
