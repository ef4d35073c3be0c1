//! The robot's link to its adapter: connecting (the build sent ahead),
//! requests and the replies' readings, requests sent ahead
//! ([`crate::Connection::defer`]), the engine record and the saved state.

use std::sync::PoisonError;

use super::ProcessRobot;
use crate::child::Connection;
use crate::error::{ProcessError, field};
use crate::wire::Request;
use crate::{packed, pool};

impl ProcessRobot {
    /// A child with the robot built (and a clone's state restored): the
    /// requests are sent ahead, and their replies read with the next one's.
    pub(super) fn connect(&mut self) -> Result<(), ProcessError> {
        let mut conn = pool::take(&self.command)?;
        check_options(conn.hello(), &self.build.options)?;
        let mut build = (*self.build).clone();
        if !wants_mjcf(conn.hello())? {
            build.mjcf = None;
        }
        conn.defer(&Request::Build(Box::new(build)))?;
        if let Some(state) = self.restore.take() {
            conn.defer(&Request::Restore { state })?;
        }
        self.hello = conn.hello().clone();
        *self.conn.get_mut().unwrap_or_else(PoisonError::into_inner) = Some(conn);
        if !self.walls.is_empty() {
            self.send_wall()?;
        }
        Ok(())
    }

    /// Keep a reply's readings, packed or not, if it has any.
    pub(super) fn take_readings(
        &mut self,
        reply: &serde_json::Value,
        op: &'static str,
    ) -> Result<(), ProcessError> {
        let (bodies, chains) = (self.build.bodies.len(), self.build.steering_joints.len());
        match packed::readings_of(reply, op, bodies, chains)? {
            Some(r) => self.readings = r,
            // Every later request reads the robot `build` made.
            None if op == "build" => {
                return Err(ProcessError::BadReply {
                    op,
                    detail: "no `readings` (the readings)".to_owned(),
                });
            }
            None => {}
        }
        Ok(())
    }

    /// The connection's slot, connected first if it was not.
    fn connected(&mut self) -> Result<&mut Option<Connection>, ProcessError> {
        if self
            .conn
            .get_mut()
            .unwrap_or_else(PoisonError::into_inner)
            .is_none()
        {
            self.connect()?;
        }
        Ok(self.conn.get_mut().unwrap_or_else(PoisonError::into_inner))
    }

    /// Send `request` (connecting first if needed) and take its readings.
    pub(super) fn call(&mut self, request: &Request) -> Result<serde_json::Value, ProcessError> {
        let slot = self.connected()?;
        let Some(conn) = slot.as_mut() else {
            return Err(ProcessError::BadReply {
                op: request.op(),
                detail: "no adapter connected".to_owned(),
            });
        };
        let result = conn.request_all(request, conn.timeout_for(request));
        match result {
            Ok(replies) => {
                let mut last = serde_json::Value::Null;
                for (op, reply) in replies {
                    self.take_readings(&reply, op)?;
                    last = reply;
                }
                Ok(last)
            }
            Err(e) => {
                if !e.leaves_child_usable() {
                    // Dropped: killed and reaped, never reused.
                    slot.take();
                }
                Err(e)
            }
        }
    }

    /// Send a request whose reply the caller does not need before its
    /// next request without waiting for it: its reply, readings and
    /// failure included, comes with the next request's, which saves a
    /// round trip. For `set_dt`, `wall` and `push`, which reply nothing but
    /// success (readings an older adapter sends with `wall` are those
    /// before it: the robot did not move).
    pub(super) fn defer(&mut self, request: &Request) -> Result<(), ProcessError> {
        debug_assert!(matches!(
            request,
            Request::SetDt { .. } | Request::Push { .. } | Request::Wall { .. }
        ));
        let slot = self.connected()?;
        let result = slot.as_mut().map_or(Ok(()), |conn| conn.defer(request));
        if result.is_err() {
            slot.take();
        }
        result
    }

    /// The adapter's `record`: every setting in force.
    pub(super) fn fetch_record(&mut self) -> Result<serde_json::Value, ProcessError> {
        let reply = self.call(&Request::Record)?;
        field(&reply, Some("record"), "record", "the engine record")
    }

    /// The state as the adapter saves it (for a copy to return to).
    pub(super) fn saved(&self) -> Result<serde_json::Value, ProcessError> {
        let mut slot = self.conn.lock().unwrap_or_else(PoisonError::into_inner);
        let Some(conn) = slot.as_mut() else {
            return self.restore.clone().ok_or(ProcessError::BadReply {
                op: "save",
                detail: "no adapter connected and no saved state".to_owned(),
            });
        };
        let reply = conn.request(&Request::Save, conn.timeout_for(&Request::Save));
        if reply.as_ref().is_err_and(|e| !e.leaves_child_usable()) {
            slot.take();
        }
        field(&reply?, Some("state"), "save", "the saved state")
    }
}

/// Whether the adapter reads the MJCF too; a description the harness does
/// not write is refused by name.
fn wants_mjcf(hello: &crate::wire::Hello) -> Result<bool, ProcessError> {
    if let Some(other) = hello
        .descriptions
        .iter()
        .find(|d| !crate::wire::DESCRIPTIONS.contains(&d.as_str()))
    {
        return Err(ProcessError::BadReply {
            op: "hello",
            detail: format!(
                "`descriptions` lists `{other}`; the harness writes {} besides the URDF",
                crate::wire::DESCRIPTIONS.join(", ")
            ),
        });
    }
    Ok(hello.descriptions.iter().any(|d| d == "mjcf"))
}

/// Every option the profile sets is one the adapter said it takes.
fn check_options(
    hello: &crate::wire::Hello,
    options: &caster_subject::EngineOptions,
) -> Result<(), ProcessError> {
    match options
        .iter()
        .find(|(k, _)| !hello.options.contains_key(*k))
    {
        None => Ok(()),
        Some((option, _)) => Err(ProcessError::UnknownOption {
            engine: format!("{} {}", hello.engine, hello.version),
            option: option.to_owned(),
            known: hello.options.keys().cloned().collect::<Vec<_>>().join(", "),
        }),
    }
}
