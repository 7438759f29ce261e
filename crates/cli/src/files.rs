//! Every file a command writes goes through here, as one transaction per run
//! ([`sidenotch_files::Outputs`]): the command plans its outputs before the work (every
//! refusal comes before the first byte is written), writes them into staging folders beside
//! the targets, and [`finish`] moves them into place when the command succeeded, or removes
//! them when it failed. SIGINT, SIGTERM and SIGHUP remove the staging folders too.

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once};

use anyhow::Result;
use sidenotch_files::{Family, Outputs};

static OUTPUTS: Mutex<Option<Outputs>> = Mutex::new(None);
static HANDLER: Once = Once::new();

fn outputs() -> MutexGuard<'static, Option<Outputs>> {
    OUTPUTS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Run `f` on the run's transaction (one is begun without `--force` if none was).
fn with<T>(f: impl FnOnce(&mut Outputs) -> T) -> T {
    let mut guard = outputs();
    f(guard.get_or_insert_with(|| Outputs::new(false)))
}

/// Begin the run's transaction; `force` allows replacing regular files and removing stale
/// files of the folders a command owns. Installs the signal handler once.
pub fn begin(force: bool) {
    *outputs() = Some(Outputs::new(force));
    HANDLER.call_once(|| {
        // Without a handler a signal still stops the run, leaving the staging folders
        // (hidden, named `.sidenotch-staging-*`) behind; nothing reaches the targets.
        let _ = ctrlc::set_handler(|| {
            if let Some(mut o) = outputs().take() {
                o.abort();
            }
            eprintln!("interrupted: no output was written");
            std::process::exit(130);
        });
    });
}

/// End the run: commit its outputs when `result` is `Ok`, remove them otherwise.
pub fn finish(result: Result<()>) -> Result<()> {
    let tx = outputs().take();
    match (result, tx) {
        (Ok(()), Some(tx)) => {
            tx.commit()?;
            Ok(())
        }
        (Ok(()), None) => Ok(()),
        (Err(e), tx) => {
            drop(tx);
            Err(e)
        }
    }
}

/// Commit what the run wrote so far (before an error that should leave it in place),
/// and go on with a new transaction.
pub fn commit_now() -> Result<()> {
    let mut guard = outputs();
    if let Some(tx) = guard.take() {
        let force = tx.force();
        *guard = Some(Outputs::new(force));
        tx.commit()?;
    }
    Ok(())
}

/// Whether `--force` was given.
pub fn force() -> bool {
    with(|o| o.force())
}

/// Declare an output before the work: refused if it exists (without `--force`) or is not a
/// regular file.
pub fn check_new(path: &Path) -> Result<()> {
    Ok(with(|o| o.plan(path))?)
}

/// Declare a figure (its SVG and PNG).
pub fn check_figure(base: &Path) -> Result<()> {
    plan_all(&figure_files(base))
}

/// Declare that the command owns `dir`: files of `family` there that this run does not
/// write are refused before the work (without `--force`) and removed at commit (with it).
pub fn own_folder(dir: &Path, family: Family) {
    with(|o| o.own_folder(dir, family));
}

/// Refuse stale files of the owned folders (call after planning every output).
pub fn check_stale() -> Result<()> {
    Ok(with(|o| o.check_stale())?)
}

/// Where the content of an output of this run is until the run ends (its staged file),
/// or `path` itself when it was not written in this run.
pub fn current(path: &Path) -> PathBuf {
    with(|o| o.staged_path(path).map(Path::to_path_buf)).unwrap_or_else(|| path.to_path_buf())
}

/// Declare every output in `paths` (see [`check_new`]).
pub fn plan_all<'a>(paths: impl IntoIterator<Item = &'a PathBuf>) -> Result<()> {
    for p in paths {
        check_new(p)?;
    }
    Ok(())
}

/// The SVG and PNG of a figure.
pub fn figure_files(base: &Path) -> [PathBuf; 2] {
    [base.with_extension("svg"), base.with_extension("png")]
}

/// Create an output folder now (removed again, if left empty, when the run fails).
pub fn create_dir(dir: &Path) -> Result<()> {
    Ok(with(|o| o.create_folder(dir))?)
}

/// Write `bytes` as `path` (staged until the run ends).
pub fn write(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    Ok(with(|o| o.write(path, bytes.as_ref()))?)
}

/// Write a CSV built in memory (see [`write`]).
pub fn write_csv(path: &Path, w: csv::Writer<Vec<u8>>) -> Result<()> {
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))?;
    write(path, bytes)
}

/// Render a figure (`base.svg` and `base.png`) through `render`, which is given the base
/// path to draw to (in the staging folder); returns the final paths.
pub fn figure(
    base: &Path,
    render: impl FnOnce(&Path) -> std::result::Result<Vec<PathBuf>, sidenotch_plot::PlotError>,
) -> Result<Vec<PathBuf>> {
    let [svg, png] = figure_files(base);
    let staged = with(|o| -> Result<PathBuf> {
        let s = o.stage(&svg)?;
        o.stage(&png)?;
        Ok(s.with_extension(""))
    })?;
    let drawn = render(&staged).map_err(|e| {
        let msg = format!(
            "{}: cannot write the figure: {}",
            sidenotch_files::shown(&png),
            e.cause()
        );
        if e.is_input_error() {
            crate::error::input(msg)
        } else {
            anyhow::anyhow!(msg)
        }
    })?;
    Ok(drawn
        .iter()
        .map(|p| {
            if p.extension().is_some_and(|e| e == "png") {
                png.clone()
            } else {
                svg.clone()
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_appear_whole_at_the_end_and_are_not_overwritten_without_force() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("a.csv");
        begin(false);
        write(&p, "one\n").unwrap();
        assert!(!p.exists(), "staged until the run ends");
        finish(Ok(())).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "one\n");
        begin(false);
        let e = write(&p, "two\n").unwrap_err().to_string();
        assert!(e.contains("exists; use --force"), "{e}");
        assert!(finish(Ok(())).is_ok());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "one\n");
        // A failed run leaves nothing behind, not even its staging folder.
        begin(true);
        write(&p, "three\n").unwrap();
        write(&tmp.path().join("b.csv"), "x").unwrap();
        assert!(finish(Err(anyhow::anyhow!("failed"))).is_err());
        let names: Vec<_> = std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["a.csv"]);
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "one\n");
    }
}
