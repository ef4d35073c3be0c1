//! Durations as step counts, written once for every crate that steps
//! the engine (the scene run, the reproduction, `SimRobot::run_for`).

/// The number of whole steps of `dt_s` that simulate `duration_s` (rounded
/// to the nearest; 0 for a non-positive or non-finite ratio).
#[must_use]
pub fn steps_in(duration_s: f64, dt_s: f64) -> u64 {
    // `as` saturates and maps NaN to 0: a huge ratio is a huge count, never UB.
    (duration_s / dt_s).round().max(0.0) as u64
}

/// The number of steps of `dt_s` needed to reach `limit_s` (rounded up).
#[must_use]
pub fn steps_within(limit_s: f64, dt_s: f64) -> u64 {
    (limit_s / dt_s).ceil().max(0.0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_duration_is_the_nearest_whole_number_of_steps() {
        assert_eq!(steps_in(0.3, 1e-3), 300);
        assert_eq!(steps_in(0.0, 1e-3), 0);
        assert_eq!(steps_in(-1.0, 1e-3), 0);
        assert_eq!(steps_in(f64::NAN, 1e-3), 0);
    }

    #[test]
    fn a_limit_is_reached_by_rounding_up() {
        assert_eq!(steps_within(0.2, 0.00025), 800);
        assert_eq!(steps_within(0.2001, 0.001), 201);
    }
}
