//! A copy of a mission written into another folder keeps the files it names: the paths of
//! `site.dive_logs` and `water.cast` are relative to the mission file's folder, so they are
//! rewritten relative to the copy's folder (comments and layout kept, `toml_edit`). Path
//! arithmetic is lexical (`a/../b` is `b`), on absolute forms of the two folders.

use std::path::{Component, Path, PathBuf};

/// The keys whose string values are paths relative to the mission file's folder.
pub const PATH_KEYS: &[&str] = &["site.dive_logs", "water.cast"];

/// `path` made absolute (against the working folder) and without `.`/`..` components.
fn normal(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

/// The folder a mission file is in (`.` for a bare name).
pub fn folder_of(file: &Path) -> PathBuf {
    match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// `rel` (relative to `from_dir`) as a path relative to `to_dir`, `/`-separated; an absolute
/// `rel` is kept as it is.
pub fn rebase_one(rel: &str, from_dir: &Path, to_dir: &Path) -> String {
    if Path::new(rel).is_absolute() {
        return rel.to_string();
    }
    let target = normal(&from_dir.join(rel));
    let to = normal(to_dir);
    let t: Vec<Component> = target.components().collect();
    let f: Vec<Component> = to.components().collect();
    let common = t.iter().zip(&f).take_while(|(a, b)| a == b).count();
    let mut parts: Vec<String> = Vec::new();
    for _ in common..f.len() {
        parts.push("..".to_string());
    }
    for c in &t[common..] {
        parts.push(c.as_os_str().to_string_lossy().into_owned());
    }
    if parts.is_empty() {
        ".".to_string()
    } else {
        parts.join("/")
    }
}

/// The mission text `text`, read from a file in `from_dir`, with every relative path of
/// [`PATH_KEYS`] rewritten for a file in `to_dir`. Text that is not TOML, or has none of the
/// keys, comes back unchanged (the loader reports what is wrong with it).
pub fn rebase(text: &str, from_dir: &Path, to_dir: &Path) -> String {
    if normal(from_dir) == normal(to_dir) {
        return text.to_string();
    }
    let Ok(mut doc) = text.parse::<toml_edit::DocumentMut>() else {
        return text.to_string();
    };
    let mut changed = false;
    let mut fix = |v: &mut toml_edit::Value| {
        if let Some(s) = v.as_str() {
            let new = rebase_one(s, from_dir, to_dir);
            if new != s {
                let decor = v.decor().clone();
                *v = toml_edit::Value::from(new);
                *v.decor_mut() = decor;
                changed = true;
            }
        }
    };
    if let Some(logs) = doc
        .get_mut("site")
        .and_then(|s| s.get_mut("dive_logs"))
        .and_then(toml_edit::Item::as_array_mut)
    {
        for v in logs.iter_mut() {
            fix(v);
        }
    }
    if let Some(cast) = doc
        .get_mut("water")
        .and_then(|w| w.get_mut("cast"))
        .and_then(toml_edit::Item::as_value_mut)
    {
        fix(cast);
    }
    if changed {
        doc.to_string()
    } else {
        text.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_follow_the_copy() {
        assert_eq!(
            rebase_one(
                "../assets/logs/a.csv",
                Path::new("/r/missions"),
                Path::new("/r/other")
            ),
            "../assets/logs/a.csv"
        );
        assert_eq!(
            rebase_one(
                "../assets/logs/a.csv",
                Path::new("/r/missions"),
                Path::new("/r/x/y")
            ),
            "../../assets/logs/a.csv"
        );
        assert_eq!(
            rebase_one("cast.cnv", Path::new("/r/m"), Path::new("/r")),
            "m/cast.cnv"
        );
        assert_eq!(
            rebase_one("/abs/a.csv", Path::new("/r"), Path::new("/q")),
            "/abs/a.csv"
        );
    }

    #[test]
    fn comments_stay_and_only_paths_change() {
        let text = "[site]\n# logs\ndive_logs = [\"a.csv\", \"/abs/b.csv\"] # two\nname = \"x\"\n\
                    [water]\nmodel = \"cast\"\ncast = \"c.cnv\"\n";
        let out = rebase(text, Path::new("/r/m"), Path::new("/r/n"));
        assert!(out.contains("# logs\n"), "{out}");
        assert!(out.contains("\"../m/a.csv\""), "{out}");
        assert!(out.contains("\"/abs/b.csv\""), "{out}");
        assert!(out.contains("# two"), "{out}");
        assert!(out.contains("cast = \"../m/c.cnv\""), "{out}");
        assert_eq!(rebase(text, Path::new("/r/m"), Path::new("/r/m/.")), text);
    }
}
