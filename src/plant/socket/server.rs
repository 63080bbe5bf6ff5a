//! The serving end of protocol 1: any [`Plant`] answered over a connection, so that a plant of
//! this tool (MuJoCo, the analytic arm) can stand in another process, as the reference server
//! `examples/socket_plant.rs` does.

use std::io::{self, BufRead, BufReader, Write};
use std::net::TcpListener;
use std::os::unix::fs::FileTypeExt;
use std::os::unix::net::UnixListener;

use super::address::{SocketAddress, Stream};
use super::wire::{ErrorReply, HelloReply, Request, State, PROTOCOL};
use crate::plant::{Plant, StepError};

/// The error a plant maker returns.
pub type MakeError = Box<dyn std::error::Error + Send + Sync>;

/// A bound socket that accepts connections.
#[derive(Debug)]
pub enum Listener {
    /// A UNIX socket (its file is removed when the listener is dropped).
    Unix(UnixListener, std::path::PathBuf),
    /// A TCP socket.
    Tcp(TcpListener),
}

impl Listener {
    /// Binds `address`. A UNIX socket file left by an earlier server is replaced; any other file
    /// at the path is an error. `tcp:HOST:0` takes a free port ([`Listener::address`] says which).
    ///
    /// # Errors
    /// The address cannot be bound.
    pub fn bind(address: &SocketAddress) -> io::Result<Listener> {
        match address {
            SocketAddress::Unix(path) => {
                if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_socket()) {
                    std::fs::remove_file(path)?;
                }
                Ok(Listener::Unix(UnixListener::bind(path)?, path.clone()))
            }
            SocketAddress::Tcp { host, port } => {
                Ok(Listener::Tcp(TcpListener::bind((host.as_str(), *port))?))
            }
        }
    }

    /// The address clients connect to (a TCP port taken as 0 resolved).
    ///
    /// # Errors
    /// The OS cannot say which port it took.
    pub fn address(&self) -> io::Result<SocketAddress> {
        match self {
            Listener::Unix(_, path) => Ok(SocketAddress::Unix(path.clone())),
            Listener::Tcp(l) => {
                let a = l.local_addr()?;
                Ok(SocketAddress::Tcp {
                    host: a.ip().to_string(),
                    port: a.port(),
                })
            }
        }
    }

    /// The next connection.
    ///
    /// # Errors
    /// The OS refused it.
    pub fn accept(&self) -> io::Result<Stream> {
        match self {
            Listener::Unix(l, _) => Ok(Stream::Unix(l.accept()?.0)),
            Listener::Tcp(l) => {
                let s = l.accept()?.0;
                s.set_nodelay(true)?;
                Ok(Stream::Tcp(s))
            }
        }
    }
}

