//! Writes each finished frequency of a sweep to disk, and resumes from it.
//!
//! The file is JSON lines: a header `{"model": KEY}` naming the model (its
//! DOFs, parameters, load), then one line per finished frequency
//! `{"frequency_hz": f, "re": [..], "im": [..]}`, flushed as soon as written.
//! A rerun with the same key skips the frequencies already in the file; a file
//! written for another model is an error, so results never mix.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::StructureError;
use railnoise_core::c64;

#[derive(Serialize, Deserialize)]
struct Header {
    model: String,
}

#[derive(Serialize, Deserialize)]
struct Line {
    frequency_hz: f64,
    re: Vec<f64>,
    im: Vec<f64>,
}

/// A JSON-lines store of per-frequency complex results.
pub struct SweepStore {
    path: PathBuf,
    file: Mutex<std::fs::File>,
    done: Vec<(f64, Vec<c64>)>,
}

fn io(path: &Path, source: std::io::Error) -> StructureError {
    StructureError::Io {
        file: path.display().to_string(),
        source,
    }
}

/// A store that was read but does not hold what it must.
fn bad(path: &Path, message: impl std::fmt::Display) -> StructureError {
    StructureError::BadFile {
        file: path.display().to_string(),
        message: message.to_string(),
    }
}

impl SweepStore {
    /// Open (or create) the store at `path` for the model described by `key`.
    pub fn open(path: &Path, key: &str) -> Result<Self, StructureError> {
        let mut done = Vec::new();
        let mut ends_cleanly = true;
        if path.exists() {
            let text = std::fs::read_to_string(path).map_err(|e| io(path, e))?;
            ends_cleanly = text.is_empty() || text.ends_with('\n');
            let mut lines = text.lines();
            if let Some(first) = lines.next() {
                let h: Header = serde_json::from_str(first)
                    .map_err(|e| bad(path, format!("line 1: not a sweep header: {e}")))?;
                if h.model != key {
                    return Err(bad(
                        path,
                        format!(
                            "written for model \"{}\", not \"{key}\"; remove it or choose another output",
                            h.model
                        ),
                    ));
                }
                for (i, l) in lines.enumerate() {
                    // a line cut by an interrupt is dropped and recomputed
                    let Ok(r) = serde_json::from_str::<Line>(l) else {
                        tracing::warn!("{}: line {} unreadable, recomputed", path.display(), i + 2);
                        continue;
                    };
                    let v =
                        r.re.iter()
                            .zip(&r.im)
                            .map(|(a, b)| c64::new(*a, *b))
                            .collect();
                    done.push((r.frequency_hz, v));
                }
            }
        }
        if let Some(dir) = path.parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
            }
        }
        let fresh = done.is_empty();
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(!fresh)
            .truncate(fresh)
            .open(path)
            .map_err(|e| io(path, e))?;
        if !fresh && !ends_cleanly {
            writeln!(file).map_err(|e| io(path, e))?;
        }
        if fresh {
            let h =
                serde_json::to_string(&Header { model: key.into() }).map_err(|e| bad(path, e))?;
            writeln!(file, "{h}").map_err(|e| io(path, e))?;
        }
        Ok(Self {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            done,
        })
    }

    /// A result already on disk for `frequency_hz` (relative match 1e-12).
    pub fn get(&self, frequency_hz: f64) -> Option<&[c64]> {
        self.done
            .iter()
            .find(|(f, _)| (f - frequency_hz).abs() <= 1e-12 * frequency_hz.abs().max(1.0))
            .map(|(_, v)| v.as_slice())
    }

    /// Number of frequencies read back from disk.
    pub fn len_done(&self) -> usize {
        self.done.len()
    }

    /// Append one finished frequency and flush it.
    pub fn write(&self, frequency_hz: f64, values: &[c64]) -> Result<(), StructureError> {
        let line = Line {
            frequency_hz,
            re: values.iter().map(|v| v.re).collect(),
            im: values.iter().map(|v| v.im).collect(),
        };
        let s = serde_json::to_string(&line).map_err(|e| bad(&self.path, e))?;
        let mut f = self
            .file
            .lock()
            .map_err(|_| bad(&self.path, "writer poisoned"))?;
        writeln!(f, "{s}")
            .and_then(|_| f.flush())
            .map_err(|e| io(&self.path, e))
    }
}
