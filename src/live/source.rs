//! Sources: a thread per feed that reads lines, records each one in the raw log first, and
//! sends it over a bounded channel, so the UI loop never waits on a socket or a device.
//!
//! Sockets and serial ports (UDP, TCP, serial) never block on the channel: when the consumer
//! falls behind (a UDP flood) the line is still recorded, then dropped and counted, and memory
//! stays bounded by the channel's capacity and [`MAX_READ_LINE`]. Files (follow, replay) wait
//! for room instead and never drop a line: a follower started on a recording that already holds
//! the dive reads all of it, then waits for more, and shows what the recorder showed, fix for
//! fix. A followed file is followed by name, as `tail -F` does: truncated, it is read again from
//! its start; replaced (a log rotation renames it and a new file takes the name), the rest of the
//! old file is read and the follower goes on with the new one. Opening a source (binding a port, opening a
//! device or a file) happens before the thread starts, so such errors reach the caller, who
//! exits with status 2.

use std::io::{BufRead, BufReader, Read};
use std::net::{TcpStream, ToSocketAddrs, UdpSocket};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;
use std::time::Duration;

use super::record::LineFile;

/// Longest line kept, bytes; the rest of a longer line is read and discarded (the parser
/// rejects anything over [`super::sentence::MAX_LINE_BYTES`] anyway).
pub const MAX_READ_LINE: usize = 128 * 1024;
/// Lines the channel holds before a live source starts dropping.
pub const CHANNEL_CAPACITY: usize = 4096;
/// How often a blocked read wakes to check for a stop, ms.
const POLL_MS: u64 = 200;
/// Back-off of TCP reconnects: first and longest wait, ms.
const BACKOFF_MS: (u64, u64) = (250, 8000);

/// Where the lines come from.
#[derive(Debug, Clone, PartialEq)]
pub enum SourceSpec {
    /// Datagrams received on `ADDR:PORT`.
    Udp(String),
    /// A TCP client of `HOST:PORT`, reconnecting with back-off.
    Tcp(String),
    /// A serial device at a baud rate.
    Serial {
        /// The device.
        device: PathBuf,
        /// Bits per second.
        baud: u32,
    },
    /// A file another program appends to.
    Follow(PathBuf),
    /// Recorded files at `speed` times real time from their own timestamps (0: at once);
    /// several files are merged by time (a deck box's log and the ship's GPS log).
    Replay {
        /// The files.
        paths: Vec<PathBuf>,
        /// Speed factor.
        speed: f64,
    },
}

impl SourceSpec {
    /// Whether the source is live (its silence means the lander is unheard).
    pub fn is_live(&self) -> bool {
        !matches!(self, SourceSpec::Replay { .. })
    }

    /// Whether the source drops (and counts) lines when the consumer is behind: sockets and
    /// serial ports, whose sender cannot be made to wait; never a file.
    pub fn may_drop(&self) -> bool {
        matches!(
            self,
            SourceSpec::Udp(_) | SourceSpec::Tcp(_) | SourceSpec::Serial { .. }
        )
    }

    /// The source in words.
    pub fn describe(&self) -> String {
        match self {
            SourceSpec::Udp(a) => format!("UDP {a}"),
            SourceSpec::Tcp(a) => format!("TCP {a}"),
            SourceSpec::Serial { device, baud } => format!("serial {} {baud} Bd", device.display()),
            SourceSpec::Follow(p) => format!("following {}", p.display()),
            SourceSpec::Replay { paths, speed } => format!(
                "replay {} ×{speed}",
                paths
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(" + ")
            ),
        }
    }
}

/// What a source sends.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// One line, without its line ending.
    Line(Vec<u8>),
    /// News about the link (connected, reconnecting), for the status line.
    Status(String),
    /// The input ended (a replay's end of file).
    End,
}

/// A running source.
#[derive(Debug)]
pub struct Feed {
    /// The lines.
    pub rx: Receiver<Event>,
    /// Lines dropped because the consumer was behind.
    pub dropped: Arc<AtomicU64>,
    stop: Arc<AtomicBool>,
    handles: Vec<JoinHandle<()>>,
}

impl Feed {
    /// Lines dropped so far.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }
}

