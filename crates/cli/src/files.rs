//! Every file a command writes goes through its run's [`Session`], one transaction per run
//! ([`sidenotch_files::Outputs`]): the command plans its outputs before the work (every
//! refusal comes before the first byte is written), writes them into staging folders beside
//! the targets, and [`Session::finish`] moves them into place when the command succeeded,
//! or removes them when it failed. With [`Session::remove_on_interrupt`], SIGINT, SIGTERM
//! and SIGHUP remove the staging folders too.
//!
//! Figures are drawn by functions that know nothing of the transaction: [`figure`] draws
//! where it is told, and [`Session::figure`] tells it the staged place of the figure.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};

use anyhow::Result;
use sidenotch_files::{Family, FileError, Outputs};

/// The outputs of one command run, created once by the binary and passed to the command.
/// Clones share the transaction (the interrupt handler holds one).
#[derive(Debug, Clone)]
pub struct Session {
    /// `None` once the run is finished or the interrupt handler took the transaction.
    outputs: Arc<Mutex<Option<Outputs>>>,
}

fn lock(outputs: &Mutex<Option<Outputs>>) -> MutexGuard<'_, Option<Outputs>> {
    outputs.lock().unwrap_or_else(|e| e.into_inner())
}

impl Session {
    /// Begin a run's transaction; `force` allows replacing regular files and removing stale
    /// files of the folders a command owns.
    pub fn new(force: bool) -> Session {
        Session {
            outputs: Arc::new(Mutex::new(Some(Outputs::new(force)))),
        }
    }

    /// On SIGINT, SIGTERM or SIGHUP: remove what the run staged, print
    /// `interrupted: no output was written` and exit with 130. One handler per process
    /// (the binaries call this once, for their one run).
    pub fn remove_on_interrupt(&self) {
        let outputs = Arc::clone(&self.outputs);
        // Without a handler a signal still stops the run, leaving the staging folders
        // (hidden, named `.sidenotch-staging-*`) behind; nothing reaches the targets.
        let _ = ctrlc::set_handler(move || {
            // The lock is held until the process ends: the run cannot stage anything more.
            let mut guard = lock(&outputs);
            if let Some(mut o) = guard.take() {
                o.abort();
            }
            eprintln!("interrupted: no output was written");
            std::process::exit(130);
        });
    }

    /// Run `f` on the transaction.
    fn with<T>(&self, f: impl FnOnce(&mut Outputs) -> Result<T, FileError>) -> Result<T> {
        let mut guard = lock(&self.outputs);
        match guard.as_mut() {
            Some(o) => Ok(f(o)?),
            None => anyhow::bail!("interrupted: no output was written"),
        }
    }

    /// End the run: commit its outputs when `result` is `Ok`, remove them otherwise.
    pub fn finish(self, result: Result<()>) -> Result<()> {
        let tx = lock(&self.outputs).take();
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
    pub fn commit_now(&self) -> Result<()> {
        let mut guard = lock(&self.outputs);
        if let Some(tx) = guard.take() {
            let force = tx.force();
            *guard = Some(Outputs::new(force));
            tx.commit()?;
        }
        Ok(())
    }

    /// Declare an output before the work: refused if it exists (without `--force`) or is
    /// not a regular file.
    pub fn check_new(&self, path: &Path) -> Result<()> {
        self.with(|o| o.plan(path))
    }

    /// Declare a figure (its SVG and PNG).
    pub fn check_figure(&self, base: &Path) -> Result<()> {
        self.plan_all(&figure_files(base))
    }

    /// Declare every output in `paths` (see [`Session::check_new`]).
    pub fn plan_all<'a>(&self, paths: impl IntoIterator<Item = &'a PathBuf>) -> Result<()> {
        for p in paths {
            self.check_new(p)?;
        }
        Ok(())
    }

    /// Declare that the command owns `dir`: files of `family` there that this run does not
    /// write are refused before the work (without `--force`) and removed at commit (with it).
    pub fn own_folder(&self, dir: &Path, family: Family) -> Result<()> {
        self.with(|o| {
            o.own_folder(dir, family);
            Ok(())
        })
    }

