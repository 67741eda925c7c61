//! The one reader of small input files (`wobble::file`, issue 26): what is not a small
//! regular file is refused from its type and size, before it is read — so a FIFO (whose
//! open would wait for a writer) and /dev/zero (endless) answer at once.
#![cfg(unix)]

use wobble::file::{read_small, read_small_text, FileError, MAX_INPUT_FILE};

#[test]
fn regular_files_within_the_limit_are_read_whole() {
    let dir = tempfile_dir();
    let f = dir.join("p.toml");
    std::fs::write(&f, "V = 3.5\n").unwrap();
    assert_eq!(read_small_text(&f, MAX_INPUT_FILE).unwrap(), "V = 3.5\n");
    // exactly at the limit is allowed, one byte over is not
    std::fs::write(&f, [b'#'; 16]).unwrap();
    assert_eq!(read_small(&f, 16).unwrap().len(), 16);
    assert_eq!(
        read_small(&f, 15).unwrap_err(),
        FileError::TooLarge {
            bytes: 16,
            limit: 15
        }
    );
    std::fs::write(&f, b"V = \xff").unwrap();
    assert_eq!(
        read_small_text(&f, MAX_INPUT_FILE).unwrap_err(),
        FileError::NotUtf8 { offset: 4 }
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn what_is_not_a_small_regular_file_is_refused_unread() {
    let dir = tempfile_dir();
    let fifo = dir.join("fifo");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    // no writer: an open for reading would block, so this returning at all is the test
    assert_eq!(
        read_small(&fifo, MAX_INPUT_FILE).unwrap_err(),
        FileError::NotRegular {
            kind: "a FIFO",
            limit: MAX_INPUT_FILE
        }
    );
    let e = read_small(std::path::Path::new("/dev/zero"), MAX_INPUT_FILE).unwrap_err();
    assert_eq!(
        e.to_string(),
        "not a regular file (a character device); give a regular file of at most 1024 KiB"
    );
    assert!(matches!(
        read_small(&dir, MAX_INPUT_FILE),
        Err(FileError::NotRegular {
            kind: "a folder",
            ..
        })
    ));
    // an 8 GiB sparse file: refused from its size (reading it would take minutes)
    let big = dir.join("run.json");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(8 << 30)
        .unwrap();
    assert_eq!(
        read_small(&big, MAX_INPUT_FILE).unwrap_err(),
        FileError::TooLarge {
            bytes: 8 << 30,
            limit: MAX_INPUT_FILE
        }
    );
    assert!(matches!(
        read_small(&dir.join("missing"), MAX_INPUT_FILE),
        Err(FileError::Io(_))
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A fresh folder under the system's temporary folder (the crate has no tempfile).
fn tempfile_dir() -> std::path::PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "wobble-file-test-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}