impl Drop for Feed {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        // Wake nothing: the reader polls the flag at least every POLL_MS; do not wait for it
        // (a serial read or a sleep in a slow replay may take that long).
        for h in self.handles.drain(..) {
            if h.is_finished() {
                let _ = h.join();
            }
        }
    }
}

/// The sending half shared by the readers: records, then sends (live: never blocking).
struct Sender {
    tx: SyncSender<Event>,
    raw: Option<LineFile>,
    dropped: Arc<AtomicU64>,
    /// Drops a line when the channel is full (sockets, serial ports) instead of waiting.
    may_drop: bool,
    stop: Arc<AtomicBool>,
}

impl Sender {
    /// Records `line` and sends it; false when the consumer is gone.
    fn line(&mut self, line: &[u8]) -> bool {
        if let Some(raw) = self.raw.as_mut() {
            raw.write_line(line);
        }
        self.send(Event::Line(line.to_vec()))
    }

    fn send(&mut self, event: Event) -> bool {
        if self.may_drop {
            match self.tx.try_send(event) {
                Ok(()) => true,
                Err(TrySendError::Full(_)) => {
                    self.dropped.fetch_add(1, Ordering::Relaxed);
                    true
                }
                Err(TrySendError::Disconnected(_)) => false,
            }
        } else {
            self.tx.send(event).is_ok()
        }
    }

    fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// Splits bytes into lines, keeping at most [`MAX_READ_LINE`] bytes of each and a partial last
/// line for the next call.
#[derive(Debug, Default)]
pub struct LineSplitter {
    buf: Vec<u8>,
    overflow: bool,
}

impl LineSplitter {
    /// Feeds `bytes`; calls `out` with each complete line (`\r\n` or `\n` removed).
    pub fn push(&mut self, bytes: &[u8], mut out: impl FnMut(&[u8]) -> bool) -> bool {
        for chunk in bytes.split_inclusive(|b| *b == b'\n') {
            let (body, complete) = match chunk.strip_suffix(b"\n") {
                Some(b) => (b, true),
                None => (chunk, false),
            };
            let room = MAX_READ_LINE.saturating_sub(self.buf.len());
            if body.len() > room {
                self.overflow = true;
            }
            self.buf.extend_from_slice(&body[..body.len().min(room)]);
            if complete {
                let line = self.buf.strip_suffix(b"\r").unwrap_or(&self.buf);
                let go_on = out(line);
                self.buf.clear();
                self.overflow = false;
                if !go_on {
                    return false;
                }
            }
        }
        true
    }

