//! The one reader of small input files — a parameter file (`--params`, Python's
//! `Params.from_toml`), the `run.json` of an output folder — for every face of wobble.
//!
//! It answers at once for what is not a small regular file: a FIFO (opening one for
//! reading would wait for a writer), a device such as `/dev/zero` (endless), a folder, or
//! a file larger than the limit (an 8 GB sparse file is refused from its size, never
//! read). The library's analyses never read files; this is the exception their callers
//! share, so that the CLI, the output folders and Python refuse the same things in the
//! same words.

use std::path::Path;

/// The largest input file read by default: 1 MiB (the thesis's parameters take 300 bytes,
/// a `run.json` a few KiB).
pub const MAX_INPUT_FILE: u64 = 1 << 20;

/// Why a small input file could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// Not a regular file (a FIFO, a device, a folder, a socket).
    #[error("not a regular file ({kind}); give a regular file of at most {} KiB", limit / 1024)]
    NotRegular {
        /// What it is instead.
        kind: &'static str,
        /// The size limit \[bytes\].
        limit: u64,
    },
    /// Larger than the limit.
    #[error("{} bytes, larger than {} KiB, the most an input file may hold", bytes, limit / 1024)]
    TooLarge {
        /// Its size \[bytes\] (at least `limit + 1`).
        bytes: u64,
        /// The size limit \[bytes\].
        limit: u64,
    },
    /// Not UTF-8 text.
    #[error("not UTF-8 text (invalid byte at offset {offset})")]
    NotUtf8 {
        /// Offset of the first invalid byte.
        offset: usize,
    },
    /// The operating system's error (missing, no permission, …).
    #[error("{0}")]
    Io(String),
}

impl From<std::io::Error> for FileError {
    fn from(e: std::io::Error) -> Self {
        FileError::Io(e.to_string())
    }
}

/// What a file type is, for [`FileError::NotRegular`].
fn kind_of(ft: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO";
        }
        if ft.is_char_device() {
            return "a character device";
        }
        if ft.is_block_device() {
            return "a block device";
        }
        if ft.is_socket() {
            return "a socket";
        }
    }
    if ft.is_dir() {
        "a folder"
    } else {
        "not a file"
    }
}

/// The bytes of the regular file `path` (symbolic links followed) of at most `limit`
/// bytes. Anything else is refused before it is opened (a FIFO) or read (a device, a file
/// above the limit); the read itself never holds more than `limit + 1` bytes.
pub fn read_small(path: &Path, limit: u64) -> Result<Vec<u8>, FileError> {
    use std::io::Read;
    let refuse = |m: &std::fs::Metadata| -> Result<(), FileError> {
        if !m.is_file() {
            return Err(FileError::NotRegular {
                kind: kind_of(m.file_type()),
                limit,
            });
        }
        if m.len() > limit {
            return Err(FileError::TooLarge {
                bytes: m.len(),
                limit,
            });
        }
        Ok(())
    };
    refuse(&std::fs::metadata(path)?)?;
    let mut open = std::fs::OpenOptions::new();
    open.read(true);
    #[cfg(unix)]
    {
        // a FIFO swapped in after the check must not block the open
        use std::os::unix::fs::OpenOptionsExt;
        open.custom_flags(libc::O_NONBLOCK);
    }
    let file = open.open(path)?;
    // the file opened is the one checked (or it is refused now)
    refuse(&file.metadata()?)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        // grew since the check
        return Err(FileError::TooLarge {
            bytes: bytes.len() as u64,
            limit,
        });
    }
    Ok(bytes)
}

/// [`read_small`] as UTF-8 text.
pub fn read_small_text(path: &Path, limit: u64) -> Result<String, FileError> {
    String::from_utf8(read_small(path, limit)?).map_err(|e| FileError::NotUtf8 {
        offset: e.utf8_error().valid_up_to(),
    })
}
