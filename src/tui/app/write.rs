//! What is written: the design saved into the mission file (keeping its comments, atomically)
//! and the pre-dive sheet.

use std::path::{Path, PathBuf};

use super::figures::MONTE_CARLO_SEED;
use super::state::{App, Mode};
use crate::fsutil::write_atomic;
use crate::mission::load::Source;
use crate::mission::save;

/// Monte Carlo samples on the pre-dive sheet (as `lander report`'s default).
pub const SHEET_SAMPLES: usize = 10_000;

impl App {
    /// Enter at the save prompt: writes the design to the typed path (asking once before
    /// overwriting another file), then quits if the save was asked for on the way out.
    pub(super) fn submit_save_path(
        &mut self,
        input: String,
        overwrite_armed: bool,
        quit_after: bool,
    ) {
        let typed = input.trim();
        let refuse = |app: &mut App, e: String, armed: bool| {
            app.mode = Mode::SavePath {
                input: input.clone(),
                error: Some(e),
                overwrite_armed: armed,
                quit_after,
            };
        };
        if typed.is_empty() {
            refuse(self, "type a file path, e.g. my-mission.toml".into(), false);
            return;
        }
        let path = PathBuf::from(typed);
        let same_as_source = self.source.path.as_deref() == Some(path.as_path());
        if path.exists() && !same_as_source && !overwrite_armed {
            refuse(
                self,
                format!("{typed} exists: Enter again to overwrite it, or edit the path"),
                true,
            );
            return;
        }
        let base = self.source.text.clone();
        let old_folder = self.source.path.as_deref().and_then(Path::parent);
        // From a file, the paths are rewritten for the new folder; the embedded default's logs
        // are built in, and its copy names them relative to where it is saved.
        let moved_logs = !self.mission.site.dive_logs.is_empty()
            && self.source.path.is_none()
            && old_folder != path.parent();
        match self.write_mission(&path, &base) {
            Ok(()) => {
                self.mode = Mode::Normal;
                if moved_logs {
                    self.info(format!(
                        "saved to {}; its site.dive_logs paths are relative to that folder",
                        path.display()
                    ));
                } else {
                    self.info(format!("saved to {}", path.display()));
                }
                if quit_after {
                    self.quit = true;
                }
            }
            Err(e) => refuse(self, e, false),
        }
    }

    /// Before saving a design that fails a check: the first press of `key` says which checks
    /// fail and asks for the same key again; `armed` says it was pressed just before.
    pub(super) fn confirm_failing(&mut self, armed: bool, key: &str) -> bool {
        let failing: Vec<&str> = self
            .derived
            .assessment
            .checks
            .iter()
            .filter(|c| !c.pass)
            .map(|c| match c.kind {
                crate::physics::CheckKind::Sinks => "sinks",
                crate::physics::CheckKind::DescentTime => "descent time",
                crate::physics::CheckKind::Subsidence => "subsidence",
            })
            .collect();
        if failing.is_empty() || armed {
            return true;
        }
        self.save_failing_armed = true;
        self.error(format!(
            "the design fails {}: {key} again saves it anyway",
            failing.join(", ")
        ));
        false
    }

