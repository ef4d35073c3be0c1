//! Idle adapters kept for reuse: a scene's robot that ended without a
//! protocol failure hands its child back, and the next scene on the same
//! command rebuilds its world in it (`build` resets the world) instead of
//! starting an interpreter and importing an engine again.

use std::sync::{Mutex, PoisonError};

use crate::child::{AdapterCommand, Connection};
use crate::error::ProcessError;

/// Idle children kept at most (two worker threads, and one spare each).
pub const POOL_CAPACITY: usize = 4;

static IDLE: Mutex<Vec<Connection>> = Mutex::new(Vec::new());

/// An idle child of `command`, or a new one.
///
/// # Errors
/// A new child could not be started or greeted.
pub fn take(command: &AdapterCommand) -> Result<Connection, ProcessError> {
    let reused = {
        let mut idle = IDLE.lock().unwrap_or_else(PoisonError::into_inner);
        idle.iter()
            .position(|c| c.command() == command)
            .map(|k| idle.swap_remove(k))
    };
    match reused {
        Some(c) => Ok(c),
        None => Connection::start(command),
    }
}

/// Keep a healthy child for reuse (or close it when the pool is full).
pub fn give_back(conn: Connection) {
    let mut idle = IDLE.lock().unwrap_or_else(PoisonError::into_inner);
    if idle.len() < POOL_CAPACITY {
        idle.push(conn);
    } else {
        drop(idle);
        conn.close();
    }
}

/// Close every idle child (`bye`, then reaped). Call before exiting; a
/// child left behind exits by itself when its stdin closes.
pub fn drain() {
    let idle = std::mem::take(&mut *IDLE.lock().unwrap_or_else(PoisonError::into_inner));
    for conn in idle {
        conn.close();
    }
}

/// Children idle now.
#[must_use]
pub fn idle() -> usize {
    IDLE.lock().unwrap_or_else(PoisonError::into_inner).len()
}
