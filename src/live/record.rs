//! Recording: every raw line received to a raw log (written by the source thread before the
//! line goes anywhere else), every accepted fix to a dive-log CSV (`time_s,depth_m`, the format
//! `lander compare` and `lander calibrate` read, see [`crate::divelog`]). Each line is one
//! unbuffered write, so a crash or a power cut loses at most the line in flight. An existing
//! recording is never overwritten: a new name is chosen (`live-raw-2.log`, …) unless the caller
//! asks to append. A failed write (a full disk) is counted, never fatal.
//!
//! The dive log's header says the drop time; started before the drop it says
//! [`DROP_UNKNOWN`], and [`DiveLog::drop_known`] rewrites that line once the drop is known (the
//! whole file replaced atomically, [`crate::fsutil::write_atomic`], then reopened for appending).

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// Base name of the raw log.
pub const RAW_NAME: &str = "live-raw";
/// Base name of the dive log.
pub const LOG_NAME: &str = "live-dive";
/// The header line's start that gives the drop time.
pub const DROP_HEADER: &str = "# drop (UTC): ";
/// What it says before the drop is known.
pub const DROP_UNKNOWN: &str = "not yet known";
/// Most numbered names tried before giving up.
const MAX_NAMES: u32 = 10_000;

/// An append-only line file with a shared count of failed writes.
#[derive(Debug)]
pub struct LineFile {
    file: File,
    path: PathBuf,
    errors: Arc<AtomicU64>,
}

