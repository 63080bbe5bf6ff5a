//! Where a socket plant listens: `unix:PATH` or `tcp:HOST:PORT`, and the stream to it.

use std::io::{self, Read, Write};
use std::net::{TcpStream, ToSocketAddrs};
use std::os::unix::net::UnixStream;
use std::path::PathBuf;
use std::time::Duration;

/// The address of a plant served by another process.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SocketAddress {
    /// A UNIX stream socket at this path.
    Unix(PathBuf),
    /// A TCP socket: host name or address, and port.
    Tcp {
        /// Host name or IP address.
        host: String,
        /// Port.
        port: u16,
    },
}

/// Why an address could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{text:?}: expected unix:PATH or tcp:HOST:PORT ({why})")]
pub struct AddressError {
    /// The text given.
    pub text: String,
    /// What was wrong with it.
    pub why: &'static str,
}

impl std::str::FromStr for SocketAddress {
    type Err = AddressError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let error = |why| AddressError {
            text: text.to_string(),
            why,
        };
        if let Some(path) = text.strip_prefix("unix:") {
            if path.is_empty() {
                return Err(error("the path is empty"));
            }
            return Ok(SocketAddress::Unix(PathBuf::from(path)));
        }
        let Some(rest) = text.strip_prefix("tcp:") else {
            return Err(error("no unix: or tcp: prefix"));
        };
        let (host, port) = rest.rsplit_once(':').ok_or_else(|| error("no :PORT"))?;
        let host = host.trim_start_matches('[').trim_end_matches(']');
        if host.is_empty() {
            return Err(error("the host is empty"));
        }
        let port = port
            .parse::<u16>()
            .map_err(|_| error("the port is not a whole number from 0 to 65535"))?;
        Ok(SocketAddress::Tcp {
            host: host.to_string(),
            port,
        })
    }
}

impl std::fmt::Display for SocketAddress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SocketAddress::Unix(path) => write!(f, "unix:{}", path.display()),
            SocketAddress::Tcp { host, port } if host.contains(':') => {
                write!(f, "tcp:[{host}]:{port}")
            }
            SocketAddress::Tcp { host, port } => write!(f, "tcp:{host}:{port}"),
        }
    }
}

impl serde::Serialize for SocketAddress {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for SocketAddress {
    /// From its text, `unix:PATH` or `tcp:HOST:PORT`.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// A connected stream, UNIX or TCP, with its timeouts set.
#[derive(Debug)]
pub enum Stream {
    /// Over a UNIX socket.
    Unix(UnixStream),
    /// Over TCP (Nagle's algorithm off: every line is sent at once).
    Tcp(TcpStream),
}

impl SocketAddress {
    /// Connects, with `timeout` on connecting (TCP), on every read and on every write.
    ///
    /// # Errors
    /// The address cannot be resolved or reached.
    pub fn connect(&self, timeout: Duration) -> io::Result<Stream> {
        let stream = match self {
            SocketAddress::Unix(path) => Stream::Unix(UnixStream::connect(path)?),
            SocketAddress::Tcp { host, port } => {
                let mut last = None;
                let mut connected = None;
                for addr in (host.as_str(), *port).to_socket_addrs()? {
                    match TcpStream::connect_timeout(&addr, timeout) {
                        Ok(s) => {
                            connected = Some(s);
                            break;
                        }
                        Err(e) => last = Some(e),
                    }
                }
                let s = connected.ok_or_else(|| {
                    last.unwrap_or_else(|| {
                        io::Error::new(io::ErrorKind::NotFound, "the host has no address")
                    })
                })?;
                s.set_nodelay(true)?;
                Stream::Tcp(s)
            }
        };
        stream.set_timeouts(Some(timeout))?;
        Ok(stream)
    }
}

impl Stream {
    /// Sets the read and the write timeout (`None`: wait for ever).
    ///
    /// # Errors
    /// The OS refused them.
    pub fn set_timeouts(&self, timeout: Option<Duration>) -> io::Result<()> {
        match self {
            Stream::Unix(s) => {
                s.set_read_timeout(timeout)?;
                s.set_write_timeout(timeout)
            }
            Stream::Tcp(s) => {
                s.set_read_timeout(timeout)?;
                s.set_write_timeout(timeout)
            }
        }
    }
}

impl Read for Stream {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        match self {
            Stream::Unix(s) => s.read(buf),
            Stream::Tcp(s) => s.read(buf),
        }
    }
}

impl Write for Stream {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self {
            Stream::Unix(s) => s.write(buf),
            Stream::Tcp(s) => s.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self {
            Stream::Unix(s) => s.flush(),
            Stream::Tcp(s) => s.flush(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses_read_and_print_back() {
        for text in [
            "unix:/tmp/arm.sock",
            "tcp:127.0.0.1:5000",
            "tcp:[::1]:7",
            "tcp:host:0",
        ] {
            let a: SocketAddress = text.parse().unwrap();
            assert_eq!(a.to_string(), text);
        }
    }

    #[test]
    fn malformed_addresses_say_what_is_expected() {
        for (text, why) in [
            ("/tmp/arm.sock", "no unix: or tcp: prefix"),
            ("unix:", "the path is empty"),
            ("tcp:localhost", "no :PORT"),
            ("tcp::80", "the host is empty"),
            (
                "tcp:h:70000",
                "the port is not a whole number from 0 to 65535",
            ),
        ] {
            let e = text.parse::<SocketAddress>().unwrap_err();
            assert_eq!(e.why, why, "{text}");
            assert!(e.to_string().contains("unix:PATH or tcp:HOST:PORT"));
        }
    }
}
