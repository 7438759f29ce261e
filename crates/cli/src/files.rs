//! Every file the commands write goes through here: written atomically (a temporary file
//! beside the final one, renamed over it when complete, removed on error, so a reader never
//! sees a partial file), and never over an existing file unless `--force` was given.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Result;

use crate::error::input;

static FORCE: AtomicBool = AtomicBool::new(false);

/// Allow (or forbid, the default) overwriting existing files for the rest of the run.
pub fn set_force(force: bool) {
    FORCE.store(force, Ordering::Relaxed);
}

/// Refuse a path that exists, unless `--force`.
pub fn check_new(path: &Path) -> Result<()> {
    if !FORCE.load(Ordering::Relaxed) && path.exists() {
        return Err(input(format!(
            "{}: exists; use --force to overwrite it (or --out another folder)",
            path.display()
        )));
    }
    Ok(())
}

/// Refuse a figure whose SVG or PNG exists, unless `--force`.
pub fn check_figure(base: &Path) -> Result<()> {
    check_new(&base.with_extension("svg"))?;
    check_new(&base.with_extension("png"))
}

fn temporary(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    path.with_file_name(format!(".{name}.{}.partial", std::process::id()))
}

/// Write `bytes` to `path` atomically, refusing to overwrite without `--force`.
pub fn write(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    check_new(path)?;
    let tmp = temporary(path);
    let done = std::fs::write(&tmp, bytes.as_ref()).and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = done {
        let _ = std::fs::remove_file(&tmp);
        return Err(input(format!("{}: cannot write: {e}", path.display())));
    }
    Ok(())
}

/// Write a CSV built in memory (see [`write`]).
pub fn write_csv(path: &Path, w: csv::Writer<Vec<u8>>) -> Result<()> {
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))?;
    write(path, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_appear_whole_and_are_not_overwritten_without_force() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("a.csv");
        write(&p, "one\n").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "one\n");
        let e = write(&p, "two\n").unwrap_err().to_string();
        assert!(e.contains("exists; use --force"), "{e}");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "one\n");
        // No temporary file is left behind, and a failed write leaves nothing.
        let names: Vec<_> = std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1);
        assert!(write(&tmp.path().join("missing-dir").join("b.csv"), "x").is_err());
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 1);
    }
}
