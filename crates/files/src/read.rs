//! Inputs: regular files only, read through a bounded reader.
//!
//! A device (`/dev/zero`), a FIFO, a socket or a directory is refused before a byte is
//! read: its size is not known, so a size limit cannot hold (`/dev/zero` grows without
//! end, a FIFO blocks until a writer comes). The file is opened without blocking and its
//! kind checked again on the open handle (the path may have changed in between), then read
//! through `Read::take(limit + 1)`, so a file that grows while read is refused too.

use std::io::Read;
use std::path::Path;

use crate::error::FileError;

/// The kind of a file that is not regular, for messages.
pub(crate) fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    if t.is_symlink() {
        return "a symbolic link";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

fn open_nonblocking(path: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    options.open(path)
}

/// The bytes of the regular file `path`, at most `limit_bytes`; `what` names the kind of
/// file in messages ("a config", "a measurement file").
pub fn read_bytes(path: &Path, limit_bytes: u64, what: &'static str) -> Result<Vec<u8>, FileError> {
    let io = |cause| FileError::Read {
        path: path.to_path_buf(),
        cause,
    };
    let not_regular = |meta: &std::fs::Metadata| FileError::NotRegular {
        path: path.to_path_buf(),
        kind: kind_of(meta),
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    let file = open_nonblocking(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    let too_large = |size_bytes| FileError::TooLarge {
        path: path.to_path_buf(),
        what,
        limit_bytes,
        size_bytes,
    };
    if meta.len() > limit_bytes {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit_bytes {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// The text of the regular file `path` (UTF-8, at most `limit_bytes`); see [`read_bytes`].
/// A file that is not UTF-8 is refused without echoing any of it.
pub fn read_text(path: &Path, limit_bytes: u64, what: &'static str) -> Result<String, FileError> {
    let bytes = read_bytes(path, limit_bytes, what)?;
    String::from_utf8(bytes).map_err(|e| FileError::NotText {
        path: path.to_path_buf(),
        what,
        offset: e.utf8_error().valid_up_to(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_regular_file_within_its_limit_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.toml");
        std::fs::write(&p, "name = \"a\"\n").unwrap();
        assert_eq!(read_text(&p, 100, "a config").unwrap(), "name = \"a\"\n");
        let e = read_text(&p, 5, "a config").unwrap_err().to_string();
        assert!(
            e.contains("a config may be at most 5 bytes (this one has 11 bytes)"),
            "{e}"
        );
    }

    #[test]
    fn directories_devices_and_fifos_are_refused_before_reading() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_text(dir.path(), 100, "a config")
            .unwrap_err()
            .to_string();
        assert!(e.ends_with("is a directory, not a regular file"), "{e}");
        #[cfg(unix)]
        {
            let e = read_text(Path::new("/dev/zero"), 100, "a config").unwrap_err();
            assert!(
                e.to_string()
                    .ends_with("is a character device, not a regular file")
            );
            let fifo = dir.path().join("fifo");
            let made = std::process::Command::new("mkfifo").arg(&fifo).status();
            if made.is_ok_and(|s| s.success()) {
                // Would block forever if it were opened for a blocking read.
                let e = read_text(&fifo, 100, "a config").unwrap_err().to_string();
                assert!(e.ends_with("is a FIFO, not a regular file"), "{e}");
            }
        }
    }

    #[test]
    fn binary_content_is_refused_without_echo() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("curve.csv");
        std::fs::write(&p, b"root:secret\xff\xfe\n").unwrap();
        let e = read_text(&p, 100, "a curve file").unwrap_err().to_string();
        assert!(e.contains("must be UTF-8 text (byte 11 is not)"), "{e}");
        assert!(!e.contains("root") && !e.contains("secret"), "{e}");
    }

    #[test]
    fn a_missing_file_names_its_path() {
        let e = read_text(Path::new("no/such.toml"), 10, "a config").unwrap_err();
        assert!(e.to_string().starts_with("no/such.toml: "), "{e}");
    }
}
