//! Outputs as one transaction per command.
//!
//! A command first *plans* every file it will write ([`Outputs::plan`]): a path that holds
//! anything but a regular file (a symbolic link, a directory, a device, a FIFO) is refused
//! always, an existing regular file is refused without `--force`, and a folder the command
//! owns ([`Outputs::own_folder`]) is refused when it holds files of an earlier run that
//! this run does not write. All of that happens before the work starts.
//!
//! The files are then written into a staging folder beside each target
//! (`.sidenotch-staging-<pid>-<k>` in the target's folder, so the final rename never
//! crosses file systems), and [`Outputs::commit`] moves them into place at the end: every
//! target is checked again, the files they replace (and, with `--force`, the stale files of
//! an owned folder) are moved aside, the new files moved in, and only then are the old ones
//! deleted. If any step fails, the moves already made are undone. A replaced file keeps its
//! permissions. A transaction that is dropped without commit (an error, or a signal
//! handler that drops it) removes its staging folders and the folders it created.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::error::FileError;
use crate::read::kind_of;

/// The most files a folder may hold for the stale-file check (it lists the folder).
pub const MAX_FOLDER_ENTRIES: usize = 10_000;

/// Which files of an owned folder belong to the command's runs (paths relative to it).
pub type Family = fn(&Path) -> bool;

/// The outputs of one command run (see the module docs).
#[derive(Debug)]
pub struct Outputs {
    force: bool,
    planned: BTreeSet<PathBuf>,
    /// target → staged file.
    staged: BTreeMap<PathBuf, PathBuf>,
    /// target folder → its staging folder.
    staging: BTreeMap<PathBuf, PathBuf>,
    /// Folders this run created, in creation order.
    created: Vec<PathBuf>,
    owned: Vec<(PathBuf, Family)>,
    committed: bool,
}

fn write_err(path: &Path) -> impl Fn(std::io::Error) -> FileError + '_ {
    move |cause| FileError::Write {
        path: path.to_path_buf(),
        cause,
    }
}

/// Attempts at removing a staging folder that something writes into meanwhile.
const STAGING_REMOVAL_TRIES: usize = 20;

fn parent_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

impl Outputs {
    /// A transaction; `force` allows replacing regular files and removing stale ones.
    pub fn new(force: bool) -> Outputs {
        Outputs {
            force,
            planned: BTreeSet::new(),
            staged: BTreeMap::new(),
            staging: BTreeMap::new(),
            created: Vec::new(),
            owned: Vec::new(),
            committed: false,
        }
    }

    /// Whether `--force` was given.
    pub fn force(&self) -> bool {
        self.force
    }

