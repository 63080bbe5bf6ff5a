//! Protocol 1 on the wire: one JSON object per line. The client's requests are written into a
//! reused buffer and its replies read into the plant's own state vectors, so a step allocates
//! nothing; a server reads and writes the same lines with [`Request`] and the reply types.
//! Numbers are written in the shortest digits that read back to the same f64 (as `serde_json`
//! writes them), so a socket plant can match an in-process one to the bit.

use std::fmt;

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

/// The protocol this tool speaks.
pub const PROTOCOL: u32 = 1;

/// What a client asks a plant, one per line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "op", rename_all = "lowercase")]
pub enum Request {
    /// The first line: the protocol, the joints and the step (s) the client expects.
    Hello {
        /// The protocol, [`PROTOCOL`].
        protocol: u32,
        /// The number of joints n.
        joints: usize,
        /// The step, s.
        dt: f64,
    },
    /// Put the arm at `q` (rad, or m), `dq` (rad/s, or m/s), at t = 0; answered by a [`State`].
    Reset {
        /// Joint positions.
        q: Vec<f64>,
        /// Joint velocities.
        dq: Vec<f64>,
    },
    /// One step with `tau − d` applied at the joints (N·m, or N), or with the arm's own servos
    /// tracking `q_ref` and −d applied; answered by a [`State`]. Exactly one of `tau` and
    /// `q_ref` is given.
    Step {
        /// The controller's torque.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        tau: Option<Vec<f64>>,
        /// The position reference for the arm's servos (rad, or m), from a controller whose
        /// output is a reference.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        q_ref: Option<Vec<f64>>,
        /// The disturbance of Eq. (1) at this sample (felt by the arm as −d).
        d: Vec<f64>,
    },
    /// The last line; not answered.
    Bye,
}

/// A plant's answer to `hello`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HelloReply {
    /// `true`.
    pub ok: bool,
    /// The protocol it speaks.
    pub protocol: u32,
    /// Its number of joints.
    pub joints: usize,
}

/// A plant's state after `reset` or `step`. A non-finite value is written `null` (JSON has no
/// NaN); the client reads `null`, `NaN` and `Infinity` as the state having become non-finite.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct State<'a> {
    /// Time since the reset, s.
    pub t: f64,
    /// Joint positions.
    pub q: &'a [f64],
    /// Joint velocities.
    pub dq: &'a [f64],
}

/// A plant's refusal or failure, in its own words. `diverged`: the simulation itself became
/// unstable or stopped (the run is then reported as diverged, as in-process); otherwise the
/// plant is lost and the run fails.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorReply<'a> {
    /// `false`.
    pub ok: bool,
    /// What went wrong.
    pub error: &'a str,
    /// Whether the simulation diverged.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub diverged: bool,
}

/// Writes `{"op":"hello",…}` and a newline into `buf` (cleared first).
pub(super) fn hello(buf: &mut Vec<u8>, joints: usize, dt: f64) {
    buf.clear();
    buf.extend_from_slice(b"{\"op\":\"hello\",\"protocol\":");
    buf.extend_from_slice(PROTOCOL.to_string().as_bytes());
    buf.extend_from_slice(b",\"joints\":");
    buf.extend_from_slice(joints.to_string().as_bytes());
    buf.extend_from_slice(b",\"dt\":");
    number(buf, dt);
    buf.extend_from_slice(b"}\n");
}

/// Writes `{"op":"OP","A":[…],"B":[…]}` and a newline into `buf` (cleared first).
pub(super) fn two_vectors(buf: &mut Vec<u8>, op: &str, a: (&str, &[f64]), b: (&str, &[f64])) {
    buf.clear();
    buf.extend_from_slice(b"{\"op\":\"");
    buf.extend_from_slice(op.as_bytes());
    buf.push(b'"');
    for (key, xs) in [a, b] {
        buf.extend_from_slice(b",\"");
        buf.extend_from_slice(key.as_bytes());
        buf.extend_from_slice(b"\":[");
        for (i, &x) in xs.iter().enumerate() {
            if i > 0 {
                buf.push(b',');
            }
            number(buf, x);
        }
        buf.push(b']');
    }
    buf.extend_from_slice(b"}\n");
}

/// `x` in the shortest round-trip digits (`serde_json`'s form); `null` if it is not finite.
fn number(buf: &mut Vec<u8>, x: f64) {
    if x.is_finite() {
        buf.extend_from_slice(ryu::Buffer::new().format_finite(x).as_bytes());
    } else {
        buf.extend_from_slice(b"null");
    }
}

/// `bye`, the last line.
pub(super) const BYE: &[u8] = b"{\"op\":\"bye\"}\n";

/// What a reply line said besides the state read into the plant's vectors.
#[derive(Debug, Default)]
pub(super) struct Reply {
    /// `ok`, if given.
    pub ok: Option<bool>,
    /// `error`, if given.
    pub error: Option<String>,
    /// `diverged`, if given.
    pub diverged: bool,
    /// `protocol`, if given.
    pub protocol: Option<u64>,
    /// `joints`, if given.
    pub joints: Option<u64>,
    /// How many numbers `q` held, if given.
    pub q: Option<usize>,
    /// How many numbers `dq` held, if given.
    pub dq: Option<usize>,
    /// Whether every number of `q` and `dq` was finite.
    pub finite: bool,
}

