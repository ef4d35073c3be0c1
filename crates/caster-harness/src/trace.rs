//! A scene run's time series, kept small: the wall impulse summed since
//! the robot was set rolling and the platform's twist, from a little
//! before the first contact to the end of the run, about
//! [`TRACE_POINTS`] points (`caster validate` writes them to
//! `traces.json`; the report site plots them scene by scene).

use caster_subject::Subject;
use serde::{Deserialize, Serialize};

use crate::observer::SceneObserver;
use crate::report::{Phase, StepRecord};

/// The points a trace is thinned to (one more when the last step falls
/// between two kept ones: it is always kept).
pub const TRACE_POINTS: usize = 160;
/// Steps kept before the first step with a wall impulse, so the approach
/// shows (s).
pub const TRACE_LEAD_S: f64 = 0.01;

/// One run's time series, every component as `f32` (the plots need four
/// digits; the file stays a tenth of `report.json`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Simulated time (s).
    pub time_s: Vec<f32>,
    /// The wall impulse summed since the robot was set rolling, the
    /// engine's and the harness's push (N·s).
    pub wall_impulse_n_s: Vec<f32>,
    /// The platform's twist `(v_x, v_y, ω)` at C, body frame (m/s, rad/s).
    pub twist_in_body: Vec<[f32; 3]>,
}

/// Collects a [`Trace`] from every step after the robot is at rest.
#[derive(Debug, Default)]
pub struct TraceObserver {
    time_s: Vec<f64>,
    summed_n_s: Vec<f64>,
    twist: Vec<[f64; 3]>,
    first_contact: Option<usize>,
}

impl<S: Subject> SceneObserver<S> for TraceObserver {
    fn step(&mut self, robot: &S, step: &StepRecord) {
        if step.phase == Phase::Settle {
            return;
        }
        let impulse = step.wall_normal_impulse_n_s + step.harness_push_n_s;
        let summed = self.summed_n_s.last().copied().unwrap_or(0.0) + impulse;
        if impulse != 0.0 && self.first_contact.is_none() {
            self.first_contact = Some(self.time_s.len());
        }
        self.time_s.push(step.time_s);
        self.summed_n_s.push(summed);
        self.twist.push(robot.state().twist_in_body);
    }
}

impl Trace {
    /// Whether its three series have one length (a trace read from a file
    /// may not).
    #[must_use]
    pub fn is_consistent(&self) -> bool {
        self.wall_impulse_n_s.len() == self.time_s.len()
            && self.twist_in_body.len() == self.time_s.len()
    }
}

impl TraceObserver {
    /// The trace: from [`TRACE_LEAD_S`] before the first contact (or the
    /// start) to the last step, evenly thinned to [`TRACE_POINTS`] (one
    /// more to keep the last step).
    #[must_use]
    pub fn trace(&self) -> Trace {
        let n = self.time_s.len();
        let start = self.first_contact.map_or(0, |k| {
            let from = self.time_s[k] - TRACE_LEAD_S;
            self.time_s[..k]
                .iter()
                .position(|t| *t >= from)
                .unwrap_or(k)
        });
        let kept = n - start;
        let every = kept.div_ceil(TRACE_POINTS).max(1);
        let mut picks: Vec<usize> = (start..n).step_by(every).collect();
        if n > 0 && picks.last() != Some(&(n - 1)) {
            picks.push(n - 1);
        }
        // Narrowing to f32 on purpose: see `Trace`.
        let f = |x: f64| x as f32;
        Trace {
            time_s: picks.iter().map(|&k| f(self.time_s[k])).collect(),
            wall_impulse_n_s: picks.iter().map(|&k| f(self.summed_n_s[k])).collect(),
            twist_in_body: picks.iter().map(|&k| self.twist[k].map(f)).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn observed(steps: usize, contact_at: usize) -> TraceObserver {
        let mut t = TraceObserver::default();
        for k in 0..steps {
            let time = k as f64 * 1e-3;
            let impulse = if k >= contact_at && k < contact_at + 3 {
                1.0
            } else {
                0.0
            };
            let summed = t.summed_n_s.last().copied().unwrap_or(0.0) + impulse;
            if impulse != 0.0 && t.first_contact.is_none() {
                t.first_contact = Some(k);
            }
            t.time_s.push(time);
            t.summed_n_s.push(summed);
            t.twist.push([time, 0.0, 0.0]);
        }
        t
    }

    /// The trace starts 10 ms before the contact, ends at the last step,
    /// keeps at most its points, and sums the wall impulse.
    #[test]
    fn the_trace_starts_before_the_contact_and_keeps_the_last_step() {
        let t = observed(5000, 2000).trace();
        assert!(t.time_s.len() <= TRACE_POINTS + 1, "{}", t.time_s.len());
        assert!((t.time_s[0] - 1.990).abs() < 1e-6, "{}", t.time_s[0]);
        assert_eq!(t.time_s.last().copied(), Some(4.999));
        assert_eq!(t.wall_impulse_n_s.last().copied(), Some(3.0));
        let short = observed(50, 10).trace();
        assert_eq!(short.time_s.len(), 50, "a short run is kept whole");
    }
}