impl LineFile {
    /// Appends `line` and a newline in one write; a failure is counted.
    pub fn write_line(&mut self, line: &[u8]) {
        let mut buf = Vec::with_capacity(line.len() + 1);
        buf.extend_from_slice(line);
        buf.push(b'\n');
        if self.file.write_all(&buf).is_err() {
            self.errors.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// A second handle on the same append-only file (another reader's, or the operator's
    /// events), sharing the count of failed writes.
    pub fn try_clone(&self) -> Result<LineFile, String> {
        Ok(LineFile {
            file: self
                .file
                .try_clone()
                .map_err(|e| format!("{}: {e}", self.path.display()))?,
            path: self.path.clone(),
            errors: self.errors.clone(),
        })
    }

    /// Where it writes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Failed writes so far (shared by the files of one recording).
    pub fn errors(&self) -> u64 {
        self.errors.load(Ordering::Relaxed)
    }

    /// Replaces the file's first line starting with `prefix` by `line` (the whole file
    /// rewritten atomically, then reopened for appending); false when no line starts so.
    fn rewrite_line(&mut self, prefix: &str, line: &str) -> Result<bool, String> {
        let shown = self.path.display();
        let text = std::fs::read_to_string(&self.path).map_err(|e| format!("{shown}: {e}"))?;
        let Some(start) = text
            .match_indices(prefix)
            .map(|(i, _)| i)
            .find(|&i| i == 0 || text.as_bytes()[i - 1] == b'\n')
        else {
            return Ok(false);
        };
        let end = text[start..].find('\n').map_or(text.len(), |n| start + n);
        let new = format!("{}{line}{}", &text[..start], &text[end..]);
        crate::fsutil::write_atomic(&self.path, new.as_bytes())?;
        self.file = OpenOptions::new()
            .append(true)
            .open(&self.path)
            .map_err(|e| format!("{shown}: cannot reopen: {e}"))?;
        Ok(true)
    }
}

/// The dive log of a recording: accepted fixes appended, and the drop line of its header
/// rewritten once the drop is known (module docs).
#[derive(Debug)]
pub struct DiveLog {
    file: LineFile,
    /// Whether the header may still say [`DROP_UNKNOWN`].
    drop_pending: bool,
}

impl DiveLog {
    /// The dive log written through `file`.
    pub fn new(file: LineFile) -> Self {
        DiveLog {
            file,
            drop_pending: true,
        }
    }

    /// Appends an accepted fix (depth above the surface written as 0, which the dive-log
    /// format requires).
    pub fn fix(&mut self, t_s: f64, depth_m: f64) {
        self.file
            .write_line(format!("{t_s:.2},{:.2}", depth_m.max(0.0)).as_bytes());
    }

    /// Once the drop is known (`drop_utc`, `HH:MM:SS.ss`), a header that says
    /// [`DROP_UNKNOWN`] is rewritten with it, once; a failure is counted.
    pub fn drop_known(&mut self, drop_utc: Option<&str>) {
        let Some(utc) = drop_utc.filter(|_| self.drop_pending) else {
            return;
        };
        self.drop_pending = false;
        let unknown = format!("{DROP_HEADER}{DROP_UNKNOWN}");
        match self
            .file
            .rewrite_line(&unknown, &format!("{DROP_HEADER}{utc}"))
        {
            Ok(_) => {}
            Err(_) => {
                self.file.errors.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    /// Where it writes.
    pub fn path(&self) -> &Path {
        self.file.path()
    }

    /// Failed writes so far (shared by the files of one recording).
    pub fn errors(&self) -> u64 {
        self.file.errors()
    }
}

/// The two files of one recording.
#[derive(Debug)]
pub struct Recording {
    /// The raw log (every line received).
    pub raw: LineFile,
    /// The dive log (accepted fixes).
    pub log: LineFile,
    /// Failed writes of both.
    pub errors: Arc<AtomicU64>,
}

/// The first free pair of names `base[-n].ext` in `dir` for both files (never one that exists),
/// or with `append` the plain names.
fn names(dir: &Path, append: bool) -> Result<(PathBuf, PathBuf), String> {
    let pair = |n: u32| {
        let suffix = if n == 1 {
            String::new()
        } else {
            format!("-{n}")
        };
        (
            dir.join(format!("{RAW_NAME}{suffix}.log")),
            dir.join(format!("{LOG_NAME}{suffix}.csv")),
        )
    };
    if append {
        return Ok(pair(1));
    }
    (1..=MAX_NAMES)
        .map(pair)
        .find(|(r, l)| !r.exists() && !l.exists())
        .ok_or_else(|| format!("{}: no free recording name", dir.display()))
}

impl Recording {
    /// Opens a recording in `dir` (created if missing). `header` lines (without `#`) describe
    /// the dive at the top of a new dive log.
    pub fn open(dir: &Path, append: bool, header: &[String]) -> Result<Self, String> {
        let shown = dir.display();
        if dir.exists() && !dir.is_dir() {
            return Err(format!("--record {shown}: is not a folder"));
        }
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("--record {shown}: cannot create the folder: {e}"))?;
        let (raw_path, log_path) = names(dir, append)?;
        let errors = Arc::new(AtomicU64::new(0));
        let open = |p: &Path| {
            let mut o = OpenOptions::new();
            if append {
                o.append(true).create(true);
            } else {
                o.append(true).create_new(true);
            }
            o.open(p)
                .map_err(|e| format!("--record: cannot open {}: {e}", p.display()))
        };
        let log_existed = log_path.metadata().is_ok_and(|m| m.len() > 0);
        let raw = LineFile {
            file: open(&raw_path)?,
            path: raw_path,
            errors: errors.clone(),
        };
        let mut log = LineFile {
            file: open(&log_path)?,
            path: log_path,
            errors: errors.clone(),
        };
        if !log_existed {
            for h in header {
                log.write_line(format!("# {h}").as_bytes());
            }
            log.write_line(b"time_s,depth_m");
        }
        Ok(Recording { raw, log, errors })
    }

    /// Appends an accepted fix to the dive log (depth above the surface written as 0, which the
    /// dive-log format requires).
    pub fn fix(&mut self, t_s: f64, depth_m: f64) {
        self.log
            .write_line(format!("{t_s:.2},{:.2}", depth_m.max(0.0)).as_bytes());
    }

    /// Failed writes so far.
    pub fn errors(&self) -> u64 {
        self.errors.load(Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn never_overwrites_and_appends_when_asked() {
        let dir = tempfile::tempdir().expect("tempdir");
        let mut a = Recording::open(dir.path(), false, &["mission x".into()]).expect("opens");
        a.raw.write_line(b"$PSIMSSB,1");
        a.fix(0.0, 0.0);
        a.fix(10.0, 7.5);
        let b = Recording::open(dir.path(), false, &[]).expect("opens");
        assert_ne!(a.raw.path(), b.raw.path());
        assert!(b.raw.path().ends_with("live-raw-2.log"));
        let text = std::fs::read_to_string(a.log.path()).expect("reads");
        let log = crate::divelog::parse(&text, "live-dive.csv").expect("a dive log");
        assert_eq!(log.points.len(), 2);
        assert!(text.starts_with("# mission x\n"));
        let mut c = Recording::open(dir.path(), true, &[]).expect("opens");
        c.fix(20.0, 15.0);
        let text = std::fs::read_to_string(c.log.path()).expect("reads");
        assert_eq!(text.matches("time_s,depth_m").count(), 1);
        assert_eq!(
            crate::divelog::parse(&text, "x").expect("log").points.len(),
            3
        );
        assert_eq!(c.errors(), 0);
    }

    #[test]
    fn the_drop_line_is_rewritten_once_known_and_appending_goes_on() {
        let dir = tempfile::tempdir().expect("tempdir");
        let header = [
            "lander live".to_string(),
            format!("drop (UTC): {DROP_UNKNOWN}"),
        ];
        let r = Recording::open(dir.path(), false, &header).expect("opens");
        let mut log = DiveLog::new(r.log);
        log.fix(0.0, 1.0);
        log.drop_known(None);
        log.drop_known(Some("23:20:00.00"));
        log.fix(10.0, 8.0);
        // Only once: a later drop time changes nothing.
        log.drop_known(Some("23:21:00.00"));
        let text = std::fs::read_to_string(log.path()).expect("reads");
        assert!(text.contains("\n# drop (UTC): 23:20:00.00\n"), "{text}");
        assert!(!text.contains(DROP_UNKNOWN), "{text}");
        let parsed = crate::divelog::parse(&text, "live-dive.csv").expect("a dive log");
        assert_eq!(parsed.points.len(), 2);
        assert_eq!(log.errors(), 0);
    }

    #[test]
    fn a_file_in_the_way_is_a_clear_error() {
        let dir = tempfile::tempdir().expect("tempdir");
        let f = dir.path().join("f");
        std::fs::write(&f, "x").expect("writes");
        let e = Recording::open(&f, false, &[]).expect_err("not a folder");
        assert!(e.contains("is not a folder"), "{e}");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_full_disk_is_counted_not_fatal() {
        // /dev/full fails every write with ENOSPC.
        let Ok(file) = OpenOptions::new().append(true).open("/dev/full") else {
            return;
        };
        let errors = Arc::new(AtomicU64::new(0));
        let mut f = LineFile {
            file,
            path: "/dev/full".into(),
            errors: errors.clone(),
        };
        f.write_line(b"one");
        f.write_line(b"two");
        assert_eq!(f.errors(), 2);
    }
}
