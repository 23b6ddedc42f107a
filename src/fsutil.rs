//! File output shared by every command: atomic writes (temp file in the same folder + rename).

use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` atomically: a temporary file beside it is written, flushed and
/// renamed over the target, so a failure never leaves a half-written file. The error names the
/// path and the reason.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), String> {
    let shown = path.display();
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(format!("{shown}: folder {} does not exist", dir.display()));
    }
    if path.is_dir() {
        return Err(format!("{shown}: is a folder"));
    }
    let mut tmp =
        tempfile_in(&dir).map_err(|e| format!("{shown}: cannot create a temporary file: {e}"))?;
    tmp.1
        .write_all(contents)
        .and_then(|()| tmp.1.sync_all())
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp.0);
            format!("{shown}: cannot write: {e}")
        })?;
    std::fs::rename(&tmp.0, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp.0);
        format!("{shown}: cannot replace: {e}")
    })
}

fn tempfile_in(dir: &Path) -> std::io::Result<(std::path::PathBuf, std::fs::File)> {
    let pid = std::process::id();
    for attempt in 0..100u32 {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(0);
        let candidate = dir.join(format!(".lander-{pid}-{nanos}-{attempt}.tmp"));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&candidate)
        {
            Ok(f) => return Ok((candidate, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other("no free temporary file name"))
}
