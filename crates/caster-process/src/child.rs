//! One adapter process: spawned, greeted, spoken to one request at a time
//! with a deadline on every reply, its stderr's last lines kept, killed and
//! reaped when dropped.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use crate::error::ProcessError;
use crate::wire::{Hello, PROTOCOL_VERSION, Request};

/// How long a reply may take by default (s). A step of the seven-body
/// robot takes well under a millisecond in every engine measured; ten
/// seconds leaves room for a loaded two-core machine and still ends a hung
/// child in bounded time.
pub const REPLY_TIMEOUT_S: f64 = 10.0;
/// How long the first reply (the handshake: the interpreter starting and
/// importing its engine) and a build may take by default (s).
pub const START_TIMEOUT_S: f64 = 60.0;
/// Lines of the child's stderr kept for error messages.
pub const STDERR_LINES: usize = 12;
/// How long the stderr reader may take to collect a failing child's last
/// lines before they are put in the error (asked for only on an error).
const STDERR_SETTLE: Duration = Duration::from_millis(20);
/// How long the stderr reader may take to reach the end of an exited
/// child's stderr, so that all of its last lines are in the error: the
/// 20 ms settle alone missed them on a loaded machine (the crashing
/// adapter's test, run beside the whole suite). A child that left its
/// stderr open to a process of its own is waited for no longer than this.
const STDERR_EOF_WAIT: Duration = Duration::from_secs(2);
/// How long `bye` may take to be answered before the child is killed: a
/// child that is closing has nothing left to do.
const BYE_TIMEOUT: Duration = Duration::from_millis(200);
/// How long a child that was told `bye` or lost its stdin may take to exit
/// before it is killed.
const EXIT_GRACE: Duration = Duration::from_millis(500);

/// How to start an adapter and how long to wait for it.
#[derive(Debug, Clone, PartialEq)]
pub struct AdapterCommand {
    /// The program.
    pub program: PathBuf,
    /// Its arguments.
    pub args: Vec<String>,
    /// Deadline of every reply but the handshake's and a build's.
    pub reply_timeout: Duration,
    /// Deadline of the handshake and of a build.
    pub start_timeout: Duration,
    /// Offer packed readings in the handshake (`crate::packed`; the
    /// adapter may decline). On unless a test compares the two forms.
    pub packed_readings: bool,
}

impl AdapterCommand {
    /// `program args…` with the default deadlines.
    #[must_use]
    pub fn new(program: impl Into<PathBuf>, args: &[&str]) -> Self {
        Self {
            program: program.into(),
            args: args.iter().map(|s| (*s).to_owned()).collect(),
            reply_timeout: Duration::from_secs_f64(REPLY_TIMEOUT_S),
            start_timeout: Duration::from_secs_f64(START_TIMEOUT_S),
            packed_readings: true,
        }
    }

    /// The same command with both deadlines set to `timeout`.
    #[must_use]
    pub fn with_timeout(mut self, timeout: Duration) -> Self {
        self.reply_timeout = timeout;
        self.start_timeout = timeout;
        self
    }

    /// The same command, offering packed readings or not.
    #[must_use]
    pub fn with_packed_readings(mut self, packed: bool) -> Self {
        self.packed_readings = packed;
        self
    }

    /// The command line, for messages and as the pool's key.
    #[must_use]
    pub fn display(&self) -> String {
        let mut s = self.program.display().to_string();
        for a in &self.args {
            s.push(' ');
            s.push_str(a);
        }
        s
    }
}

/// A request sent whose reply is still to be read.
#[derive(Debug, Clone, Copy)]
struct Pending {
    id: u64,
    op: &'static str,
    /// How long its reply may take from `sent`.
    timeout: Duration,
    sent: Instant,
}

/// A running adapter that has answered the handshake.
#[derive(Debug)]
pub struct Connection {
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<std::io::Result<String>>,
    stderr: Arc<Mutex<VecDeque<String>>>,
    /// Set by the stderr reader when the child's stderr has ended.
    stderr_ended: Arc<AtomicBool>,
    next_id: u64,
    /// Requests sent whose replies are still to be read, oldest first.
    pending: VecDeque<Pending>,
    hello: Hello,
    command: AdapterCommand,
}

