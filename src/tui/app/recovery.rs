//! What is kept when the planner is ended without quitting (a signal, a lost terminal): the
//! unsaved design in a recovery file, offered the next time the mission is opened.
//!
//! The file is the mission's own text with the design edits applied (comments kept), so it is
//! a mission file itself: `<stem>.recovery.toml` beside the mission, or
//! `$XDG_STATE_HOME/lander/embedded-default.recovery.toml` (else
//! `~/.local/state/lander/...`) for the embedded default.

use std::path::{Path, PathBuf};

use super::state::{App, Mode};
use crate::fsutil::write_atomic;
use crate::mission::load::Source;
use crate::mission::save;

/// The recovery file's name for the embedded default, in the state folder.
pub const EMBEDDED_RECOVERY: &str = "embedded-default.recovery.toml";

/// The user's state folder for lander: `$XDG_STATE_HOME/lander` when that is an absolute path,
/// otherwise `$HOME/.local/state/lander` (XDG Base Directory Specification 0.8).
pub fn state_dir(
    xdg_state_home: Option<&std::ffi::OsStr>,
    home: Option<&std::ffi::OsStr>,
) -> Option<PathBuf> {
    match xdg_state_home.map(Path::new) {
        Some(p) if p.is_absolute() => Some(p.join("lander")),
        _ => home
            .map(Path::new)
            .filter(|h| h.is_absolute())
            .map(|h| h.join(".local/state/lander")),
    }
}

/// Where the unsaved design of the mission read from `source` is kept: beside the mission
/// file, or in the state folder for the embedded default (`None` when there is none).
pub fn recovery_path(source: &Source) -> Option<PathBuf> {
    match &source.path {
        Some(p) => {
            // Never the mission file itself (a recovery file opened as a mission gets its own).
            let stem = p.file_stem()?.to_string_lossy().into_owned();
            Some(p.with_file_name(format!("{stem}.recovery.toml")))
        }
        None => Some(
            state_dir(
                std::env::var_os("XDG_STATE_HOME").as_deref(),
                std::env::var_os("HOME").as_deref(),
            )?
            .join(EMBEDDED_RECOVERY),
        ),
    }
}

impl App {
    /// Keeps the unsaved design (if the design or depth was changed) in the recovery file and
    /// says where; `None` when there was nothing to keep.
    pub fn write_recovery(&self) -> Option<Result<PathBuf, String>> {
        if !self.modified() {
            return None;
        }
        let Some(path) = recovery_path(&self.source) else {
            return Some(Err(
                "no folder for a recovery file (neither XDG_STATE_HOME nor HOME is set)".into(),
            ));
        };
        let shown = path.display().to_string();
        let edits = save::design_edits(&self.mission.design, self.mission.site.depth_m);
        let result = save::apply(&self.source.text, &edits, &shown)
            .map_err(|e| e.to_string())
            .and_then(|text| {
                if let Some(dir) = path.parent().filter(|_| self.source.path.is_none()) {
                    std::fs::create_dir_all(dir)
                        .map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
                }
                let header = format!(
                    "# Unsaved design of {} kept by lander when it was ended; opening that\n\
                     # mission offers it. This file is a mission file itself.\n",
                    self.source.display_name()
                );
                write_atomic(&path, format!("{header}{text}").as_bytes())
            });
        Some(result.map(|()| path))
    }

    /// At start-up: when the mission has a recovery file whose design or depth differs from
    /// the mission's, offers it (Enter restores, d discards, Esc keeps it for next time). A
    /// recovery file that no longer loads is said on the message line and left alone.
    pub fn offer_recovery(&mut self) {
        let Some(path) = recovery_path(&self.source) else {
            return;
        };
        if !path.is_file() {
            return;
        }
        match crate::load::mission(Some(&path)) {
            Ok((kept, _)) => {
                if (kept.design, kept.site.depth_m)
                    == (self.mission.design, self.mission.site.depth_m)
                {
                    // Nothing in it that the mission does not already have.
                    let _ = std::fs::remove_file(&path);
                    return;
                }
                self.mode = Mode::Recover {
                    path,
                    design: kept.design,
                    depth_m: kept.site.depth_m,
                };
            }
            Err(e) => self.error(format!("recovery file {} not offered: {e}", path.display())),
        }
    }

    /// Enter at the offer: loads the kept design and depth (unsaved, so `s` saves them) and
    /// removes the recovery file.
    pub(super) fn restore_recovery(&mut self) {
        let Mode::Recover {
            path,
            design,
            depth_m,
        } = self.mode.clone()
        else {
            return;
        };
        self.mode = Mode::Normal;
        let valid = crate::mission::validate::design_in_mission("", &self.mission, &design)
            .and_then(|()| crate::mission::validate::depth("site.depth_m", depth_m));
        if let Err(e) = valid {
            self.error(format!("not restored: {e}"));
            return;
        }
        self.mission.design = design;
        self.mission.site.depth_m = depth_m;
        self.recompute();
        let removed = std::fs::remove_file(&path);
        self.info(match removed {
            Ok(()) => format!(
                "restored the unsaved design from {} (removed); s saves it",
                path.display()
            ),
            Err(e) => format!(
                "restored the unsaved design; {} not removed: {e}",
                path.display()
            ),
        });
    }

    /// `d` at the offer: removes the recovery file.
    pub(super) fn discard_recovery(&mut self) {
        let Mode::Recover { path, .. } = self.mode.clone() else {
            return;
        };
        self.mode = Mode::Normal;
        match std::fs::remove_file(&path) {
            Ok(()) => self.info(format!("deleted {}", path.display())),
            Err(e) => self.error(format!("{} not deleted: {e}", path.display())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::OsStr;

    #[test]
    fn state_dir_follows_xdg_then_home() {
        let s = |x: Option<&str>, h: Option<&str>| {
            state_dir(x.map(OsStr::new), h.map(OsStr::new)).map(|p| p.display().to_string())
        };
        assert_eq!(
            s(Some("/x/state"), Some("/h")),
            Some("/x/state/lander".into())
        );
        assert_eq!(
            s(Some("relative"), Some("/h")),
            Some("/h/.local/state/lander".into()),
            "a relative XDG_STATE_HOME is ignored (the spec)"
        );
        assert_eq!(s(None, Some("/h")), Some("/h/.local/state/lander".into()));
        assert_eq!(s(None, None), None);
    }

    #[test]
    fn recovery_sits_beside_the_mission() {
        let src = |p: &str| Source {
            path: Some(PathBuf::from(p)),
            text: String::new(),
        };
        assert_eq!(
            recovery_path(&src("m/dive.toml")),
            Some(PathBuf::from("m/dive.recovery.toml"))
        );
        assert_eq!(
            recovery_path(&src("m/dive.recovery.toml")),
            Some(PathBuf::from("m/dive.recovery.recovery.toml")),
            "a recovery file opened as a mission is never overwritten by its own recovery"
        );
    }
}