impl Drop for Listener {
    fn drop(&mut self) {
        if let Listener::Unix(_, path) = self {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// Serves one connection until `bye` or until the client closes it: `hello` makes the plant
/// with `make(dt)` (and refuses another protocol or number of joints in words), then each
/// `reset` and `step` is answered with the state. A step the plant fails is answered as an
/// error, marked `diverged` unless the plant itself was lost.
///
/// # Errors
/// The connection failed, or a line could not be read as a request (answered first with an
/// error naming it).
pub fn serve(
    stream: Stream,
    mut make: impl FnMut(f64) -> Result<Box<dyn Plant>, MakeError>,
) -> io::Result<()> {
    let mut reader = BufReader::new(stream);
    let mut line = String::new();
    let mut plant: Option<Box<dyn Plant>> = None;
    let mut t = 0.0;
    loop {
        line.clear();
        if reader.read_line(&mut line)? == 0 {
            return Ok(());
        }
        let out = reader.get_mut();
        let request = match serde_json::from_str::<Request>(&line) {
            Ok(r) => r,
            Err(e) => {
                let error = format!("not a protocol {PROTOCOL} request: {e}");
                answer(out, &refusal(&error, false))?;
                return Err(io::Error::new(io::ErrorKind::InvalidData, error));
            }
        };
        let reply = match (request, plant.as_deref_mut()) {
            (Request::Bye, _) => return Ok(()),
            (Request::Hello { protocol, .. }, _) if protocol != PROTOCOL => {
                let error = format!("protocol {protocol}: this plant speaks {PROTOCOL}");
                answer(out, &refusal(&error, false))?;
                return Ok(());
            }
            (Request::Hello { joints, dt, .. }, _) => match make(dt) {
                Ok(p) if p.dof() == joints => {
                    let reply = HelloReply {
                        ok: true,
                        protocol: PROTOCOL,
                        joints,
                    };
                    plant = Some(p);
                    serde_json::to_string(&reply)?
                }
                Ok(p) => {
                    let error = format!("this plant has {} joints, not {joints}", p.dof());
                    answer(out, &refusal(&error, false))?;
                    return Ok(());
                }
                Err(e) => {
                    answer(out, &refusal(&e.to_string(), false))?;
                    return Ok(());
                }
            },
            (_, None) => refusal("the first request must be hello", false),
            (Request::Reset { q, dq }, Some(p)) => {
                t = 0.0;
                let done = sized(p, [&q, &dq]).and_then(|()| Ok(p.reset(&q, &dq)?));
                answered(p, t, done)
            }
            (Request::Step { tau, q_ref, d }, Some(p)) => {
                t += p.dt();
                let done = match (tau, q_ref) {
                    (Some(_), None) if p.takes_references() => Err(Refused::Malformed(
                        "this plant's servos track references: a step gives \"q_ref\"".into(),
                    )),
                    (None, Some(_)) if !p.takes_references() => Err(Refused::Malformed(
                        "this plant takes torques (its servos are off): a step gives \"tau\""
                            .into(),
                    )),
                    (Some(tau), None) => sized(p, [&tau, &d]).and_then(|()| Ok(p.step(&tau, &d)?)),
                    (None, Some(q_ref)) => {
                        sized(p, [&q_ref, &d]).and_then(|()| Ok(p.step_reference(&q_ref, &d)?))
                    }
                    _ => Err(Refused::Malformed(
                        "a step gives exactly one of \"tau\" and \"q_ref\"".into(),
                    )),
                };
                answered(p, t, done)
            }
        };
        answer(out, &reply)?;
    }
}

/// Why a request could not be carried out: its vectors' lengths, or the plant's step.
enum Refused {
    Malformed(String),
    Step(StepError),
}

impl From<StepError> for Refused {
    fn from(e: StepError) -> Self {
        Refused::Step(e)
    }
}

/// Both vectors are the plant's n long.
fn sized(plant: &dyn Plant, vectors: [&[f64]; 2]) -> Result<(), Refused> {
    match vectors.iter().find(|v| v.len() != plant.dof()) {
        Some(v) => Err(Refused::Malformed(format!(
            "a vector of {} numbers; this plant has {} joints",
            v.len(),
            plant.dof()
        ))),
        None => Ok(()),
    }
}

/// The state after a request carried out; the error otherwise (a non-finite state is sent as it
/// is, with its `null`s).
fn answered(plant: &dyn Plant, t: f64, done: Result<(), Refused>) -> String {
    match done {
        Ok(()) | Err(Refused::Step(StepError::NonFinite)) => {
            let (q, dq) = plant.state();
            serde_json::to_string(&State { t, q, dq }).unwrap_or_default()
        }
        Err(Refused::Malformed(what)) => refusal(&what, false),
        Err(Refused::Step(e @ StepError::Lost(_))) => refusal(&e.to_string(), false),
        Err(Refused::Step(e)) => refusal(&e.to_string(), true),
    }
}

fn refusal(error: &str, diverged: bool) -> String {
    let reply = ErrorReply {
        ok: false,
        error,
        diverged,
    };
    serde_json::to_string(&reply).unwrap_or_default()
}

fn answer(out: &mut Stream, reply: &str) -> io::Result<()> {
    let mut bytes = Vec::with_capacity(reply.len() + 1);
    bytes.extend_from_slice(reply.as_bytes());
    bytes.push(b'\n');
    out.write_all(&bytes)
}