    /// Refuse stale files of the owned folders (call after planning every output).
    pub fn check_stale(&self) -> Result<()> {
        self.with(|o| o.check_stale())
    }

    /// Where the content of an output of this run is until the run ends (its staged file),
    /// or `path` itself when it was not written in this run.
    pub fn current(&self, path: &Path) -> PathBuf {
        lock(&self.outputs)
            .as_ref()
            .and_then(|o| o.staged_path(path))
            .unwrap_or(path)
            .to_path_buf()
    }

    /// Create an output folder now (removed again, if left empty, when the run fails).
    pub fn create_dir(&self, dir: &Path) -> Result<()> {
        self.with(|o| o.create_folder(dir))
    }

    /// Write `bytes` as `path` (staged until the run ends).
    pub fn write(&self, path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
        self.with(|o| o.write(path, bytes.as_ref()))
    }

    /// Write `path` through `write`, given a buffered writer to its staged file (see
    /// [`Session::write`]). The transaction's lock is held while it writes.
    pub fn write_with(
        &self,
        path: &Path,
        write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
    ) -> Result<()> {
        self.with(|o| o.write_with(path, write))
    }

    /// Write a CSV built in memory (see [`Session::write`]).
    pub fn write_csv(&self, path: &Path, w: csv::Writer<Vec<u8>>) -> Result<()> {
        let bytes = w
            .into_inner()
            .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))?;
        self.write(path, bytes)
    }

    /// Draw the figure `base` (`base.svg` and `base.png`, and any other figure beside it)
    /// through `draw`, which is given the staged base to draw to and returns the files it
    /// drew; they become outputs of the run. Returns their final paths. The drawing runs
    /// outside the transaction's lock (an interrupt meanwhile removes it all).
    pub fn figure(
        &self,
        base: &Path,
        draw: impl FnOnce(&Path) -> Result<Vec<PathBuf>>,
    ) -> Result<Vec<PathBuf>> {
        let [svg, png] = figure_files(base);
        let staged = self.with(|o| {
            let s = o.stage(&svg)?;
            o.stage(&png)?;
            Ok(s.with_extension(""))
        })?;
        let dir = base.parent().unwrap_or(Path::new(""));
        let staging = staged.parent().unwrap_or(Path::new("")).to_path_buf();
        // A staged file of this folder → its target.
        let target = |p: &Path| -> Option<PathBuf> {
            let name = p.file_name()?;
            (p.parent() == Some(staging.as_path())).then(|| dir.join(name))
        };
        let drawn = draw(&staged).map_err(|e| match e.downcast::<FigureError>() {
            Ok(f) => {
                let png = target(&f.png).unwrap_or(f.png);
                let msg = format!(
                    "{}: cannot write the figure: {}",
                    sidenotch_files::shown(&png),
                    f.cause
                );
                if f.input {
                    crate::error::input(msg)
                } else {
                    anyhow::anyhow!(msg)
                }
            }
            Err(e) => e,
        })?;
        let mut files = Vec::with_capacity(drawn.len());
        for p in &drawn {
            let t = target(p).ok_or_else(|| {
                anyhow::anyhow!("{}: a figure drawn outside the run's outputs", p.display())
            })?;
            // Figures beside `base` (not declared before) become outputs now.
            self.with(|o| o.stage(&t))?;
            files.push(t);
        }
        Ok(files)
    }

    /// Draw figures into `dir` through `draw`, which is given the folder to draw in and
    /// returns the files it drew; `first` is the base name of a figure it always draws
    /// (see [`Session::figure`]).
    pub fn figures_in(
        &self,
        dir: &Path,
        first: &str,
        draw: impl FnOnce(&Path) -> Result<Vec<PathBuf>>,
    ) -> Result<Vec<PathBuf>> {
        self.figure(&dir.join(first), |b| {
            draw(b.parent().unwrap_or(Path::new("")))
        })
    }
}

/// The SVG and PNG of a figure.
pub fn figure_files(base: &Path) -> [PathBuf; 2] {
    [base.with_extension("svg"), base.with_extension("png")]
}