    fn check_target(&self, target: &Path) -> Result<(), FileError> {
        match std::fs::symlink_metadata(target) {
            Ok(meta) if meta.file_type().is_file() => {
                if self.force {
                    Ok(())
                } else {
                    Err(FileError::Exists {
                        path: target.to_path_buf(),
                    })
                }
            }
            Ok(meta) => Err(FileError::NotReplaceable {
                path: target.to_path_buf(),
                kind: kind_of(&meta),
            }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
            Err(e) => Err(write_err(target)(e)),
        }
    }

    /// Declare an output before the work: refused if it is not replaceable.
    pub fn plan(&mut self, target: &Path) -> Result<(), FileError> {
        self.check_target(target)?;
        self.planned.insert(target.to_path_buf());
        Ok(())
    }

    /// Declare a folder whose files of `family` this command's runs write: files of the
    /// family that this run does not plan are stale (see [`Outputs::check_stale`]).
    pub fn own_folder(&mut self, dir: &Path, family: Family) {
        self.owned.push((dir.to_path_buf(), family));
    }

    /// The stale files of the owned folders: regular files of the family that this run
    /// does not plan (before the work) or did not write (`written`, at commit).
    fn stale(&self, written: bool) -> Result<Vec<(PathBuf, PathBuf)>, FileError> {
        let mut out = Vec::new();
        for (dir, family) in &self.owned {
            let mut stack = vec![dir.clone()];
            let mut seen = 0usize;
            while let Some(d) = stack.pop() {
                let entries = match std::fs::read_dir(&d) {
                    Ok(e) => e,
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
                    Err(e) => return Err(write_err(&d)(e)),
                };
                for entry in entries {
                    let entry = entry.map_err(write_err(&d))?;
                    seen += 1;
                    if seen > MAX_FOLDER_ENTRIES {
                        return Err(write_err(dir)(std::io::Error::other(format!(
                            "the folder holds more than {MAX_FOLDER_ENTRIES} entries; choose an empty --out folder"
                        ))));
                    }
                    let path = entry.path();
                    let name = entry.file_name();
                    if name.to_string_lossy().starts_with(".sidenotch-staging-") {
                        continue;
                    }
                    let t = entry.file_type().map_err(write_err(&path))?;
                    let rel = path.strip_prefix(dir).unwrap_or(&path).to_path_buf();
                    if t.is_dir() && rel.components().count() < 3 {
                        stack.push(path);
                    } else if t.is_file()
                        && family(&rel)
                        && !(if written {
                            self.staged.contains_key(&path)
                        } else {
                            self.planned.contains(&path)
                        })
                    {
                        out.push((dir.clone(), path));
                    }
                }
            }
        }
        out.sort();
        Ok(out)
    }

    /// Refuse stale files of an owned folder unless `--force` (which removes them at
    /// commit). Call after planning every output, before the work.
    pub fn check_stale(&self) -> Result<(), FileError> {
        if self.force {
            return Ok(());
        }
        let stale = self.stale(false)?;
        match stale.first() {
            None => Ok(()),
            Some((dir, first)) => Err(FileError::Stale {
                dir: dir.clone(),
                first: first.clone(),
                count: stale.len(),
            }),
        }
    }

    /// Create `dir` and its missing parents now; the ones this run created are removed
    /// again (if left empty) when the transaction is not committed.
    pub fn create_folder(&mut self, dir: &Path) -> Result<(), FileError> {
        let mut missing = Vec::new();
        let mut d = Some(dir);
        while let Some(p) = d {
            if p.as_os_str().is_empty() || p.exists() {
                break;
            }
            missing.push(p.to_path_buf());
            d = p.parent();
        }
        for p in missing.into_iter().rev() {
            match std::fs::create_dir(&p) {
                Ok(()) => self.created.push(p),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => return Err(write_err(&p)(e)),
            }
        }
        Ok(())
    }

    fn staging_for(&mut self, dir: &Path) -> Result<PathBuf, FileError> {
        if let Some(s) = self.staging.get(dir) {
            return Ok(s.clone());
        }
        self.create_folder(dir)?;
        let pid = std::process::id();
        for k in 0..1000 {
            let s = dir.join(format!(".sidenotch-staging-{pid}-{k}"));
            match std::fs::create_dir(&s) {
                Ok(()) => {
                    self.staging.insert(dir.to_path_buf(), s.clone());
                    return Ok(s);
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(write_err(&s)(e)),
            }
        }
        Err(write_err(dir)(std::io::Error::other(
            "no free name for a staging folder",
        )))
    }

    /// Where to write `target` now: a path in the staging folder, moved into place by
    /// [`Outputs::commit`]. The target is planned if it was not.
    pub fn stage(&mut self, target: &Path) -> Result<PathBuf, FileError> {
        if !self.planned.contains(target) {
            self.plan(target)?;
        }
        if let Some(s) = self.staged.get(target) {
            return Ok(s.clone());
        }
        let name = target
            .file_name()
            .ok_or_else(|| FileError::NotReplaceable {
                path: target.to_path_buf(),
                kind: "a folder name",
            })?;
        let staging = self.staging_for(&parent_of(target))?;
        let staged = staging.join(name);
        self.staged.insert(target.to_path_buf(), staged.clone());
        Ok(staged)
    }

    /// Write `bytes` as `target` (staged until [`Outputs::commit`]).
    pub fn write(&mut self, target: &Path, bytes: &[u8]) -> Result<(), FileError> {
        let staged = self.stage(target)?;
        std::fs::write(&staged, bytes).map_err(write_err(target))
    }

    /// Write `target` through `write`, which is given a buffered writer to the staged file
    /// (staged until [`Outputs::commit`]): for content made as it is written.
    pub fn write_with(
        &mut self,
        target: &Path,
        write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
    ) -> Result<(), FileError> {
        let staged = self.stage(target)?;
        let file = std::fs::File::create(&staged).map_err(write_err(target))?;
        let mut out = std::io::BufWriter::with_capacity(1 << 16, file);
        write(&mut out).map_err(write_err(target))?;
        std::io::Write::flush(&mut out).map_err(write_err(target))
    }

    /// Where `target`'s content is now: its staged file, if it was written in this run.
    pub fn staged_path(&self, target: &Path) -> Option<&Path> {
        self.staged.get(target).map(PathBuf::as_path)
    }

    /// Move every staged file into place as one step (see the module docs). Returns the
    /// final paths.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, FileError> {
        for t in self.staged.keys() {
            self.check_target(t)?;
        }
        self.check_stale()?;
        let stale: Vec<PathBuf> = if self.force {
            self.stale(true)?.into_iter().map(|(_, p)| p).collect()
        } else {
            Vec::new()
        };
        // Moves made so far, (from, to), undone in reverse on failure.
        let mut moves: Vec<(PathBuf, PathBuf)> = Vec::new();
        let result = self.swap(&stale, &mut moves);
        if let Err(e) = result {
            for (from, to) in moves.iter().rev() {
                let _ = std::fs::rename(to, from);
            }
            return Err(e);
        }
        self.committed = true;
        self.remove_staging();
        Ok(self.staged.keys().cloned().collect())
    }

    fn swap(
        &mut self,
        stale: &[PathBuf],
        moves: &mut Vec<(PathBuf, PathBuf)>,
    ) -> Result<(), FileError> {
        let mut aside = |this: &mut Outputs, path: &Path, k: usize| -> Result<(), FileError> {
            let staging = this.staging_for(&parent_of(path))?;
            let old = staging.join(format!(".old-{k}"));
            std::fs::rename(path, &old).map_err(write_err(path))?;
            moves.push((path.to_path_buf(), old));
            Ok(())
        };
        let targets: Vec<(PathBuf, PathBuf)> = self
            .staged
            .iter()
            .map(|(t, s)| (t.clone(), s.clone()))
            .collect();
        let mut k = 0;
        for (t, s) in &targets {
            if let Ok(meta) = std::fs::symlink_metadata(t) {
                std::fs::set_permissions(s, meta.permissions()).map_err(write_err(t))?;
                aside(self, t, k)?;
                k += 1;
            }
        }
        for p in stale {
            aside(self, p, k)?;
            k += 1;
        }
        for (t, s) in &targets {
            std::fs::rename(s, t).map_err(write_err(t))?;
            moves.push((s.clone(), t.clone()));
        }
        Ok(())
    }

    /// Remove the staging folders. A figure drawn outside the lock (see
    /// `Session::figure` of the CLI) may add files to a folder while it is being
    /// removed: each folder is first renamed away (what is written to its old path
    /// afterwards fails), then removed, again a few times if it still fails.
    fn remove_staging(&mut self) {
        for s in self.staging.values() {
            let mut gone = s.clone().into_os_string();
            gone.push(".removed");
            let gone = PathBuf::from(gone);
            let doomed = if std::fs::rename(s, &gone).is_ok() {
                &gone
            } else {
                s
            };
            for _ in 0..STAGING_REMOVAL_TRIES {
                match std::fs::remove_dir_all(doomed) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => continue,
                    _ => break,
                }
            }
        }
        self.staging.clear();
    }

    /// Remove everything staged and the folders this run created (if left empty).
    pub fn abort(&mut self) {
        if self.committed {
            return;
        }
        self.remove_staging();
        for d in self.created.iter().rev() {
            let _ = std::fs::remove_dir(d);
        }
        self.created.clear();
        self.staged.clear();
    }
}

impl Drop for Outputs {
    fn drop(&mut self) {
        self.abort();
    }
}

#[cfg(test)]
mod tests;
