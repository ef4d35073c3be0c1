//! The adapter's side of the remote wire: instances of one subject type,
//! each call made on the instance it names.

use super::{Answer, Call, OwnedBuildSpec, RemoteError, Reply, Request, view_of};
use crate::subject::DrawnSubject;
use std::io::{BufRead, Write};

/// The instances of subject `S` an adapter holds (a dropped one leaves
/// its number unused).
#[derive(Debug)]
pub struct Server<S> {
    instances: Vec<Option<S>>,
    engine_version: String,
}

impl<S: DrawnSubject> Server<S> {
    /// A server with no instance, answering `hello` with `engine_version`.
    #[must_use]
    pub fn new(engine_version: &str) -> Self {
        Self {
            instances: Vec::new(),
            engine_version: engine_version.to_owned(),
        }
    }

    fn add(&mut self, s: S) -> Answer {
        let view = Some(Box::new(view_of(&s)));
        self.instances.push(Some(s));
        Answer {
            instance: u32::try_from(self.instances.len() - 1).ok(),
            view,
            ..Answer::default()
        }
    }

    fn instance(&mut self, k: u32) -> Result<&mut S, RemoteError> {
        usize::try_from(k)
            .ok()
            .and_then(|k| self.instances.get_mut(k))
            .and_then(Option::as_mut)
            .ok_or_else(|| RemoteError::Other(format!("remote subject: no instance {k}")))
    }

    fn hello(&self, subject: &str, version: u32) -> Reply {
        if subject != S::NAME {
            return Err(RemoteError::Other(format!(
                "this adapter runs `{}`, not `{subject}`",
                S::NAME
            )));
        }
        if version != super::REMOTE_VERSION {
            return Err(RemoteError::Other(format!(
                "remote wire version {version} asked, this adapter speaks {}",
                super::REMOTE_VERSION
            )));
        }
        Ok(Answer {
            engine_version: Some(self.engine_version.clone()),
            ..Answer::default()
        })
    }

    fn build(&mut self, spec: &OwnedBuildSpec) -> Reply {
        let s = S::build(&spec.spec()).map_err(|e| RemoteError::from(&e))?;
        Ok(self.add(s))
    }

    /// The reply to one request.
    pub fn answer(&mut self, request: Request) -> Reply {
        let k = request.instance;
        match request.call {
            Call::Hello { subject, version } => self.hello(&subject, version),
            Call::Build(spec) => self.build(&spec),
            Call::Clone => {
                let copy = self.instance(k)?.clone();
                Ok(self.add(copy))
            }
            Call::Drop => {
                self.instance(k)?;
                self.instances[k as usize] = None;
                Ok(Answer::default())
            }
            call => {
                let s = self.instance(k)?;
                let rest = Self::call(s, call)?;
                Ok(Answer {
                    view: Some(Box::new(view_of(s))),
                    rest,
                    ..Answer::default()
                })
            }
        }
    }

    /// A call on an instance; `place_at_rest` gives its record.
    fn call(s: &mut S, call: Call) -> Result<Option<crate::RestRecord>, RemoteError> {
        let failed = |e: crate::SimError| RemoteError::from(&e);
        match call {
            Call::Step => s.step().map_err(failed)?,
            Call::PlaceAtRest => return s.place_at_rest().map(Some).map_err(failed),
            Call::Stop => s.stop(),
            Call::SetDt { dt_s } => s.set_dt(dt_s).map_err(failed)?,
            Call::SetBumperRestitution {
                restitution,
                combine,
            } => s.set_bumper_restitution(restitution, combine),
            Call::AddWall {
                point_m,
                normal_in_world,
                material,
            } => s.add_wall(point_m, normal_in_world, &material.into()),
            Call::SetTwist { twist_in_body } => s.set_twist(&twist_in_body),
            Call::PushPlatform {
                impulse_in_world,
                point_in_world,
            } => s.push_platform(impulse_in_world, point_in_world),
            Call::Hello { .. } | Call::Build(_) | Call::Clone | Call::Drop => {
                return Err(RemoteError::Other("not an instance call".to_owned()));
            }
        }
        Ok(None)
    }
}

/// Serve subject `S` on `input`/`output` until `input` ends: one
/// [`Request`] a line in, one [`Reply`] a line out.
///
/// # Errors
/// Reading or writing failed.
pub fn serve<S: DrawnSubject>(
    engine_version: &str,
    input: impl BufRead,
    mut output: impl Write,
) -> std::io::Result<()> {
    let mut server = Server::<S>::new(engine_version);
    for line in input.lines() {
        let line = line?;
        let reply: Reply = match serde_json::from_str::<Request>(&line) {
            Ok(request) => server.answer(request),
            Err(e) => Err(RemoteError::Other(format!("bad request: {e}"))),
        };
        serde_json::to_writer(&mut output, &reply)?;
        output.write_all(b"\n")?;
        output.flush()?;
    }
    Ok(())
}
