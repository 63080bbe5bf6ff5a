//! [`SocketPlant`]: a plant in another process, driven by protocol 1 over one connection.

use std::io::{self, BufRead, BufReader, Read, Write};
use std::time::Duration;

use super::address::{SocketAddress, Stream};
use super::wire::{self, Reply, PROTOCOL};
use crate::plant::{Plant, PlantError, PlantLost, StepError};

/// Longest reply line read, bytes: far more than any state of a few hundred joints, so a plant
/// that sends no newline cannot make the tool read for ever.
const MAX_LINE: u64 = 1 << 20;

/// Bytes of a malformed line quoted in the error.
const QUOTED: usize = 80;

/// A plant served by another process over a UNIX or TCP socket (protocol 1). One connection
/// lives as long as the plant; `bye` is sent when it is dropped. Every reply is awaited at most
/// the timeout; a closed connection, a late or malformed reply, or an error reply stop the run
/// with [`StepError::Lost`], naming the address and the step. A state with a non-finite value is
/// [`StepError::NonFinite`], a divergence as in-process.
#[derive(Debug)]
pub struct SocketPlant {
    address: SocketAddress,
    timeout: Duration,
    reader: BufReader<Stream>,
    out: Vec<u8>,
    line: String,
    dt: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    /// Resets since the connection opened: the iteration, from 1.
    iteration: usize,
    /// Steps since the last reset.
    step: usize,
}

/// Which exchange a reply answers, for the messages.
#[derive(Debug, Clone, Copy)]
enum Exchange {
    Hello,
    Reset { iteration: usize },
    Step { iteration: usize, step: usize },
}

impl std::fmt::Display for Exchange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Exchange::Hello => f.write_str("hello"),
            Exchange::Reset { iteration } => write!(f, "the reset of iteration {iteration}"),
            Exchange::Step { iteration, step } => {
                write!(f, "step {step} of iteration {iteration}")
            }
        }
    }
}

impl SocketPlant {
    /// Connects to `address` and says hello for `joints` joints and step `dt` (s), waiting at
    /// most `timeout` for each answer.
    ///
    /// # Errors
    /// [`PlantError::Lost`]: the address cannot be reached, or the plant closed the connection,
    /// answered late or in a form that cannot be read. [`PlantError::Mismatch`]: the plant
    /// speaks another protocol, has another number of joints, or refused (its words).
    pub fn connect(
        address: &SocketAddress,
        timeout: Duration,
        joints: usize,
        dt: f64,
    ) -> Result<SocketPlant, PlantError> {
        let stream = address.connect(timeout).map_err(|e| {
            PlantError::Lost(PlantLost {
                message: format!("socket {address}: cannot connect: {e}"),
            })
        })?;
        let mut plant = SocketPlant {
            address: address.clone(),
            timeout,
            reader: BufReader::new(stream),
            out: Vec::with_capacity(64 + 48 * joints),
            line: String::with_capacity(64 + 48 * joints),
            dt,
            q: vec![0.0; joints],
            qd: vec![0.0; joints],
            iteration: 0,
            step: 0,
        };
        wire::hello(&mut plant.out, joints, dt);
        let reply = plant.exchange(Exchange::Hello)?;
        let mismatch = |what: String| PlantError::Mismatch {
            arm: format!("socket {address}"),
            what,
        };
        if reply.ok == Some(false) {
            return Err(mismatch(format!(
                "the plant refused: {}",
                reply.error.as_deref().unwrap_or("(no reason given)")
            )));
        }
        if reply.protocol != Some(u64::from(PROTOCOL)) {
            return Err(mismatch(match reply.protocol {
                Some(p) => format!("the plant speaks protocol {p}; this tool speaks {PROTOCOL}"),
                None => format!("the plant's hello names no protocol; expected {PROTOCOL}"),
            }));
        }
        if reply.joints != Some(joints as u64) {
            return Err(mismatch(match reply.joints {
                Some(j) => format!(
                    "the plant has {j} joints; the nominal model has {joints} (give the \
                     nominal model of the plant's chain)"
                ),
                None => format!("the plant's hello names no joint count; expected {joints}"),
            }));
        }
        Ok(plant)
    }

