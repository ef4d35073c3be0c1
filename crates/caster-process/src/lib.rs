//! The subject protocol, harness side (`docs/subject-protocol.md`): an
//! engine the harness cannot link runs as a child process, an *adapter*,
//! that speaks JSON lines over its stdin and stdout.
//!
//! - [`wire`]: the messages, version [`PROTOCOL_VERSION`].
//! - [`Connection`]: one child, spawned, greeted, every reply awaited with
//!   a deadline, its stderr's last lines kept for messages, killed and
//!   reaped when dropped; [`ProcessError`], every way it can fail.
//! - [`pool`]: idle children reused across scenes.
//! - [`ProcessRobot`]: the robot the adapter simulates, built from the
//!   exported URDF, driven and read as `caster-sim` drives and reads its own.
//! - [`remote`]: a subject whose every call a child process makes, the
//!   same subject's source built against another release of its engine.
//! - [`check`]: the conformance suite every adapter must pass.
//! - [`stats`]: where a child-process subject's time goes.
//!
//! The harness's engine boundary wraps a [`ProcessRobot`] as a subject
//! (`caster-harness`, `process.rs`); nothing here knows a scene.

pub mod check;
mod child;
mod error;
pub mod packed;
pub mod pool;
pub mod remote;
mod robot;
pub mod stats;
mod subject;
pub mod wire;

pub use child::{AdapterCommand, Connection, REPLY_TIMEOUT_S, START_TIMEOUT_S, STDERR_LINES};
pub use error::ProcessError;
pub use robot::{BODIES, ProcessRecord, ProcessRobot, readings_finite};
pub use subject::{Adapter, ProcessSubject, availability_of};
pub use wire::PROTOCOL_VERSION;