    /// The unfinished last line, if any (at end of input).
    pub fn finish(&mut self, out: impl FnOnce(&[u8]) -> bool) -> bool {
        if self.buf.is_empty() {
            return true;
        }
        let line = std::mem::take(&mut self.buf);
        out(line.strip_suffix(b"\r").unwrap_or(&line))
    }
}

/// Opens `spec` and starts its reader; every line is written to `raw` first.
pub fn start(spec: &SourceSpec, raw: Option<LineFile>) -> Result<Feed, String> {
    start_all(std::slice::from_ref(spec), raw)
}

/// Opens every source of `specs` (the deck box on `--serial` and the ship's GGA on `--udp`,
/// say) and starts a reader for each, all sending into one channel; every line is written to
/// `raw` first (each reader has its own handle of the same append-only file).
pub fn start_all(specs: &[SourceSpec], raw: Option<LineFile>) -> Result<Feed, String> {
    let (tx, rx) = sync_channel(CHANNEL_CAPACITY);
    let dropped = Arc::new(AtomicU64::new(0));
    let stop = Arc::new(AtomicBool::new(false));
    let mut handles = Vec::with_capacity(specs.len());
    let mut raw = raw;
    for (i, spec) in specs.iter().enumerate() {
        let mine = if i + 1 == specs.len() {
            raw.take()
        } else {
            raw.as_ref().map(LineFile::try_clone).transpose()?
        };
        let sender = Sender {
            tx: tx.clone(),
            raw: mine,
            dropped: dropped.clone(),
            may_drop: spec.may_drop(),
            stop: stop.clone(),
        };
        handles.push(spawn(spec, sender)?);
    }
    Ok(Feed {
        rx,
        dropped,
        stop,
        handles,
    })
}

/// Opens one source and starts its reader thread.
fn spawn(spec: &SourceSpec, sender: Sender) -> Result<JoinHandle<()>, String> {
    Ok(match spec {
        SourceSpec::Udp(addr) => {
            let socket = UdpSocket::bind(addr.as_str()).map_err(|e| match e.kind() {
                std::io::ErrorKind::AddrInUse => format!("--udp {addr}: the port is in use"),
                _ => format!("--udp {addr}: cannot listen: {e}"),
            })?;
            socket
                .set_read_timeout(Some(Duration::from_millis(POLL_MS)))
                .map_err(|e| format!("--udp {addr}: {e}"))?;
            std::thread::spawn(move || udp(socket, sender))
        }
        SourceSpec::Tcp(addr) => {
            let resolved: Vec<_> = addr
                .to_socket_addrs()
                .map_err(|e| format!("--tcp {addr}: not HOST:PORT: {e}"))?
                .collect();
            if resolved.is_empty() {
                return Err(format!("--tcp {addr}: the name has no address"));
            }
            let shown = addr.clone();
            std::thread::spawn(move || tcp(&resolved, &shown, sender))
        }
        SourceSpec::Serial { device, baud } => {
            let port = serialport::new(device.to_string_lossy(), *baud)
                .timeout(Duration::from_millis(POLL_MS))
                .open()
                .map_err(|e| format!("--serial {}: cannot open: {e}", device.display()))?;
            std::thread::spawn(move || {
                read_stream(port, sender, true);
            })
        }
        SourceSpec::Follow(path) => {
            let file = open_file("--follow", path)?;
            let path = path.clone();
            std::thread::spawn(move || follow(file, &path, sender))
        }
        SourceSpec::Replay { paths, speed } if paths.len() == 1 => {
            let file = open_file("--replay", &paths[0])?;
            let speed = *speed;
            std::thread::spawn(move || replay(file, speed, sender))
        }
        SourceSpec::Replay { paths, speed } => {
            let files = paths
                .iter()
                .map(|p| open_file("--replay", p))
                .collect::<Result<Vec<_>, _>>()?;
            let speed = *speed;
            std::thread::spawn(move || replay_merged(files, speed, sender))
        }
    })
}

fn open_file(flag: &str, path: &std::path::Path) -> Result<std::fs::File, String> {
    let shown = path.display();
    if path.is_dir() {
        return Err(format!("{flag} {shown}: is a folder"));
    }
    std::fs::File::open(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => format!("{flag} {shown}: no such file"),
        _ => format!("{flag} {shown}: cannot open: {e}"),
    })
}

fn udp(socket: UdpSocket, mut s: Sender) {
    let mut buf = vec![0u8; 65_536];
    while !s.stopped() {
        match socket.recv_from(&mut buf) {
            Ok((n, _)) => {
                // A datagram is one or more lines; no line spans datagrams.
                let mut split = LineSplitter::default();
                let go = split.push(&buf[..n], |l| s.line(l)) && split.finish(|l| s.line(l));
                if !go {
                    return;
                }
            }
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) => {}
            Err(e) => {
                if !s.send(Event::Status(format!("UDP: {e}"))) {
                    return;
                }
                std::thread::sleep(Duration::from_millis(POLL_MS));
            }
        }
    }
}

fn tcp(addrs: &[std::net::SocketAddr], shown: &str, mut s: Sender) {
    let mut wait_ms = BACKOFF_MS.0;
    while !s.stopped() {
        let connected = addrs
            .iter()
            .find_map(|a| TcpStream::connect_timeout(a, Duration::from_secs(2)).ok());
        match connected {
            Some(stream) => {
                wait_ms = BACKOFF_MS.0;
                if !s.send(Event::Status(format!("TCP {shown}: connected"))) {
                    return;
                }
                let _ = stream.set_read_timeout(Some(Duration::from_millis(POLL_MS)));
                if !read_stream(stream, &mut s, false) {
                    return;
                }
                if !s.send(Event::Status(format!(
                    "TCP {shown}: link dropped; reconnecting"
                ))) {
                    return;
                }
            }
            None => {
                if !s.send(Event::Status(format!(
                    "TCP {shown}: cannot connect; retrying in {:.1} s",
                    wait_ms as f64 / 1000.0
                ))) {
                    return;
                }
                let mut slept = 0;
                while slept < wait_ms && !s.stopped() {
                    std::thread::sleep(Duration::from_millis(POLL_MS.min(wait_ms)));
                    slept += POLL_MS.min(wait_ms);
                }
                wait_ms = (wait_ms * 2).min(BACKOFF_MS.1);
            }
        }
    }
}

