//! Where a child-process subject's time goes: every reply's round trip as
//! the harness waits for it, and the time the adapter says its engine spent
//! on the request (the optional `engine_s` of a reply). Wall-clock figures
//! for the overhead measurement (`examples/protocol_overhead.rs` of
//! `caster-harness`, `docs/performance.md`); never in a report.

use std::sync::{Mutex, PoisonError};

/// Time spent on requests since the last [`take`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Requests answered.
    pub requests: u64,
    /// Their round trips, from writing the request to reading its reply (s).
    pub round_trip_s: f64,
    /// The time the adapters reported their engines spent on them (s).
    pub engine_s: f64,
    /// Requests whose reply reported no `engine_s`.
    pub without_engine_time: u64,
}

impl Stats {
    /// Round trip beyond the engine's own time: the pipe, the JSON both
    /// ways and the adapter's language (s).
    #[must_use]
    pub fn overhead_s(&self) -> f64 {
        self.round_trip_s - self.engine_s
    }
}

static TOTAL: Mutex<Stats> = Mutex::new(Stats {
    requests: 0,
    round_trip_s: 0.0,
    engine_s: 0.0,
    without_engine_time: 0,
});

pub(crate) fn add(round_trip_s: f64, engine_s: Option<f64>) {
    let mut t = TOTAL.lock().unwrap_or_else(PoisonError::into_inner);
    t.requests += 1;
    t.round_trip_s += round_trip_s;
    match engine_s {
        Some(e) => t.engine_s += e,
        None => t.without_engine_time += 1,
    }
}

/// The time spent since the last call, and start counting again.
pub fn take() -> Stats {
    std::mem::take(&mut *TOTAL.lock().unwrap_or_else(PoisonError::into_inner))
}