/// A figure that could not be drawn (see [`figure`]).
#[derive(Debug)]
pub struct FigureError {
    /// The PNG file that was to be drawn.
    pub png: PathBuf,
    /// Why.
    pub cause: String,
    /// Whether the input is at fault (exit code 2) rather than the tool (1).
    pub input: bool,
}

impl std::fmt::Display for FigureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: cannot write the figure: {}",
            sidenotch_files::shown(&self.png),
            self.cause
        )
    }
}

impl std::error::Error for FigureError {}

/// Draw a figure (`base.svg` and `base.png`) through `render`, which is given `base`;
/// returns the files drawn. Called with the staged base that [`Session::figure`] gives.
pub fn figure(
    base: &Path,
    render: impl FnOnce(&Path) -> std::result::Result<Vec<PathBuf>, sidenotch_plot::PlotError>,
) -> Result<Vec<PathBuf>> {
    render(base).map_err(|e| {
        anyhow::Error::new(FigureError {
            png: base.with_extension("png"),
            cause: e.cause().to_string(),
            input: e.is_input_error(),
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn files_appear_whole_at_the_end_and_are_not_overwritten_without_force() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("a.csv");
        let s = Session::new(false);
        s.write(&p, "one\n").unwrap();
        assert!(!p.exists(), "staged until the run ends");
        s.finish(Ok(())).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "one\n");
        let s = Session::new(false);
        let e = s.write(&p, "two\n").unwrap_err().to_string();
        assert!(e.contains("exists; use --force"), "{e}");
        assert!(s.finish(Ok(())).is_ok());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "one\n");
        // A failed run leaves nothing behind, not even its staging folder.
        let s = Session::new(true);
        s.write(&p, "three\n").unwrap();
        s.write(&tmp.path().join("b.csv"), "x").unwrap();
        assert!(s.finish(Err(anyhow::anyhow!("failed"))).is_err());
        assert_eq!(names(tmp.path()), ["a.csv"]);
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "one\n");
    }

    #[test]
    fn figures_are_drawn_staged_and_named_by_their_targets() {
        let tmp = tempfile::tempdir().unwrap();
        let base = tmp.path().join("fig");
        let s = Session::new(false);
        let drawn = s
            .figure(&base, |b| {
                assert_ne!(b, base.as_path(), "drawn in the staging folder");
                let side = b.with_file_name("fig-side");
                let mut files = Vec::new();
                for p in [b.to_path_buf(), side] {
                    for f in figure_files(&p) {
                        std::fs::write(&f, "x").unwrap();
                        files.push(f);
                    }
                }
                Ok(files)
            })
            .unwrap();
        let want: Vec<PathBuf> = ["fig.svg", "fig.png", "fig-side.svg", "fig-side.png"]
            .iter()
            .map(|n| tmp.path().join(n))
            .collect();
        assert_eq!(drawn, want);
        assert!(names(tmp.path())[0].starts_with(".sidenotch-staging-"));
        assert_eq!(s.current(&want[0]).parent(), s.current(&want[2]).parent());
        s.finish(Ok(())).unwrap();
        assert_eq!(
            names(tmp.path()),
            ["fig-side.png", "fig-side.svg", "fig.png", "fig.svg"]
        );
    }

    #[test]
    fn a_figure_that_cannot_be_drawn_names_its_target() {
        let tmp = tempfile::tempdir().unwrap();
        let base = tmp.path().join("fig");
        let s = Session::new(false);
        let e = s
            .figure(&base, |b| {
                Err(anyhow::Error::new(FigureError {
                    png: b.with_extension("png"),
                    cause: "no room".into(),
                    input: true,
                }))
            })
            .unwrap_err();
        let png = sidenotch_files::shown(&base.with_extension("png"));
        assert_eq!(
            e.to_string(),
            format!("{png}: cannot write the figure: no room")
        );
        assert_eq!(crate::error::exit_code(&e), 2);
        assert!(s.finish(Err(e)).is_err());
        assert!(names(tmp.path()).is_empty(), "{:?}", names(tmp.path()));
    }
}