    /// Sends `self.out` and reads the answer line into the state vectors.
    fn exchange(&mut self, at: Exchange) -> Result<Reply, PlantLost> {
        let lost = |what: String| PlantLost {
            message: format!("socket {}: {what} at {at}", self.address),
        };
        let io_error = |e: io::Error, doing: &str| match e.kind() {
            io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut => lost(format!(
                "no answer within {} s",
                crate::format::number(self.timeout.as_secs_f64())
            )),
            io::ErrorKind::BrokenPipe
            | io::ErrorKind::ConnectionReset
            | io::ErrorKind::ConnectionAborted => lost("the plant closed the connection".into()),
            _ => lost(format!("{doing}: {e}")),
        };
        if let Err(e) = self.reader.get_mut().write_all(&self.out) {
            return Err(io_error(e, "cannot send"));
        }
        self.line.clear();
        match (&mut self.reader).take(MAX_LINE).read_line(&mut self.line) {
            Ok(0) => return Err(lost("the plant closed the connection".into())),
            Ok(_) if !self.line.ends_with('\n') => {
                return Err(lost(if self.line.len() as u64 >= MAX_LINE {
                    format!("a reply longer than {MAX_LINE} bytes")
                } else {
                    "the plant closed the connection in the middle of a reply".into()
                }))
            }
            Ok(_) => {}
            Err(e) if e.kind() == io::ErrorKind::InvalidData => {
                return Err(lost("a reply that is not UTF-8".into()))
            }
            Err(e) => return Err(io_error(e, "cannot read")),
        }
        let line = self.line.trim_end();
        match wire::read_reply(line, &mut self.q, &mut self.qd) {
            Ok(reply) => Ok(reply),
            // Python's json writes NaN and Infinity, which JSON does not have: a state gone
            // non-finite, not a malformed line.
            Err(_) if line.contains("NaN") || line.contains("Infinity") => Ok(Reply {
                q: Some(self.q.len()),
                dq: Some(self.qd.len()),
                finite: false,
                ..Reply::default()
            }),
            Err(e) => Err(lost(format!(
                "a malformed reply ({e}): {:?}",
                quoted(line, QUOTED)
            ))),
        }
    }

    /// The exchange `at`, whose answer must be a state of n joints.
    fn state_exchange(&mut self, at: Exchange) -> Result<(), StepError> {
        let reply = self.exchange(at)?;
        let lost = |what: String| PlantLost {
            message: format!("socket {}: {what} at {at}", self.address),
        };
        if reply.ok == Some(false) {
            let words = reply.error.unwrap_or_else(|| "(no reason given)".into());
            if reply.diverged {
                return Err(StepError::Simulator {
                    simulator: format!("the plant at {}", self.address),
                    message: words,
                });
            }
            return Err(lost(format!("the plant reported an error: {words}")).into());
        }
        let n = self.q.len();
        if reply.q != Some(n) || reply.dq != Some(n) {
            return Err(lost(format!(
                "a reply without q and dq of {n} numbers each: {:?}",
                quoted(self.line.trim_end(), QUOTED)
            ))
            .into());
        }
        if reply.finite {
            Ok(())
        } else {
            Err(StepError::NonFinite)
        }
    }
}

/// The first `bytes` bytes of `line` (cut at a character boundary).
fn quoted(line: &str, bytes: usize) -> &str {
    let mut end = bytes.min(line.len());
    while !line.is_char_boundary(end) {
        end -= 1;
    }
    &line[..end]
}

impl Plant for SocketPlant {
    fn dof(&self) -> usize {
        self.q.len()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn reset(&mut self, q: &[f64], qd: &[f64]) -> Result<(), StepError> {
        self.iteration += 1;
        self.step = 0;
        wire::two_vectors(&mut self.out, "reset", ("q", q), ("dq", qd));
        self.state_exchange(Exchange::Reset {
            iteration: self.iteration,
        })
    }

    fn state(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.qd)
    }

    fn step(&mut self, tau: &[f64], d: &[f64]) -> Result<(), StepError> {
        self.step_with(("tau", tau), d)
    }

    fn step_reference(&mut self, q_ref: &[f64], d: &[f64]) -> Result<(), StepError> {
        self.step_with(("q_ref", q_ref), d)
    }
}

impl SocketPlant {
    /// One step with the controller's output (`tau` or `q_ref`) and the disturbance `d`.
    fn step_with(&mut self, output: (&str, &[f64]), d: &[f64]) -> Result<(), StepError> {
        self.step += 1;
        wire::two_vectors(&mut self.out, "step", output, ("d", d));
        self.state_exchange(Exchange::Step {
            iteration: self.iteration,
            step: self.step,
        })
    }
}

impl Drop for SocketPlant {
    fn drop(&mut self) {
        // Best effort: a plant that is gone needs no goodbye.
        let _ = self.reader.get_mut().write_all(wire::BYE);
    }
}