impl Connection {
    /// Start `command` and greet it.
    ///
    /// # Errors
    /// It cannot be started, or its handshake fails (any [`ProcessError`]).
    pub fn start(command: &AdapterCommand) -> Result<Self, ProcessError> {
        let mut child = Command::new(&command.program)
            .args(&command.args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| ProcessError::Spawn {
                command: command.display(),
                reason: e.to_string(),
            })?;
        let stdin = child.stdin.take();
        let lines = child.stdout.take().map_or_else(
            || mpsc::channel().1,
            |out| {
                let (tx, rx) = mpsc::channel();
                std::thread::spawn(move || {
                    for line in BufReader::new(out).lines() {
                        if tx.send(line).is_err() {
                            break;
                        }
                    }
                });
                rx
            },
        );
        let stderr = Arc::new(Mutex::new(VecDeque::new()));
        let stderr_ended = Arc::new(AtomicBool::new(false));
        if let Some(err) = child.stderr.take() {
            let (tail, ended) = (Arc::clone(&stderr), Arc::clone(&stderr_ended));
            std::thread::spawn(move || {
                keep_tail(err, &tail);
                ended.store(true, Ordering::Release);
            });
        } else {
            stderr_ended.store(true, Ordering::Release);
        }
        let mut conn = Self {
            child,
            stdin,
            lines,
            stderr,
            stderr_ended,
            next_id: 0,
            pending: VecDeque::new(),
            hello: Hello::default(),
            command: command.clone(),
        };
        conn.hello = conn.handshake()?;
        Ok(conn)
    }

    fn handshake(&mut self) -> Result<Hello, ProcessError> {
        let reply = self.request(
            &Request::Hello {
                protocol: PROTOCOL_VERSION,
                packed_readings: self.command.packed_readings,
            },
            self.command.start_timeout,
        )?;
        let hello: Hello = crate::error::field(&reply, None, "hello", "the handshake")?;
        if hello.protocol != PROTOCOL_VERSION {
            return Err(ProcessError::Version {
                expected: PROTOCOL_VERSION,
                got: hello.protocol,
            });
        }
        Ok(hello)
    }

    /// What the adapter said in the handshake.
    #[must_use]
    pub fn hello(&self) -> &Hello {
        &self.hello
    }

    /// The command it was started with.
    #[must_use]
    pub fn command(&self) -> &AdapterCommand {
        &self.command
    }

    /// Send `request` and wait up to `timeout` for its reply: the reply
    /// object when `ok` is true. Replies to requests sent with
    /// [`Self::defer`] are read first, in order.
    ///
    /// # Errors
    /// Every failure of the protocol ([`ProcessError`]), a deferred
    /// request's included (it names that request); after any but
    /// [`ProcessError::Refused`] the connection must not be used again.
    pub fn request(
        &mut self,
        request: &Request,
        timeout: Duration,
    ) -> Result<serde_json::Value, ProcessError> {
        let mut replies = self.request_all(request, timeout)?;
        replies
            .pop()
            .map(|(_, reply)| reply)
            .ok_or(ProcessError::BadReply {
                op: request.op(),
                detail: "no reply".to_owned(),
            })
    }

    /// [`Self::request`], returning the deferred requests' replies too,
    /// each with its request's `op`, in the order sent, this request's last.
    ///
    /// # Errors
    /// As [`Self::request`].
    pub fn request_all(
        &mut self,
        request: &Request,
        timeout: Duration,
    ) -> Result<Vec<(&'static str, serde_json::Value)>, ProcessError> {
        self.send(request, timeout)?;
        let started = Instant::now();
        let mut replies = Vec::with_capacity(self.pending.len());
        while let Some(pending) = self.pending.pop_front() {
            replies.push((pending.op, self.receive(&pending)?));
        }
        let engine_s = replies.iter().try_fold(0.0, |sum, (_, r)| {
            r.get("engine_s")
                .and_then(serde_json::Value::as_f64)
                .map(|e| sum + e)
        });
        crate::stats::add(started.elapsed().as_secs_f64(), replies.len(), engine_s);
        Ok(replies)
    }

    /// Send `request` without waiting for its reply (pipelining): the
    /// adapter answers requests in order, so the reply is read, and any
    /// failure it reports returned, by the next [`Self::request`]. For a
    /// request whose reply the caller does not need before its next one.
    ///
    /// # Errors
    /// The request could not be written (the child has exited).
    pub fn defer(&mut self, request: &Request) -> Result<(), ProcessError> {
        let timeout = self.timeout_for(request);
        self.send(request, timeout)
    }

    /// Read every reply still due (of requests sent with [`Self::defer`]),
    /// so that the connection can serve another robot.
    ///
    /// # Errors
    /// As [`Self::request`]: the first failure among them.
    pub fn finish_pending(&mut self) -> Result<(), ProcessError> {
        while let Some(pending) = self.pending.pop_front() {
            self.receive(&pending)?;
        }
        Ok(())
    }