/// Reads lines from a stream until it ends or fails (timeouts are waited through); false when
/// the consumer is gone or a stop was asked. With `forever` the end of the stream is waited
/// through too (a serial line has no end).
fn read_stream<R: Read, S: std::borrow::BorrowMut<Sender>>(
    mut r: R,
    mut s: S,
    forever: bool,
) -> bool {
    let s = s.borrow_mut();
    let mut split = LineSplitter::default();
    let mut buf = [0u8; 8192];
    loop {
        if s.stopped() {
            return false;
        }
        match r.read(&mut buf) {
            Ok(0) if forever => std::thread::sleep(Duration::from_millis(POLL_MS)),
            Ok(0) => return split.finish(|l| s.line(l)),
            Ok(n) => {
                if !split.push(&buf[..n], |l| s.line(l)) {
                    return false;
                }
            }
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock
                        | std::io::ErrorKind::TimedOut
                        | std::io::ErrorKind::Interrupted
                ) => {}
            Err(e) => {
                let _ = s.send(Event::Status(format!("read error: {e}")));
                if forever {
                    std::thread::sleep(Duration::from_millis(POLL_MS));
                } else {
                    return true;
                }
            }
        }
    }
}

/// The identity of a file (device and inode where there are such), to notice that a followed
/// name now holds another file.
fn identity(meta: &std::fs::Metadata) -> (u64, u64) {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        (meta.dev(), meta.ino())
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        (0, 0)
    }
}

/// Follows `path` by name (module docs): waits at its end, reads it again from the start when
/// truncated, and goes on with the new file when the name is given to another one.
fn follow(mut file: std::fs::File, path: &std::path::Path, mut s: Sender) {
    let mut split = LineSplitter::default();
    let mut buf = [0u8; 8192];
    let mut pos: u64 = 0;
    let mut mine = file.metadata().ok().map(|m| identity(&m));
    while !s.stopped() {
        match file.read(&mut buf) {
            Ok(0) => {
                let now = std::fs::metadata(path).ok();
                let replaced = now
                    .as_ref()
                    .is_some_and(|m| mine.is_some_and(|id| identity(m) != id));
                let truncated = now.as_ref().is_some_and(|m| m.len() < pos);
                if (replaced || truncated)
                    && let Ok(f) = std::fs::File::open(path)
                {
                    if replaced {
                        // What the writer added to the old file before the new one took its
                        // name, then its unfinished last line, which is now complete.
                        while let Ok(n @ 1..) = file.read(&mut buf) {
                            if !split.push(&buf[..n], |l| s.line(l)) {
                                return;
                            }
                        }
                        if !split.finish(|l| s.line(l)) {
                            return;
                        }
                    } else {
                        split = LineSplitter::default();
                    }
                    file = f;
                    pos = 0;
                    mine = file.metadata().ok().map(|m| identity(&m));
                    let what = if replaced {
                        "replaced (rotated); reading the new file"
                    } else {
                        "truncated; reading from the start"
                    };
                    let _ = s.send(Event::Status(format!("{}: {what}", path.display())));
                    continue;
                }
                std::thread::sleep(Duration::from_millis(POLL_MS));
            }
            Ok(n) => {
                pos += n as u64;
                if !split.push(&buf[..n], |l| s.line(l)) {
                    return;
                }
            }
            Err(_) => std::thread::sleep(Duration::from_millis(POLL_MS)),
        }
    }
}