    /// Where `e` offers to write the sheet: `pre-dive-<mission>.html` beside the mission file,
    /// or in the current folder for the embedded default.
    pub fn default_sheet_path(&self) -> PathBuf {
        let slug: String = self
            .mission
            .name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '-'
                }
            })
            .collect();
        let slug = slug
            .split('-')
            .filter(|p| !p.is_empty())
            .collect::<Vec<_>>()
            .join("-");
        let name = format!(
            "pre-dive-{}.html",
            if slug.is_empty() { "mission" } else { &slug }
        );
        match self.source.path.as_deref().and_then(Path::parent) {
            Some(dir) if !dir.as_os_str().is_empty() => dir.join(name),
            _ => PathBuf::from(name),
        }
    }

    /// The pre-dive sheet for the current design, depth and model, as HTML: the mission's
    /// planned bottom time, a Monte Carlo of [`SHEET_SAMPLES`] (as `lander report`'s default),
    /// the dive logs on the plot and, where the model misses them, the calibrated model's
    /// column (the fit the planner already holds).
    pub fn sheet_html(&self) -> Result<String, String> {
        let options = Some(crate::montecarlo::Options {
            samples: SHEET_SAMPLES,
            seed: MONTE_CARLO_SEED,
            threads: 0,
        });
        let sheet = crate::report::prepare(
            &crate::physics::Model::new(&self.model_mission),
            &self.source.display_name(),
            &self.mission.design,
            self.mission.site.depth_m,
            None,
            options.as_ref(),
        )
        .map_err(|e| e.to_string())?
        .with_logs(
            &self.model_mission,
            &self.logs,
            self.derived.log_miss.as_ref(),
        );
        Ok(crate::report::render(
            &sheet,
            crate::report::SheetFormat::Html,
        ))
    }

    pub(super) fn submit_sheet(&mut self, input: String, overwrite_armed: bool) {
        let typed = input.trim().to_string();
        let refuse = |app: &mut App, e: String, armed: bool| {
            app.mode = Mode::SheetPath {
                input: input.clone(),
                error: Some(e),
                overwrite_armed: armed,
            };
        };
        if typed.is_empty() {
            refuse(self, "type a file path, e.g. pre-dive.html".into(), false);
            return;
        }
        let path = PathBuf::from(&typed);
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            refuse(
                self,
                format!("folder {} does not exist", dir.display()),
                false,
            );
            return;
        }
        if path.is_dir() {
            refuse(
                self,
                format!("{typed} is a folder: give a file name"),
                false,
            );
            return;
        }
        if path.exists() && !overwrite_armed {
            refuse(
                self,
                format!("{typed} exists: Enter again to overwrite it, or edit the path"),
                true,
            );
            return;
        }
        match self
            .sheet_html()
            .and_then(|page| write_atomic(&path, page.as_bytes()))
        {
            Ok(()) => {
                self.mode = Mode::Normal;
                self.info(format!("wrote the pre-dive sheet to {typed}"));
            }
            Err(e) => refuse(self, format!("not written: {e}"), false),
        }
    }

    pub(super) fn ask_path(&mut self, quit_after: bool) {
        self.mode = Mode::SavePath {
            input: String::new(),
            error: None,
            overwrite_armed: false,
            quit_after,
        };
    }

    /// `s`: writes the design into the mission file it came from, or asks for a path when it
    /// is the embedded default.
    pub(super) fn save(&mut self, quit_after: bool) {
        let Some(path) = self.source.path.clone() else {
            self.ask_path(quit_after);
            return;
        };
        // Refuse to overwrite edits made to the file by someone else since it was read.
        match crate::fsutil::read_text(&path) {
            Ok(now) if now != self.source.text => {
                self.error(format!(
                    "{} changed on disk since it was opened: not saved (S saves elsewhere)",
                    path.display()
                ));
                return;
            }
            _ => {}
        }
        let base = self.source.text.clone();
        match self.write_mission(&path, &base) {
            Ok(()) => {
                self.info(format!("saved to {}", path.display()));
                if quit_after {
                    self.quit = true;
                }
            }
            Err(e) => self.error(format!("not saved: {e}")),
        }
    }

    /// Applies the design edits to `base` (keeping its comments) and writes it atomically to
    /// `path`; on success the file becomes the mission's source.
    pub(super) fn write_mission(&mut self, path: &Path, base: &str) -> Result<(), String> {
        let shown = path.display().to_string();
        let edits = save::design_edits(&self.mission.design, self.mission.site.depth_m);
        let text = save::apply(base, &edits, &shown).map_err(|e| e.to_string())?;
        // A copy in another folder keeps finding its dive logs and cast.
        let text = match &self.source.path {
            Some(from) => crate::rebase::rebase(
                &text,
                &crate::rebase::folder_of(from),
                &crate::rebase::folder_of(path),
            ),
            None => text,
        };
        write_atomic(path, text.as_bytes())?;
        self.source = Source {
            path: Some(path.to_path_buf()),
            text,
        };
        self.saved = (self.mission.design, self.mission.site.depth_m);
        self.recompute();
        Ok(())
    }
}
