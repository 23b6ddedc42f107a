//! The NMEA-out sender (`lander live --nmea-out HOST:PORT`): the thin shell that sends the
//! sentences of [`super::nmea_out`] to chart plotters, one UDP datagram per sentence. A send
//! never blocks and never stops the dive: a failure is counted, its last message kept for the
//! display. Addresses are checked and resolved once, before the feed starts.

use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};

use super::nmea_out::{NmeaOut, Targets};
use super::session::{Report, Session};

/// Most `--nmea-out` destinations.
pub const MAX_DESTINATIONS: usize = 16;

/// One destination.
#[derive(Debug)]
struct Destination {
    /// As the user gave it.
    shown: String,
    addr: SocketAddr,
    socket: UdpSocket,
}

/// The sender: the destinations, the sentence builder and the counts.
#[derive(Debug)]
pub struct NmeaUdp {
    destinations: Vec<Destination>,
    builder: NmeaOut,
    sent: u64,
    errors: u64,
    last_error: Option<String>,
}

/// The message naming a bad `--nmea-out` value and what is allowed.
fn bad(text: &str, why: &str) -> String {
    format!(
        "--nmea-out `{}`: {why}; give HOST:PORT, a host name or an IP address and a port from 1 \
         to 65535 (e.g. 192.168.1.255:10110, the NMEA-over-IP port)",
        text.escape_debug()
    )
}

/// A `--nmea-out` value, `HOST:PORT` (`[v6]:PORT` for IPv6), checked and resolved.
pub fn parse_destination(text: &str) -> Result<SocketAddr, String> {
    let Some((host, port)) = text.rsplit_once(':') else {
        return Err(bad(text, "no port"));
    };
    if host.trim().is_empty() {
        return Err(bad(text, "no host"));
    }
    match port.parse::<u16>() {
        Ok(p) if p > 0 => {}
        _ => return Err(bad(text, "the port is not a number from 1 to 65535")),
    }
    let addrs: Vec<SocketAddr> = text
        .to_socket_addrs()
        .map_err(|e| bad(text, &format!("cannot resolve it ({e})")))?
        .collect();
    addrs
        .iter()
        .find(|a| a.is_ipv4())
        .or(addrs.first())
        .copied()
        .ok_or_else(|| bad(text, "it resolves to no address"))
}

impl NmeaUdp {
    /// A sender to each of `destinations` (`HOST:PORT`), each from its own unbound socket,
    /// broadcast allowed (a plotter often listens on the subnet's broadcast address).
    pub fn open(destinations: &[String]) -> Result<Self, String> {
        if destinations.len() > MAX_DESTINATIONS {
            return Err(format!(
                "--nmea-out given {} times: at most {MAX_DESTINATIONS} destinations",
                destinations.len()
            ));
        }
        let mut out = Vec::with_capacity(destinations.len());
        for text in destinations {
            let addr = parse_destination(text)?;
            let local = if addr.is_ipv4() {
                "0.0.0.0:0"
            } else {
                "[::]:0"
            };
            let socket = UdpSocket::bind(local)
                .map_err(|e| format!("--nmea-out {text}: cannot open a UDP socket: {e}"))?;
            if addr.is_ipv4() {
                socket
                    .set_broadcast(true)
                    .map_err(|e| format!("--nmea-out {text}: cannot allow broadcast: {e}"))?;
            }
            socket
                .set_nonblocking(true)
                .map_err(|e| format!("--nmea-out {text}: {e}"))?;
            out.push(Destination {
                shown: text.clone(),
                addr,
                socket,
            });
        }
        Ok(NmeaUdp {
            destinations: out,
            builder: NmeaOut::new(),
            sent: 0,
            errors: 0,
            last_error: None,
        })
    }

    /// Sends the targets of report `r` of session `s` (nothing for other beacons' reports).
    pub fn report(&mut self, s: &Session, r: &Report) {
        if let Some(t) = Targets::of(s, r) {
            let sentences = self.builder.sentences(&t);
            self.send(&sentences);
        }
    }

    /// Sends each sentence to every destination, counting what fails.
    pub fn send(&mut self, sentences: &[String]) {
        for s in sentences {
            for d in &self.destinations {
                match d.socket.send_to(s.as_bytes(), d.addr) {
                    Ok(_) => self.sent += 1,
                    Err(e) => {
                        self.errors += 1;
                        self.last_error = Some(format!("{}: {e}", d.shown));
                    }
                }
            }
        }
    }

    /// Datagrams sent.
    pub fn sent(&self) -> u64 {
        self.sent
    }

    /// Datagrams that failed to send.
    pub fn errors(&self) -> u64 {
        self.errors
    }

    /// The last send error, with its destination.
    pub fn last_error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }

    /// The destinations, as given.
    pub fn describe(&self) -> String {
        self.destinations
            .iter()
            .map(|d| d.shown.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn destinations_are_checked_with_the_allowed_range() {
        assert!(parse_destination("127.0.0.1:10110").is_ok());
        assert!(parse_destination("[::1]:10110").is_ok_and(|a| a.is_ipv6()));
        for bad in [
            "127.0.0.1",
            ":10110",
            "127.0.0.1:0",
            "127.0.0.1:70000",
            "host:port",
        ] {
            let e = parse_destination(bad).unwrap_err();
            assert!(e.contains("--nmea-out") && e.contains("1 to 65535"), "{e}");
        }
        let many: Vec<String> = (0..17)
            .map(|i| format!("127.0.0.1:{}", 20000 + i))
            .collect();
        assert!(NmeaUdp::open(&many).unwrap_err().contains("at most 16"));
    }

    #[test]
    fn sentences_reach_a_listener_and_failures_are_counted() {
        let listener = UdpSocket::bind("127.0.0.1:0").expect("binds");
        listener
            .set_read_timeout(Some(std::time::Duration::from_secs(5)))
            .expect("timeout");
        let port = listener.local_addr().expect("addr").port();
        let mut out = NmeaUdp::open(&[format!("127.0.0.1:{port}")]).expect("opens");
        out.send(&["$IIWPL,0000.0000,N,00000.0000,E,X*5C\r\n".to_string()]);
        let mut buf = [0u8; 128];
        let n = listener.recv(&mut buf).expect("receives");
        assert_eq!(&buf[..n], b"$IIWPL,0000.0000,N,00000.0000,E,X*5C\r\n");
        assert_eq!((out.sent(), out.errors()), (1, 0));
        // A datagram too long for UDP fails, is counted, and nothing panics.
        out.send(&["x".repeat(70_000)]);
        assert_eq!(out.errors(), 1);
        assert!(out.last_error().is_some_and(|e| e.contains("127.0.0.1")));
    }
}
