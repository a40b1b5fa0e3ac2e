//! Output folders: created with errors that name the path, and locked against a second writer.
//!
//! Every command that writes into an `--out` folder goes through [`prepare_dir`] (a file
//! or a dangling symlink where the folder should be is an error naming it; a symlink to a
//! folder is followed) and, when a rerun resumes from what is there, holds an
//! [`OutputLock`] for as long as it writes.

use std::path::{Path, PathBuf};

use thiserror::Error;

/// Errors preparing an output folder.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The operating system refused an operation on a path.
    #[error("{path}: cannot {action}: {source}")]
    Io {
        /// The path.
        path: String,
        /// What was being done ("create the folder", "lock", …).
        action: &'static str,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// Something other than a folder is where the output folder should be.
    #[error("{path} is {what}, not a folder; give another --out")]
    NotAFolder {
        /// The path.
        path: String,
        /// "a file", "a dangling symbolic link", …
        what: &'static str,
    },
    /// Another process holds the folder's lock.
    #[error(
        "{path} is in use by another railnoise process (lock file {lock}); wait for it to \
         finish or give another --out"
    )]
    Locked {
        /// The folder.
        path: String,
        /// The lock file.
        lock: String,
    },
}

/// Create `dir` (and its parents) if needed; refuse a file or a dangling symlink in its place.
pub fn prepare_dir(dir: &Path) -> Result<PathBuf, OutputError> {
    let shown = || dir.display().to_string();
    match std::fs::symlink_metadata(dir) {
        Ok(m) if m.file_type().is_symlink() => match std::fs::metadata(dir) {
            Ok(t) if t.is_dir() => {}
            Ok(_) => {
                return Err(OutputError::NotAFolder {
                    path: shown(),
                    what: "a symbolic link to a file",
                })
            }
            Err(_) => {
                return Err(OutputError::NotAFolder {
                    path: shown(),
                    what: "a dangling symbolic link",
                })
            }
        },
        Ok(m) if !m.is_dir() => {
            return Err(OutputError::NotAFolder {
                path: shown(),
                what: "a file",
            })
        }
        Ok(_) => {}
        Err(_) => {
            // A parent that is a file gives ENOTDIR: name the part that is in the way.
            if let Some(file) = dir
                .ancestors()
                .skip(1)
                .find(|a| !a.as_os_str().is_empty() && a.is_file())
            {
                return Err(OutputError::NotAFolder {
                    path: file.display().to_string(),
                    what: "a file",
                });
            }
            std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
                path: shown(),
                action: "create the folder",
                source,
            })?;
        }
    }
    Ok(dir.to_path_buf())
}

/// An exclusive advisory lock on an output folder (`<dir>/.railnoise.lock`), released when
/// dropped or when the process dies (also by SIGKILL: the kernel drops `flock` locks, so a
/// killed run never leaves a stale lock behind).
#[derive(Debug)]
pub struct OutputLock {
    _file: std::fs::File,
    path: PathBuf,
}

impl OutputLock {
    /// Take the lock of `dir` (which must exist), or fail at once if another process holds it.
    pub fn acquire(dir: &Path) -> Result<OutputLock, OutputError> {
        use std::io::Write as _;
        let path = dir.join(".railnoise.lock");
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .map_err(|source| OutputError::Io {
                path: path.display().to_string(),
                action: "open the lock file",
                source,
            })?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(OutputError::Locked {
                    path: dir.display().to_string(),
                    lock: path.display().to_string(),
                })
            }
            Err(std::fs::TryLockError::Error(source)) => {
                return Err(OutputError::Io {
                    path: path.display().to_string(),
                    action: "lock",
                    source,
                })
            }
        }
        // The holder's process id, for a human who finds the file.
        let _ = file.set_len(0);
        let _ = writeln!(file, "{}", std::process::id());
        Ok(OutputLock { _file: file, path })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}
