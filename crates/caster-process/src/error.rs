//! Every way a child-process subject can fail, each with what the harness
//! saw and the child's last stderr lines.

use serde::de::DeserializeOwned;

/// Why a request to an adapter did not get a usable reply.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProcessError {
    /// The program could not be started.
    #[error("the adapter `{command}` could not be started: {reason}")]
    Spawn {
        /// The command line.
        command: String,
        /// The operating system's reason.
        reason: String,
    },
    /// No reply within the deadline (the child is killed).
    #[error("the adapter did not answer `{op}` within {after_s} s{}", stderr_note(.stderr))]
    Timeout {
        /// The request.
        op: &'static str,
        /// The deadline (s).
        after_s: f64,
        /// Its last stderr lines.
        stderr: String,
    },
    /// The child closed its stdout or exited.
    #[error("the adapter exited during `{op}` (status: {status}){}", stderr_note(.stderr))]
    Exited {
        /// The request.
        op: &'static str,
        /// Its exit status, or "still running".
        status: String,
        /// Its last stderr lines.
        stderr: String,
    },
    /// A reply line that is not a JSON object of this protocol.
    #[error("the adapter answered `{op}` with a line that is not a protocol reply ({why}): {line}{}", stderr_note(.stderr))]
    Garbage {
        /// The request.
        op: &'static str,
        /// What is wrong with it.
        why: String,
        /// The line (cut to 200 characters).
        line: String,
        /// Its last stderr lines.
        stderr: String,
    },
    /// A number that is not finite, in a reply or in the engine's state.
    #[error("the adapter reported a non-finite number (NaN or infinity) in `{op}`{}", stderr_note(.stderr))]
    NonFinite {
        /// The request.
        op: &'static str,
        /// Its last stderr lines.
        stderr: String,
    },
    /// The handshake answered another protocol version.
    #[error("the adapter speaks protocol version {got}; this harness speaks {expected}")]
    Version {
        /// This harness's.
        expected: u32,
        /// The adapter's.
        got: u32,
    },
    /// The adapter refused the request (`ok: false`) with its reason.
    #[error("the adapter refused `{op}`: {message}")]
    Refused {
        /// The request.
        op: &'static str,
        /// Its message.
        message: String,
    },
    /// A settings profile sets an option the adapter does not know (its
    /// `hello` lists every option it takes).
    #[error("{engine} has no option `{option}` (its adapter takes: {known})")]
    UnknownOption {
        /// The engine and version.
        engine: String,
        /// The option.
        option: String,
        /// The options it takes, comma-separated.
        known: String,
    },
    /// A reply without a field it must have, or with the wrong type.
    #[error("the adapter's reply to `{op}` is malformed: {detail}")]
    BadReply {
        /// The request.
        op: &'static str,
        /// What is missing or wrong.
        detail: String,
    },
}

impl ProcessError {
    /// Whether the connection may still be used (only a refusal leaves it so).
    #[must_use]
    pub fn leaves_child_usable(&self) -> bool {
        matches!(self, Self::Refused { .. })
    }
}

fn stderr_note(stderr: &str) -> String {
    if stderr.is_empty() {
        String::new()
    } else {
        format!("; its last stderr lines:\n{stderr}")
    }
}

/// The reply object of a line answering request `id` (`stderr` gives the
/// child's last stderr lines, asked for only when there is an error).
pub(crate) fn parse_reply(
    text: &str,
    id: u64,
    op: &'static str,
    stderr: &dyn Fn() -> String,
) -> Result<serde_json::Value, ProcessError> {
    let garbage = |why: String| ProcessError::Garbage {
        op,
        why,
        line: text.chars().take(200).collect(),
        stderr: stderr(),
    };
    let value: serde_json::Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(_) if has_non_finite_token(text) => {
            return Err(ProcessError::NonFinite {
                op,
                stderr: stderr(),
            });
        }
        Err(e) => return Err(garbage(format!("not JSON: {e}"))),
    };
    let Some(object) = value.as_object() else {
        return Err(garbage("not a JSON object".to_owned()));
    };
    if object.get("id").and_then(serde_json::Value::as_u64) != Some(id) {
        return Err(garbage(format!("its id is not {id}")));
    }
    match object.get("ok").and_then(serde_json::Value::as_bool) {
        Some(true) => Ok(value),
        Some(false) => Err(ProcessError::Refused {
            op,
            message: object
                .get("error")
                .and_then(serde_json::Value::as_str)
                .unwrap_or("no reason given")
                .to_owned(),
        }),
        None => Err(garbage("no boolean `ok`".to_owned())),
    }
}

/// Whether a line that failed to parse has a NaN or infinity where a
/// number would be (Python's `json.dumps` writes `NaN` and `Infinity`).
fn has_non_finite_token(text: &str) -> bool {
    text.split(|c: char| !c.is_ascii_alphabetic())
        .any(|w| matches!(w, "NaN" | "Infinity" | "nan" | "inf"))
}

/// Field `key` of a reply (the whole reply when `None`) as a `T`.
pub(crate) fn field<T: DeserializeOwned>(
    reply: &serde_json::Value,
    key: Option<&str>,
    op: &'static str,
    what: &str,
) -> Result<T, ProcessError> {
    let value = match key {
        Some(k) => reply
            .get(k)
            .cloned()
            .ok_or_else(|| ProcessError::BadReply {
                op,
                detail: format!("no `{k}` ({what})"),
            })?,
        None => reply.clone(),
    };
    serde_json::from_value(value).map_err(|e| ProcessError::BadReply {
        op,
        detail: format!("{what}: {e}"),
    })
}