/// Reads a reply line: `q` and `dq` into `q` and `dq` (as many as fit; `null` as NaN), the rest
/// into a [`Reply`]. Unknown keys are ignored (a later protocol may add some).
pub(super) fn read_reply(line: &str, q: &mut [f64], dq: &mut [f64]) -> serde_json::Result<Reply> {
    let mut de = serde_json::Deserializer::from_str(line);
    let reply = ReplySeed { q, dq }.deserialize(&mut de)?;
    de.end()?;
    Ok(reply)
}

struct ReplySeed<'a> {
    q: &'a mut [f64],
    dq: &'a mut [f64],
}

impl<'de> DeserializeSeed<'de> for ReplySeed<'_> {
    type Value = Reply;

    fn deserialize<D: de::Deserializer<'de>>(self, de: D) -> Result<Reply, D::Error> {
        de.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for ReplySeed<'_> {
    type Value = Reply;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Reply, A::Error> {
        let mut reply = Reply {
            finite: true,
            ..Reply::default()
        };
        while let Some(key) = map.next_key::<&str>()? {
            match key {
                "ok" => reply.ok = Some(map.next_value()?),
                "error" => reply.error = Some(map.next_value()?),
                "diverged" => reply.diverged = map.next_value()?,
                "protocol" => reply.protocol = Some(map.next_value()?),
                "joints" => reply.joints = Some(map.next_value()?),
                "q" => {
                    let (count, finite) = map.next_value_seed(Numbers(self.q))?;
                    reply.q = Some(count);
                    reply.finite &= finite;
                }
                "dq" => {
                    let (count, finite) = map.next_value_seed(Numbers(self.dq))?;
                    reply.dq = Some(count);
                    reply.finite &= finite;
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        Ok(reply)
    }
}

/// An array of numbers (or `null`s) read into a slice: how many there were, and whether all
/// were finite.
struct Numbers<'a>(&'a mut [f64]);

impl<'de> DeserializeSeed<'de> for Numbers<'_> {
    type Value = (usize, bool);

    fn deserialize<D: de::Deserializer<'de>>(self, de: D) -> Result<(usize, bool), D::Error> {
        de.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Numbers<'_> {
    type Value = (usize, bool);

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an array of numbers")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(usize, bool), A::Error> {
        let (mut count, mut finite) = (0, true);
        while let Some(x) = seq.next_element::<Option<f64>>()? {
            let x = x.unwrap_or(f64::NAN);
            finite &= x.is_finite();
            if let Some(slot) = self.0.get_mut(count) {
                *slot = x;
            }
            count += 1;
        }
        Ok((count, finite))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn requests_the_client_writes_read_back_as_the_server_reads_them() {
        let mut buf = Vec::new();
        let tau = [0.1, -2.5e-7, 1.0 / 3.0, 1e300];
        let d = [0.0, -0.0, 5.0, f64::MIN_POSITIVE];
        two_vectors(&mut buf, "step", ("tau", &tau), ("d", &d));
        let line = std::str::from_utf8(&buf).unwrap();
        assert!(line.ends_with('\n') && !line[..line.len() - 1].contains('\n'));
        let read: Request = serde_json::from_str(line).unwrap();
        // Bit for bit: the shortest round-trip digits read back to the same f64.
        let Request::Step {
            tau: Some(t),
            q_ref: None,
            d: dd,
        } = read
        else {
            panic!("{read:?}")
        };
        assert!(t.iter().zip(&tau).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(dd.iter().zip(&d).all(|(a, b)| a.to_bits() == b.to_bits()));
        two_vectors(&mut buf, "step", ("q_ref", &tau), ("d", &d));
        let read: Request = serde_json::from_slice(&buf).unwrap();
        assert!(
            matches!(&read, Request::Step { tau: None, q_ref: Some(r), .. } if r[1] == tau[1]),
            "{read:?}"
        );
        hello(&mut buf, 7, 0.001);
        let read: Request = serde_json::from_slice(&buf).unwrap();
        assert_eq!(
            read,
            Request::Hello {
                protocol: 1,
                joints: 7,
                dt: 0.001
            }
        );
        assert_eq!(
            serde_json::from_slice::<Request>(BYE).unwrap(),
            Request::Bye
        );
    }

    #[test]
    fn a_state_reads_into_the_vectors_with_null_as_non_finite() {
        let (mut q, mut dq) = ([0.0; 2], [0.0; 2]);
        let line = serde_json::to_string(&State {
            t: 0.5,
            q: &[1.0 / 7.0, -3.25],
            dq: &[f64::NAN, 2.0],
        })
        .unwrap();
        let r = read_reply(&line, &mut q, &mut dq).unwrap();
        assert_eq!((r.q, r.dq, r.finite), (Some(2), Some(2), false));
        assert_eq!(q, [1.0 / 7.0, -3.25]);
        assert!(dq[0].is_nan() && dq[1] == 2.0);
        let r = read_reply(
            r#"{"ok":false,"error":"no","diverged":true,"x":[1]}"#,
            &mut q,
            &mut dq,
        )
        .unwrap();
        assert_eq!(
            (r.ok, r.error.as_deref(), r.diverged, r.q),
            (Some(false), Some("no"), true, None)
        );
        assert!(read_reply(r#"{"q":[1,2,3]} x"#, &mut q, &mut dq).is_err());
        assert_eq!(
            read_reply(r#"{"q":[1,2,3]}"#, &mut q, &mut dq).unwrap().q,
            Some(3)
        );
    }
}
