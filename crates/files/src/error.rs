//! The one error type of the files crate. Every variant is the user's to fix (another
//! path, another `--out`, `--force`, free disk space): the binaries exit with code 2.

use std::path::PathBuf;

use crate::shown::shown;

/// What went wrong with a file, named by its path (shortened to 80 characters).
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The OS refused to open, read or stat an input.
    #[error("{}: {cause}", shown(path))]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        cause: std::io::Error,
    },
    /// An input is a directory, a device, a FIFO or a socket.
    #[error("{}: is {kind}, not a regular file", shown(path))]
    NotRegular {
        /// The file.
        path: PathBuf,
        /// "a directory", "a FIFO", ...
        kind: &'static str,
    },
    /// An input is larger than its limit.
    #[error("{}: {what} may be at most {} (this one has {})", shown(path), bytes(*limit_bytes), bytes(*size_bytes))]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// "a config", "a measurement file", ...
        what: &'static str,
        /// Its limit.
        limit_bytes: u64,
        /// Its size (at least the limit + 1 when it grew while read).
        size_bytes: u64,
    },
    /// An input is not UTF-8 text (its content is not echoed).
    #[error("{}: {what} must be UTF-8 text (byte {offset} is not)", shown(path))]
    NotText {
        /// The file.
        path: PathBuf,
        /// "a config", ...
        what: &'static str,
        /// The offset of the first invalid byte.
        offset: usize,
    },
    /// An output exists and `--force` was not given.
    #[error(
        "{}: exists; use --force to overwrite it (or --out another folder)",
        shown(path)
    )]
    Exists {
        /// The file.
        path: PathBuf,
    },
    /// An output path holds something that is not a regular file: it is never replaced.
    #[error(
        "{}: is {kind}; sidenotch replaces only regular files (choose another output path)",
        shown(path)
    )]
    NotReplaceable {
        /// The path.
        path: PathBuf,
        /// "a symbolic link", "a directory", "a character device", ...
        kind: &'static str,
    },
    /// An output folder holds files of an earlier run that this run does not write.
    #[error("{}: holds {count} file(s) of an earlier run that this run does not write ({first}{more}); use --force to remove them (or --out another folder)", shown(dir), first = shown(first), more = if *count > 1 { ", ..." } else { "" })]
    Stale {
        /// The folder.
        dir: PathBuf,
        /// The first stale file.
        first: PathBuf,
        /// How many.
        count: usize,
    },
    /// Writing, renaming or removing an output failed (disk full, permissions, ...).
    #[error("{}: cannot write: {cause}", shown(path))]
    Write {
        /// The file.
        path: PathBuf,
        /// The OS error.
        cause: std::io::Error,
    },
}

/// A byte count for messages: "4 MB", "12 KB", "17 bytes".
fn bytes(n: u64) -> String {
    if n >= 1 << 20 && n.is_multiple_of(1 << 20) {
        format!("{} MB", n >> 20)
    } else if n >= 10 << 20 {
        format!("{:.0} MB", n as f64 / (1u64 << 20) as f64)
    } else if n >= 1 << 10 && n.is_multiple_of(1 << 10) {
        format!("{} KB", n >> 10)
    } else {
        format!("{n} bytes")
    }
}

impl FileError {
    /// Every file error is the user's to fix (exit code 2).
    pub fn is_input_error(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::bytes;

    #[test]
    fn byte_counts_read_naturally() {
        assert_eq!(bytes(4 << 20), "4 MB");
        assert_eq!(bytes(17), "17 bytes");
        assert_eq!(bytes(8 << 10), "8 KB");
        assert_eq!(bytes((40 << 20) + 5), "40 MB");
    }
}
