//! Where a child-process subject's time goes: every wait for a reply, and
//! the time the adapter says its engine spent on the request waited for
//! (the optional `engine_s` of a reply). Wall-clock figures for the
//! overhead measurement (`examples/protocol_overhead.rs` of
//! `caster-harness`, `docs/performance.md`); never in a report.
//!
//! A request sent ahead ([`crate::Connection::defer`]) is read with the
//! next request's reply. A wait counts from writing the request waited for
//! to reading its reply, the deferred replies before it included, and the
//! engine time of every reply it read is subtracted from it: the harness
//! sends the next request microseconds after a deferred one (`set_dt` then
//! `record`, `wall` then `set_velocity`, `push` then `step`), so the
//! adapter works on the deferred one during that wait.

use std::sync::{Mutex, PoisonError};

/// Time spent on requests since the last [`take`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Replies read (deferred requests' included).
    pub requests: u64,
    /// Waits for a reply: the round trips the harness paid.
    pub round_trips: u64,
    /// The waits' total (s).
    pub round_trip_s: f64,
    /// The time the adapters reported their engines spent on the replies
    /// read (s).
    pub engine_s: f64,
    /// Waits whose reply reported no `engine_s`.
    pub without_engine_time: u64,
}

impl Stats {
    /// The waits beyond the engine's own time: the pipe, the JSON both
    /// ways and the adapter's language (s).
    #[must_use]
    pub fn overhead_s(&self) -> f64 {
        self.round_trip_s - self.engine_s
    }
}

static TOTAL: Mutex<Stats> = Mutex::new(Stats {
    requests: 0,
    round_trips: 0,
    round_trip_s: 0.0,
    engine_s: 0.0,
    without_engine_time: 0,
});

/// One wait of `wait_s` that read `replies` replies, whose engine times
/// sum to `engine_s` (`None` if one reported none).
pub(crate) fn add(wait_s: f64, replies: usize, engine_s: Option<f64>) {
    let mut t = TOTAL.lock().unwrap_or_else(PoisonError::into_inner);
    t.requests += replies as u64;
    t.round_trips += 1;
    t.round_trip_s += wait_s;
    match engine_s {
        Some(e) => t.engine_s += e,
        None => t.without_engine_time += 1,
    }
}

/// The time spent since the last call, and start counting again.
pub fn take() -> Stats {
    std::mem::take(&mut *TOTAL.lock().unwrap_or_else(PoisonError::into_inner))
}