fn replay(file: std::fs::File, speed: f64, mut s: Sender) {
    let mut reader = BufReader::new(file);
    let mut split = LineSplitter::default();
    let mut previous: Option<f64> = None;
    let pace = |line: &[u8], previous: &mut Option<f64>, stop: &AtomicBool| {
        if speed <= 0.0 {
            return;
        }
        let Some(t) = super::sentence::timestamp_s(line) else {
            return;
        };
        if let Some(p) = *previous {
            let mut dt = t - p;
            if dt < -43_200.0 {
                dt += 86_400.0;
            }
            let mut wait = (dt / speed).clamp(0.0, 60.0);
            while wait > 0.0 && !stop.load(Ordering::Relaxed) {
                let step = wait.min(POLL_MS as f64 / 1000.0);
                std::thread::sleep(Duration::from_secs_f64(step));
                wait -= step;
            }
        }
        if previous.is_none_or(|p| t >= p || t - p < -43_200.0) {
            *previous = Some(t);
        }
    };
    loop {
        if s.stopped() {
            return;
        }
        let chunk = match reader.fill_buf() {
            Ok([]) => break,
            Ok(b) => b.to_vec(),
            Err(e) => {
                let _ = s.send(Event::Status(format!("replay: {e}")));
                break;
            }
        };
        reader.consume(chunk.len());
        let stop = s.stop.clone();
        if !split.push(&chunk, |l| {
            pace(l, &mut previous, &stop);
            s.line(l)
        }) {
            return;
        }
    }
    if split.finish(|l| s.line(l)) {
        let _ = s.send(Event::End);
    }
}

/// Reads one line of at most [`MAX_READ_LINE`] bytes (the rest of a longer one is discarded)
/// into `buf` without its line ending; false at the end of the input.
fn read_line_bounded<R: BufRead>(r: &mut R, buf: &mut Vec<u8>) -> std::io::Result<bool> {
    buf.clear();
    let n = r
        .by_ref()
        .take(MAX_READ_LINE as u64)
        .read_until(b'\n', buf)?;
    if n == 0 {
        return Ok(false);
    }
    if buf.last() != Some(&b'\n') {
        // Too long: skip to the end of the line.
        let mut skip = Vec::new();
        while r.by_ref().take(8192).read_until(b'\n', &mut skip)? > 0 {
            if skip.last() == Some(&b'\n') {
                break;
            }
            skip.clear();
        }
    }
    while matches!(buf.last(), Some(b'\n' | b'\r')) {
        buf.pop();
    }
    Ok(true)
}

/// One file of a merged replay: its next line and the clock (days counted) it holds at.
struct Merging {
    reader: BufReader<std::fs::File>,
    next: Option<(f64, Vec<u8>)>,
    last_tod: Option<f64>,
    day: f64,
}

impl Merging {
    /// Reads the next line; lines without a time keep the file's last clock.
    fn advance(&mut self) {
        let mut buf = Vec::new();
        self.next = match read_line_bounded(&mut self.reader, &mut buf) {
            Ok(true) => {
                let clock = match super::sentence::timestamp_s(&buf) {
                    Some(t) => {
                        if let Some(last) = self.last_tod
                            && t < last - 43_200.0
                        {
                            self.day += 86_400.0;
                        }
                        self.last_tod = Some(t);
                        self.day + t
                    }
                    None => self.day + self.last_tod.unwrap_or(f64::NEG_INFINITY),
                };
                Some((clock, buf))
            }
            _ => None,
        };
    }
}

