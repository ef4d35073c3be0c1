//! Where a recording goes, and whether it can get there: the viewer is
//! checked before anything is recorded (`--connect`, `--spawn`), and the
//! time limits that keep a missing or stalled viewer from stopping a run.

use std::path::PathBuf;

use crate::ViewerError;

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Sink {
    /// Write a `.rrd` file.
    File(PathBuf),
    /// Stream to a running viewer (default URL when `None`).
    Connect(Option<String>),
    /// Start a viewer (`rerun` on PATH) and stream to it.
    Spawn,
}

/// How long a viewer may take to connect when `--connect` checks it is
/// there before anything is recorded.
pub const CONNECT_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(2);

/// How long the end of a recording may take to reach its sink: a viewer
/// that takes more has stopped reading (a local one takes milliseconds).
pub const FLUSH_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(10);

/// The URL `--connect` uses when none is given.
pub const DEFAULT_CONNECT_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// Whether a viewer listens at `url` (`rerun+http://HOST:PORT/…`): a TCP
/// connection within [`CONNECT_TIMEOUT`].
///
/// # Errors
/// [`ViewerError::NoViewer`] naming the address and the reason.
pub fn check_viewer(url: &str) -> Result<(), ViewerError> {
    use std::net::ToSocketAddrs;
    let no = |reason: String| ViewerError::NoViewer {
        url: url.to_owned(),
        reason,
    };
    let rest = url.split_once("://").map_or(url, |(_, r)| r);
    let host_port = rest.split('/').next().unwrap_or(rest);
    let addrs = host_port
        .to_socket_addrs()
        .map_err(|e| no(format!("not an address ({e})")))?;
    let mut last = String::from("no address");
    for addr in addrs {
        match std::net::TcpStream::connect_timeout(&addr, CONNECT_TIMEOUT) {
            Ok(_) => return Ok(()),
            Err(e) => last = e.to_string(),
        }
    }
    Err(no(last))
}

/// Whether an executable `name` is on `PATH`.
pub(crate) fn on_path(name: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| {
        std::env::split_paths(&paths).any(|dir| {
            let p = dir.join(name);
            p.is_file()
                && std::fs::metadata(&p).is_ok_and(|m| {
                    std::os::unix::fs::PermissionsExt::mode(&m.permissions()) & 0o111 != 0
                })
        })
    })
}