    /// Write `request` and remember that its reply is due.
    fn send(&mut self, request: &Request, timeout: Duration) -> Result<(), ProcessError> {
        let op = request.op();
        self.next_id += 1;
        let id = self.next_id;
        let mut line = serde_json::to_string(&Envelope { id, request }).map_err(|e| {
            ProcessError::BadReply {
                op,
                detail: format!("the request could not be written: {e}"),
            }
        })?;
        line.push('\n');
        let written = self
            .stdin
            .as_mut()
            .map(|w| w.write_all(line.as_bytes()).and_then(|()| w.flush()));
        if !matches!(written, Some(Ok(()))) {
            // The child stopped before answering the oldest request due.
            let unanswered = self.pending.front().map_or(op, |p| p.op);
            self.pending.clear();
            return Err(self.exited(unanswered));
        }
        self.pending.push_back(Pending {
            id,
            op,
            timeout,
            sent: Instant::now(),
        });
        Ok(())
    }

    /// Read the reply of `pending` (its deadline counted from its sending).
    fn receive(&mut self, pending: &Pending) -> Result<serde_json::Value, ProcessError> {
        let Pending {
            id,
            op,
            timeout,
            sent,
        } = *pending;
        let left = timeout.saturating_sub(sent.elapsed());
        let text = match self.lines.recv_timeout(left) {
            Ok(Ok(text)) => text,
            Ok(Err(_)) | Err(RecvTimeoutError::Disconnected) => {
                self.pending.clear();
                return Err(self.exited(op));
            }
            Err(RecvTimeoutError::Timeout) => {
                self.pending.clear();
                return Err(ProcessError::Timeout {
                    op,
                    after_s: timeout.as_secs_f64(),
                    stderr: self.stderr_tail(),
                });
            }
        };
        let reply = crate::error::parse_reply(&text, id, op, &|| self.stderr_tail());
        // A refusal is a reply like any other: the replies of the requests
        // sent after it are still due and stay pending, to be read in
        // order (a child back in the pool must not hand one of them to the
        // next robot). Anything else leaves the stream out of step, and
        // the child is not used again.
        if matches!(&reply, Err(e) if !matches!(e, ProcessError::Refused { .. })) {
            self.pending.clear();
        }
        reply
    }

    #[must_use]
    pub fn timeout_for(&self, request: &Request) -> Duration {
        match request {
            Request::Hello { .. } | Request::Build(_) | Request::Rest => self.command.start_timeout,
            _ => self.command.reply_timeout,
        }
    }

    /// The error for a child that stopped answering: its exit status once
    /// it has one (waiting briefly), and its stderr.
    fn exited(&mut self, op: &'static str) -> ProcessError {
        let status = wait_briefly(&mut self.child);
        if status.is_some() {
            self.wait_for_stderr_end();
        }
        let status = status.map_or_else(|| "still running".to_owned(), |s| s.to_string());
        ProcessError::Exited {
            op,
            status,
            stderr: self.stderr_tail(),
        }
    }

    /// Wait, up to [`STDERR_EOF_WAIT`], for the reader to take the rest of
    /// an exited child's stderr.
    fn wait_for_stderr_end(&self) {
        let start = Instant::now();
        while !self.stderr_ended.load(Ordering::Acquire) && start.elapsed() < STDERR_EOF_WAIT {
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    /// The last lines the child wrote to stderr, joined.
    #[must_use]
    pub fn stderr_tail(&self) -> String {
        // Give the reader thread a moment to take what a dying child wrote.
        std::thread::sleep(STDERR_SETTLE);
        let lines = self.stderr.lock().unwrap_or_else(PoisonError::into_inner);
        lines.iter().cloned().collect::<Vec<_>>().join("\n")
    }

    /// Say `bye`, give the child a moment to exit, then kill and reap it.
    pub fn close(mut self) {
        let _ = self.request(&Request::Bye, BYE_TIMEOUT);
    }
}

impl Drop for Connection {
    fn drop(&mut self) {
        drop(self.stdin.take());
        if wait_briefly(&mut self.child).is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// The child's exit status if it exits within [`EXIT_GRACE`].
fn wait_briefly(child: &mut Child) -> Option<std::process::ExitStatus> {
    let step = Duration::from_millis(10);
    let mut waited = Duration::ZERO;
    loop {
        if let Ok(Some(status)) = child.try_wait() {
            return Some(status);
        }
        if waited >= EXIT_GRACE {
            return None;
        }
        std::thread::sleep(step);
        waited += step;
    }
}

/// Keep the last [`STDERR_LINES`] lines of a stream.
pub(crate) fn keep_tail(stream: impl std::io::Read, tail: &Mutex<VecDeque<String>>) {
    for line in BufReader::new(stream).lines() {
        let Ok(line) = line else { break };
        let mut t = tail.lock().unwrap_or_else(PoisonError::into_inner);
        if t.len() == STDERR_LINES {
            t.pop_front();
        }
        t.push_back(line);
    }
}

/// A request with its id, as written.
#[derive(serde::Serialize)]
struct Envelope<'a> {
    id: u64,
    #[serde(flatten)]
    request: &'a Request,
}