/// Replays several files merged by time (each file's own order kept; days counted per file,
/// aligned on the first file's first time).
fn replay_merged(files: Vec<std::fs::File>, speed: f64, mut s: Sender) {
    let mut inputs: Vec<Merging> = files
        .into_iter()
        .map(|f| {
            let mut m = Merging {
                reader: BufReader::new(f),
                next: None,
                last_tod: None,
                day: 0.0,
            };
            m.advance();
            m
        })
        .collect();
    let reference = inputs.iter().find_map(|m| m.last_tod);
    if let Some(r0) = reference {
        for m in &mut inputs {
            if let (Some(t0), Some(next)) = (m.last_tod, m.next.as_mut()) {
                let shift = if t0 - r0 > 43_200.0 {
                    -86_400.0
                } else if r0 - t0 > 43_200.0 {
                    86_400.0
                } else {
                    0.0
                };
                m.day += shift;
                next.0 += shift;
            }
        }
    }
    let mut previous: Option<f64> = None;
    loop {
        if s.stopped() {
            return;
        }
        let Some(i) = inputs
            .iter()
            .enumerate()
            .filter_map(|(i, m)| m.next.as_ref().map(|n| (i, n.0)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
        else {
            break;
        };
        let Some((clock, line)) = inputs[i].next.take() else {
            break;
        };
        if speed > 0.0 && clock.is_finite() {
            if let Some(p) = previous {
                let mut wait = ((clock - p) / speed).clamp(0.0, 60.0);
                while wait > 0.0 && !s.stopped() {
                    let step = wait.min(POLL_MS as f64 / 1000.0);
                    std::thread::sleep(Duration::from_secs_f64(step));
                    wait -= step;
                }
            }
            previous = Some(previous.map_or(clock, |p: f64| p.max(clock)));
        }
        if !s.line(&line) {
            return;
        }
        inputs[i].advance();
    }
    let _ = s.send(Event::End);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_splitter_bounds_lines_and_keeps_partials() {
        let mut s = LineSplitter::default();
        let mut got: Vec<Vec<u8>> = Vec::new();
        s.push(b"a\r\nbb\nc", |l| {
            got.push(l.to_vec());
            true
        });
        s.push(b"c\n", |l| {
            got.push(l.to_vec());
            true
        });
        assert_eq!(got, vec![b"a".to_vec(), b"bb".to_vec(), b"cc".to_vec()]);
        let long = vec![b'x'; MAX_READ_LINE * 2];
        let mut lens = Vec::new();
        s.push(&long, |l| {
            lens.push(l.len());
            true
        });
        s.push(b"\nok\n", |l| {
            lens.push(l.len());
            true
        });
        assert_eq!(lens, vec![MAX_READ_LINE, 2]);
    }

    #[test]
    fn a_udp_flood_is_bounded_recorded_and_counted() {
        let port = UdpSocket::bind("127.0.0.1:0")
            .and_then(|s| s.local_addr())
            .expect("a free port")
            .port();
        let addr = format!("127.0.0.1:{port}");
        let dir = tempfile::tempdir().expect("tempdir");
        let rec = crate::live::record::Recording::open(dir.path(), false, &[]).expect("opens");
        let raw_path = rec.raw.path().to_path_buf();
        let feed = start(&SourceSpec::Udp(addr.clone()), Some(rec.raw)).expect("listens");
        let tx = UdpSocket::bind("127.0.0.1:0").expect("binds");
        // Nobody reads the channel: past its capacity every line is dropped and counted. Send
        // in bursts the kernel's socket buffer can hold, until the reader has dropped some.
        for i in 0..200_000u32 {
            tx.send_to(format!("line {i}").as_bytes(), &addr)
                .expect("sends");
            if i % 50 == 49 {
                std::thread::sleep(Duration::from_millis(1));
                if feed.dropped() > 0 {
                    break;
                }
            }
        }
        assert!(feed.dropped() > 0, "nothing dropped");
        let mut queued = 0;
        while feed.rx.try_recv().is_ok() {
            queued += 1;
        }
        assert!(queued <= CHANNEL_CAPACITY, "{queued}");
        // Every datagram received went to the raw log, dropped or not.
        let raw = std::fs::read_to_string(&raw_path).expect("raw log");
        let recorded = raw.lines().count() as u64;
        assert!(recorded >= queued as u64 + feed.dropped(), "{recorded}");
    }

    #[test]
    fn missing_files_and_busy_ports_are_clear_errors() {
        let e = start(
            &SourceSpec::Replay {
                paths: vec!["/no/such/file".into()],
                speed: 0.0,
            },
            None,
        )
        .expect_err("missing");
        assert_eq!(e, "--replay /no/such/file: no such file");
        let held = UdpSocket::bind("127.0.0.1:0").expect("binds");
        let addr = held.local_addr().expect("addr").to_string();
        let e = start(&SourceSpec::Udp(addr.clone()), None).expect_err("in use");
        assert_eq!(e, format!("--udp {addr}: the port is in use"));
        let e = start(
            &SourceSpec::Serial {
                device: "/dev/no-such-tty".into(),
                baud: 9600,
            },
            None,
        )
        .expect_err("missing device");
        assert!(
            e.starts_with("--serial /dev/no-such-tty: cannot open"),
            "{e}"
        );
    }
}
