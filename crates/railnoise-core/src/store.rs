//! The artifact store: one content-addressed folder for every stage's output.
//!
//! Every stage of a run writes its output here under a [`StageKey`]: the stage's name and a
//! SHA-256 hash of everything that changes its content (the scenario fields and options the
//! stage reads, a version the stage bumps when its code changes the result, and the keys of
//! the upstream artifacts it reads). A rerun finds an artifact by its key; a changed input
//! gives another key, so a stale artifact is never read — it is simply not found.
//!
//! # Invariants
//!
//! * **Keys are stable** across runs, platforms and Rust versions: the inputs are serialised to
//!   canonical JSON (object keys sorted, `f64` printed shortest-round-trip) and hashed with
//!   SHA-256 together with the stage name, the version and the upstream keys.
//! * **Writes are atomic**: an artifact is written to a temporary file in the same folder,
//!   flushed to disk (`fsync`), then renamed over its final name, and the folder is synced.
//!   A killed run leaves either the whole artifact or none (a stray `*.tmp` at worst, which is
//!   never read and is removed by the next [`ArtifactStore::open`]).
//! * **Corruption is detected**: each file carries a header with its stage, its key hash, the
//!   payload's length and the payload's SHA-256. A file that fails any check, or whose payload
//!   does not parse as the requested type, is reported with `tracing::warn!`, moved aside
//!   (`*.corrupt`) and treated as absent, so the caller recomputes it.
//! * **One writer per folder, or many shards**: [`ArtifactStore::open`] takes an exclusive
//!   advisory lock (`flock`) on `<dir>/.lock`; a second process gets [`StoreError::Locked`].
//!   Opening the same folder twice within one process shares the lock. The shards of one run
//!   (`railnoise run --shard`, Slurm array tasks, MPI ranks) open it with
//!   [`ArtifactStore::open_shared`] instead: a shared lock, so they write side by side (each
//!   writes other keys, or the same bytes under the same key; every write is a rename of a
//!   file named by its writer's pid and a counter) while an exclusive run (the merge) waits
//!   for all of them to finish. A shared open leaves stray temporary files alone (another
//!   shard may be writing them); the next exclusive open removes them.
//!
//! # File format
//!
//! `<dir>/<stage>/<hash>.art`: one header line
//! `railnoise-artifact 2 <stage> <hash> <payload length> <payload sha256>\n`, then the payload,
//! the value in MessagePack (`rmp-serde`, structs as maps): every `f64` round-trips
//! bit-exactly, NaN and ±∞ included, which JSON cannot hold.
//! [`ArtifactStore::put_bytes`] stores a payload that has its own binary format (the aero
//! chain's accumulator state) as is, under the same header and checks.
//!
//! # Its users
//!
//! The `railnoise` stages and FE / aero bands, `railnoise::surface_velocity`,
//! `railnoise_structure::SweepStore` and `railnoise_helmholtz::sweep::ResultsStore`: one resume
//! format for the workspace (`docs/architecture.md` lists the stages and their keys).

use std::collections::HashMap;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock, Weak};

use fs4::FileExt;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use thiserror::Error;

/// The first word of every artifact file.
const MAGIC: &str = "railnoise-artifact";
/// The artifact file format's version.
const FORMAT_VERSION: u32 = 2;
/// Domain separation of the key hash (bump to invalidate every store at once).
const KEY_DOMAIN: &str = "railnoise-stage-key/1";

/// Errors of the artifact store. Each names the path and keeps the operating system's error.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum StoreError {
    /// A file-system operation failed.
    #[error("artifact store: cannot {action} {}", path.display())]
    Io {
        /// What was being done (`create the folder`, `write`, `rename`, ...).
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: io::Error,
    },
    /// Another process holds the store's lock.
    #[error(
        "artifact store {} is in use by another railnoise process (lock {} is held); \
         wait for it to finish or choose another output folder",
        dir.display(), lock.display()
    )]
    Locked {
        /// The store's folder.
        dir: PathBuf,
        /// The lock file.
        lock: PathBuf,
        /// The error of the lock attempt.
        #[source]
        source: io::Error,
    },
    /// A stage name that cannot be a folder name.
    #[error("stage name `{stage}` is not allowed; use 1–64 characters of a–z, 0–9, `_` and `-`")]
    StageName {
        /// The name given.
        stage: String,
    },
    /// A stage's inputs or output could not be serialised.
    #[error("stage `{stage}`: cannot serialise its {what}")]
    Serialize {
        /// The stage.
        stage: String,
        /// `inputs` or `output`.
        what: &'static str,
        /// The serialiser's error.
        #[source]
        source: SerializeError,
    },
}

/// The serialiser's error behind [`StoreError::Serialize`].
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SerializeError {
    /// Of the key's inputs (canonical JSON).
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// Of the artifact (MessagePack).
    #[error(transparent)]
    MessagePack(#[from] rmp_serde::encode::Error),
}

/// The address of one stage's artifact: the stage name and a stable hex hash of its inputs.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct StageKey {
    stage: String,
    hash: String,
}

impl StageKey {
    /// The key of stage `stage` at code version `version`, for `inputs` (every scenario field
    /// and option that changes the output) and the keys of the `upstream` artifacts it reads.
    ///
    /// Stable across runs, platforms and Rust versions: SHA-256 of the stage name, the
    /// version, the canonical JSON of `inputs` (object keys sorted) and the upstream keys in
    /// the order given.
    pub fn new(
        stage: &str,
        version: u32,
        inputs: &impl Serialize,
        upstream: &[&StageKey],
    ) -> Result<StageKey, StoreError> {
        check_stage_name(stage)?;
        let serialise = |source: serde_json::Error| StoreError::Serialize {
            stage: stage.to_string(),
            what: "inputs",
            source: source.into(),
        };
        // Through `Value`: its maps are sorted, so a `HashMap` in the inputs hashes the same
        // whatever its iteration order.
        let value = serde_json::to_value(inputs).map_err(serialise)?;
        let canonical = serde_json::to_vec(&value).map_err(serialise)?;
        let mut h = Sha256::new();
        // Length-prefixed fields, so no two different inputs give the same byte stream.
        for field in [
            KEY_DOMAIN.as_bytes(),
            stage.as_bytes(),
            &version.to_le_bytes(),
        ] {
            h.update((field.len() as u64).to_le_bytes());
            h.update(field);
        }
        h.update((canonical.len() as u64).to_le_bytes());
        h.update(&canonical);
        h.update((upstream.len() as u64).to_le_bytes());
        for up in upstream {
            for field in [up.stage.as_bytes(), up.hash.as_bytes()] {
                h.update((field.len() as u64).to_le_bytes());
                h.update(field);
            }
        }
        Ok(StageKey {
            stage: stage.to_string(),
            hash: hex(&h.finalize()),
        })
    }

    /// The stage's name.
    pub fn stage(&self) -> &str {
        &self.stage
    }

    /// The hash, 64 lowercase hex digits.
    pub fn hash(&self) -> &str {
        &self.hash
    }

    /// The first 12 hex digits, for messages and listings.
    pub fn short(&self) -> &str {
        self.hash.get(..12).unwrap_or(&self.hash)
    }
}

impl std::fmt::Display for StageKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.stage, self.short())
    }
}

/// A stable hex SHA-256 of `value`'s MessagePack bytes: the content of a large input (a
/// mesh) for a [`StageKey`], without its canonical JSON.
pub fn content_hash(value: &impl Serialize) -> Result<String, StoreError> {
    let bytes = rmp_serde::to_vec(value).map_err(|source| StoreError::Serialize {
        stage: "content".into(),
        what: "inputs",
        source: source.into(),
    })?;
    Ok(sha256_hex(&bytes))
}

/// An incremental SHA-256 of a large input's content (a structure's matrices) for a
/// [`StageKey`], fed slice by slice without a serialised copy. Each slice is hashed with its
/// length first, so no two different sequences of slices give the same stream.
#[derive(Debug, Clone, Default)]
pub struct ContentHasher(Sha256);

impl ContentHasher {
    /// An empty hasher.
    pub fn new() -> ContentHasher {
        ContentHasher::default()
    }

    /// Add `values` (each as its IEEE-754 bits, little-endian).
    pub fn f64s(&mut self, values: &[f64]) -> &mut ContentHasher {
        self.0.update((values.len() as u64).to_le_bytes());
        for v in values {
            self.0.update(v.to_le_bytes());
        }
        self
    }

    /// Add `values` (each as a little-endian u64).
    pub fn usizes(&mut self, values: &[usize]) -> &mut ContentHasher {
        self.0.update((values.len() as u64).to_le_bytes());
        for &v in values {
            self.0.update((v as u64).to_le_bytes());
        }
        self
    }

    /// Add `text`.
    pub fn text(&mut self, text: &str) -> &mut ContentHasher {
        self.0.update((text.len() as u64).to_le_bytes());
        self.0.update(text.as_bytes());
        self
    }

    /// The hash, 64 lowercase hex digits.
    pub fn finish(&self) -> String {
        hex(&self.0.clone().finalize())
    }
}

fn check_stage_name(stage: &str) -> Result<(), StoreError> {
    let ok = !stage.is_empty()
        && stage.len() <= 64
        && stage
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_' || b == b'-');
    if ok {
        Ok(())
    } else {
        Err(StoreError::StageName {
            stage: stage.to_string(),
        })
    }
}

fn hex(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 16] = b"0123456789abcdef";
    let mut s = String::with_capacity(2 * bytes.len());
    for b in bytes {
        s.push(DIGITS[usize::from(b >> 4)] as char);
        s.push(DIGITS[usize::from(b & 0x0f)] as char);
    }
    s
}

fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// The exclusive lock on one store folder, shared by every [`ArtifactStore`] of this process
/// that opened it; released when the last one is dropped (or when the process dies).
#[derive(Debug)]
struct DirLock {
    file: File,
    key: (PathBuf, bool),
}

impl Drop for DirLock {
    fn drop(&mut self) {
        // Closing the file releases the flock; unlock explicitly so the release does not wait
        // for other handles of the file. A failure here only delays the release to the exit.
        let _ = FileExt::unlock(&self.file);
        if let Ok(mut held) = held_locks().lock() {
            if held.get(&self.key).is_some_and(|w| w.strong_count() == 0) {
                held.remove(&self.key);
            }
        }
    }
}

/// The locks this process holds, by (canonical folder, shared).
type HeldLocks = Mutex<HashMap<(PathBuf, bool), Weak<DirLock>>>;

fn held_locks() -> &'static HeldLocks {
    static HELD: OnceLock<HeldLocks> = OnceLock::new();
    HELD.get_or_init(|| Mutex::new(HashMap::new()))
}

/// A content-addressed folder of stage artifacts (see the module documentation).
#[derive(Debug, Clone)]
pub struct ArtifactStore {
    dir: PathBuf,
    _lock: Arc<DirLock>,
}

static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

impl ArtifactStore {
    /// Open (creating it if needed) the store in `dir` and take its lock.
    ///
    /// Fails with [`StoreError::Locked`] if another process holds it. Removes the temporary
    /// files a killed writer may have left.
    pub fn open(dir: &Path) -> Result<ArtifactStore, StoreError> {
        let store = Self::open_with(dir, false)?;
        store.remove_stray_tmp();
        Ok(store)
    }

    /// Open (creating it if needed) the store in `dir` as one of several shards writing to it
    /// at once: a shared lock (see the module documentation). Fails with
    /// [`StoreError::Locked`] while an exclusive [`open`](Self::open) holds it.
    pub fn open_shared(dir: &Path) -> Result<ArtifactStore, StoreError> {
        Self::open_with(dir, true)
    }

    fn open_with(dir: &Path, shared: bool) -> Result<ArtifactStore, StoreError> {
        fs::create_dir_all(dir).map_err(|source| StoreError::Io {
            action: "create the folder",
            path: dir.to_path_buf(),
            source,
        })?;
        let canonical = fs::canonicalize(dir).map_err(|source| StoreError::Io {
            action: "resolve the folder",
            path: dir.to_path_buf(),
            source,
        })?;
        let lock = {
            let mut held = held_locks().lock().unwrap_or_else(|p| p.into_inner());
            let key = (canonical, shared);
            match held.get(&key).and_then(Weak::upgrade) {
                Some(lock) => lock,
                None => {
                    let lock = Arc::new(take_lock(dir, key.clone())?);
                    held.insert(key, Arc::downgrade(&lock));
                    lock
                }
            }
        };
        Ok(ArtifactStore {
            dir: dir.to_path_buf(),
            _lock: lock,
        })
    }

    /// The store's folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where the artifact of `key` lives (whether or not it exists).
    pub fn path_of(&self, key: &StageKey) -> PathBuf {
        self.dir.join(&key.stage).join(format!("{}.art", key.hash))
    }

    /// Whether an artifact for `key` is on disk. Cheap: it does not read or verify the file
    /// (a corrupted file counts as present until [`get`](Self::get) finds it out).
    pub fn contains(&self, key: &StageKey) -> bool {
        self.path_of(key).is_file()
    }

    /// The artifact of `key`, or `None` if it is absent or corrupted (a corrupted file is
    /// reported with a warning and moved aside to `*.corrupt`, so the caller recomputes it).
    pub fn get<T: DeserializeOwned>(&self, key: &StageKey) -> Result<Option<T>, StoreError> {
        let Some(payload) = self.get_bytes(key)? else {
            return Ok(None);
        };
        match rmp_serde::from_slice(&payload) {
            Ok(value) => Ok(Some(value)),
            Err(e) => {
                self.set_aside(key, &format!("payload does not parse: {e}"))?;
                Ok(None)
            }
        }
    }

    /// The raw payload of `key` (stored with [`put_bytes`](Self::put_bytes)), checked like
    /// [`get`](Self::get): `None` if absent or corrupted (warned and moved aside).
    pub fn get_bytes(&self, key: &StageKey) -> Result<Option<Vec<u8>>, StoreError> {
        let path = self.path_of(key);
        let mut bytes = match fs::read(&path) {
            Ok(b) => b,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
            Err(source) => {
                return Err(StoreError::Io {
                    action: "read",
                    path,
                    source,
                })
            }
        };
        match verify(key, &bytes) {
            Ok(start) => {
                bytes.drain(..start);
                Ok(Some(bytes))
            }
            Err(problem) => {
                self.set_aside(key, &problem)?;
                Ok(None)
            }
        }
    }

    /// Warn that the artifact of `key` is corrupted and move it aside (`*.art.corrupt`).
    fn set_aside(&self, key: &StageKey, problem: &str) -> Result<(), StoreError> {
        let path = self.path_of(key);
        let aside = path.with_extension("art.corrupt");
        tracing::warn!(
            "artifact {} ({}) is corrupted: {problem}; recomputing it (the bad file is kept as {})",
            key,
            path.display(),
            aside.display()
        );
        fs::rename(&path, &aside).map_err(|source| StoreError::Io {
            action: "move aside the corrupted artifact",
            path,
            source,
        })
    }

    /// Store `value` as the artifact of `key`, atomically (temporary file, fsync, rename).
    pub fn put<T: Serialize>(&self, key: &StageKey, value: &T) -> Result<(), StoreError> {
        let payload = rmp_serde::to_vec_named(value).map_err(|source| StoreError::Serialize {
            stage: key.stage.clone(),
            what: "output",
            source: source.into(),
        })?;
        self.put_bytes(key, &payload)
    }

    /// Store the raw `payload` (a state that has its own binary format) as the artifact of
    /// `key`, with the same header, checksum and atomic write as [`put`](Self::put).
    pub fn put_bytes(&self, key: &StageKey, payload: &[u8]) -> Result<(), StoreError> {
        check_stage_name(&key.stage)?;
        let header = format!(
            "{MAGIC} {FORMAT_VERSION} {} {} {} {}\n",
            key.stage,
            key.hash,
            payload.len(),
            sha256_hex(payload)
        );
        let folder = self.dir.join(&key.stage);
        fs::create_dir_all(&folder).map_err(|source| StoreError::Io {
            action: "create the folder",
            path: folder.clone(),
            source,
        })?;
        let path = self.path_of(key);
        let tmp = folder.join(format!(
            ".{}.{}.{}.tmp",
            key.hash,
            std::process::id(),
            TMP_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let io = |action, path: &Path| {
            let path = path.to_path_buf();
            move |source| StoreError::Io {
                action,
                path,
                source,
            }
        };
        let written = (|| {
            let mut f = File::create(&tmp).map_err(io("create", &tmp))?;
            f.write_all(header.as_bytes()).map_err(io("write", &tmp))?;
            f.write_all(payload).map_err(io("write", &tmp))?;
            f.sync_all().map_err(io("sync", &tmp))?;
            drop(f);
            fs::rename(&tmp, &path).map_err(io("rename into place", &path))
        })();
        if written.is_err() {
            let _ = fs::remove_file(&tmp);
        }
        written?;
        // Make the rename itself durable (a no-op where folders cannot be opened).
        if let Ok(d) = File::open(&folder) {
            let _ = d.sync_all();
        }
        Ok(())
    }

    /// The artifact of `key` if stored and sound, else `compute()`'s value, stored.
    pub fn get_or_compute<T, E>(
        &self,
        key: &StageKey,
        compute: impl FnOnce() -> Result<T, E>,
    ) -> Result<T, E>
    where
        T: Serialize + DeserializeOwned,
        E: From<StoreError>,
    {
        if let Some(v) = self.get(key)? {
            return Ok(v);
        }
        let v = compute()?;
        self.put(key, &v)?;
        Ok(v)
    }

    /// Remove the artifact of `key`, if present.
    pub fn remove(&self, key: &StageKey) -> Result<(), StoreError> {
        let path = self.path_of(key);
        match fs::remove_file(&path) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
            Err(source) => Err(StoreError::Io {
                action: "remove",
                path,
                source,
            }),
        }
    }

    /// Remove every artifact of stage `stage` but those of `keep` (a state that only its
    /// latest versions answer for, such as a checkpoint's). Moved-aside `*.corrupt` files are
    /// left for inspection.
    pub fn retain(&self, stage: &str, keep: &[&StageKey]) -> Result<(), StoreError> {
        check_stage_name(stage)?;
        let folder = self.dir.join(stage);
        let files = match fs::read_dir(&folder) {
            Ok(f) => f,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
            Err(source) => {
                return Err(StoreError::Io {
                    action: "list",
                    path: folder,
                    source,
                })
            }
        };
        for f in files.flatten() {
            let name = f.file_name();
            let Some(hash) = name.to_str().and_then(|n| n.strip_suffix(".art")) else {
                continue;
            };
            if keep.iter().any(|k| k.stage == stage && k.hash == hash) {
                continue;
            }
            match fs::remove_file(f.path()) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                Err(source) => {
                    return Err(StoreError::Io {
                        action: "remove",
                        path: f.path(),
                        source,
                    })
                }
            }
        }
        Ok(())
    }

    /// Temporary files of a killed writer: never read, removed at open (we hold the lock, so
    /// no other writer is using them).
    fn remove_stray_tmp(&self) {
        let Ok(stages) = fs::read_dir(&self.dir) else {
            return;
        };
        for stage in stages.flatten() {
            let Ok(files) = fs::read_dir(stage.path()) else {
                continue;
            };
            for f in files.flatten() {
                let name = f.file_name();
                let name = name.to_string_lossy();
                if name.starts_with('.') && name.ends_with(".tmp") {
                    let _ = fs::remove_file(f.path());
                }
            }
        }
    }
}

fn take_lock(dir: &Path, key: (PathBuf, bool)) -> Result<DirLock, StoreError> {
    let lock = dir.join(".lock");
    let file = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock)
        .map_err(|source| StoreError::Io {
            action: "open the lock file",
            path: lock.clone(),
            source,
        })?;
    let taken = if key.1 {
        FileExt::try_lock_shared(&file)
    } else {
        FileExt::try_lock(&file)
    };
    match taken {
        Ok(()) => Ok(DirLock { file, key }),
        Err(e) => Err(StoreError::Locked {
            dir: dir.to_path_buf(),
            lock,
            source: e.into(),
        }),
    }
}

/// Check one artifact file; the offset of its payload, or what is wrong (for the warning).
fn verify(key: &StageKey, bytes: &[u8]) -> Result<usize, String> {
    let newline = bytes
        .iter()
        .position(|&b| b == b'\n')
        .ok_or("no header line")?;
    let (header, rest) = bytes.split_at(newline);
    let payload = rest.get(1..).unwrap_or_default();
    let header = std::str::from_utf8(header).map_err(|_| "the header is not text")?;
    let fields: Vec<&str> = header.split(' ').collect();
    let [magic, format, stage, hash, len, sum] = fields.as_slice() else {
        return Err(format!("malformed header ({} fields)", fields.len()));
    };
    if *magic != MAGIC {
        return Err("not a railnoise artifact".into());
    }
    if *format != FORMAT_VERSION.to_string() {
        return Err(format!("file format {format}, expected {FORMAT_VERSION}"));
    }
    if *stage != key.stage || *hash != key.hash {
        return Err(format!("the header names {stage}/{hash}"));
    }
    if *len != payload.len().to_string() {
        return Err(format!(
            "payload is {} bytes, the header says {len} (truncated?)",
            payload.len()
        ));
    }
    if *sum != sha256_hex(payload) {
        return Err("payload checksum mismatch".into());
    }
    Ok(newline + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "railnoise-store-{name}-{}-{}",
            std::process::id(),
            TMP_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = fs::remove_dir_all(&d);
        d
    }

    #[derive(Serialize)]
    struct In {
        stiffness: f64,
        name: &'static str,
    }

    #[test]
    fn key_is_stable_and_covers_every_input() {
        let a = StageKey::new(
            "track",
            1,
            &In {
                stiffness: 3.5e7,
                name: "x",
            },
            &[],
        )
        .unwrap();
        assert_eq!(
            a.hash(),
            StageKey::new(
                "track",
                1,
                &In {
                    stiffness: 3.5e7,
                    name: "x"
                },
                &[]
            )
            .unwrap()
            .hash()
        );
        assert_eq!(a.hash().len(), 64);
        let stiffer = StageKey::new(
            "track",
            1,
            &In {
                stiffness: 3.5e9,
                name: "x",
            },
            &[],
        )
        .unwrap();
        let v2 = StageKey::new(
            "track",
            2,
            &In {
                stiffness: 3.5e7,
                name: "x",
            },
            &[],
        )
        .unwrap();
        let other_stage = StageKey::new(
            "wheel",
            1,
            &In {
                stiffness: 3.5e7,
                name: "x",
            },
            &[],
        )
        .unwrap();
        let with_up = StageKey::new(
            "track",
            1,
            &In {
                stiffness: 3.5e7,
                name: "x",
            },
            &[&other_stage],
        )
        .unwrap();
        for k in [&stiffer, &v2, &other_stage, &with_up] {
            assert_ne!(k.hash(), a.hash(), "{k}");
        }
    }

    #[test]
    fn key_of_a_map_does_not_depend_on_insertion_order() {
        let mut m1 = HashMap::new();
        let mut m2 = HashMap::new();
        for i in 0..50 {
            m1.insert(format!("k{i}"), i);
        }
        for i in (0..50).rev() {
            m2.insert(format!("k{i}"), i);
        }
        let a = StageKey::new("m", 1, &m1, &[]).unwrap();
        let b = StageKey::new("m", 1, &m2, &[]).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn key_hash_is_pinned_across_platforms() {
        // SHA-256 over the documented byte layout (each field as u64-LE length + bytes:
        // KEY_DOMAIN, stage, version u32-LE, canonical JSON `[1.5,-0.0,1e+300]`; then the
        // upstream count 0), computed independently with Python's hashlib. It must never
        // change silently: every user's store would be invalidated.
        let k = StageKey::new("geometry", 1, &[1.5_f64, -0.0, 1e300], &[]).unwrap();
        let again = StageKey::new("geometry", 1, &[1.5_f64, -0.0, 1e300], &[]).unwrap();
        assert_eq!(k, again);
        assert_eq!(
            k.hash(),
            "78bc2c45c1697358c2c289b35f0a8fed5ab53aecaa14ba0319d52505853c9be3",
            "update the pinned value only with a KEY_DOMAIN bump"
        );
    }

    #[test]
    fn bad_stage_name_is_refused() {
        for bad in ["", "Track", "a/b", "..", "x y"] {
            assert!(matches!(
                StageKey::new(bad, 1, &(), &[]),
                Err(StoreError::StageName { .. })
            ));
        }
    }

    #[test]
    fn put_get_round_trip_is_bit_exact() {
        let dir = tmpdir("roundtrip");
        let store = ArtifactStore::open(&dir).unwrap();
        let key = StageKey::new("bands", 1, &"in", &[]).unwrap();
        assert!(!store.contains(&key));
        assert_eq!(store.get::<Vec<f64>>(&key).unwrap(), None);
        let v = vec![
            0.1_f64,
            1.0 / 3.0,
            f64::MIN_POSITIVE,
            1e-310,
            -2.5e300,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        store.put(&key, &v).unwrap();
        assert!(store.contains(&key));
        let back: Vec<f64> = store.get(&key).unwrap().unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&v));
        drop(store);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn corrupted_artifacts_are_detected_and_moved_aside() {
        let dir = tmpdir("corrupt");
        let store = ArtifactStore::open(&dir).unwrap();
        let key = StageKey::new("bands", 1, &"in", &[]).unwrap();
        let v = vec![1.0_f64, 2.0, 3.0];
        let path = store.path_of(&key);
        let good = {
            store.put(&key, &v).unwrap();
            fs::read(&path).unwrap()
        };
        // A flipped payload byte, a truncation, an empty file, another key's file, garbage.
        let mut flipped = good.clone();
        let last = flipped.len() - 1;
        flipped[last] ^= 0x01;
        let other = StageKey::new("bands", 1, &"other", &[]).unwrap();
        store.put(&other, &v).unwrap();
        let cases: Vec<Vec<u8>> = vec![
            flipped,
            good[..good.len() - 3].to_vec(),
            Vec::new(),
            fs::read(store.path_of(&other)).unwrap(),
            b"\x00\xff garbage\n\x92\x01\x02".to_vec(),
        ];
        for (i, bad) in cases.into_iter().enumerate() {
            fs::write(&path, &bad).unwrap();
            assert_eq!(store.get::<Vec<f64>>(&key).unwrap(), None, "case {i}");
            assert!(!path.exists(), "case {i}: not moved aside");
            assert!(path.with_extension("art.corrupt").exists(), "case {i}");
        }
        // A sound file of another type is a parse failure: recomputed too.
        store.put(&key, &"a string").unwrap();
        assert_eq!(store.get::<Vec<f64>>(&key).unwrap(), None);
        // The good file reads back.
        fs::write(&path, &good).unwrap();
        assert_eq!(store.get::<Vec<f64>>(&key).unwrap(), Some(v));
        drop(store);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn get_or_compute_computes_once() {
        let dir = tmpdir("goc");
        let store = ArtifactStore::open(&dir).unwrap();
        let key = StageKey::new("s", 1, &1, &[]).unwrap();
        let mut calls = 0;
        for _ in 0..3 {
            let v: u32 = store
                .get_or_compute(&key, || {
                    calls += 1;
                    Ok::<_, StoreError>(7)
                })
                .unwrap();
            assert_eq!(v, 7);
        }
        assert_eq!(calls, 1);
        drop(store);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn stray_tmp_files_are_removed_at_open() {
        let dir = tmpdir("tmp");
        let store = ArtifactStore::open(&dir).unwrap();
        let key = StageKey::new("s", 1, &1, &[]).unwrap();
        store.put(&key, &1).unwrap();
        let stray = dir.join("s").join(".abc.1.2.tmp");
        fs::write(&stray, b"half").unwrap();
        drop(store);
        let store = ArtifactStore::open(&dir).unwrap();
        assert!(!stray.exists());
        assert_eq!(store.get::<i32>(&key).unwrap(), Some(1));
        drop(store);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn one_process_shares_the_lock_and_releases_it() {
        let dir = tmpdir("lock");
        let a = ArtifactStore::open(&dir).unwrap();
        let b = ArtifactStore::open(&dir).unwrap();
        // Another open file description (as another process would have) is refused.
        let f = File::open(dir.join(".lock")).unwrap();
        let busy = |f: &File| matches!(FileExt::try_lock(f), Err(fs4::TryLockError::WouldBlock));
        assert!(busy(&f));
        drop(a);
        assert!(busy(&f));
        drop(b);
        FileExt::try_lock(&f).unwrap();
        // While this handle holds it, opening the store is refused with Locked.
        assert!(matches!(
            ArtifactStore::open(&dir),
            Err(StoreError::Locked { .. })
        ));
        FileExt::unlock(&f).unwrap();
        drop(f);
        assert!(ArtifactStore::open(&dir).is_ok());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn shards_share_the_lock_and_an_exclusive_open_waits_for_them() {
        let dir = tmpdir("shared");
        let a = ArtifactStore::open_shared(&dir).unwrap();
        // another process's shard (another open file description) takes a shared lock too
        let f = File::open(dir.join(".lock")).unwrap();
        FileExt::try_lock_shared(&f).unwrap();
        // a shared open keeps another shard's temporary file
        let key = StageKey::new("s", 1, &1, &[]).unwrap();
        a.put(&key, &1).unwrap();
        let busy = dir.join("s").join(".abc.1.2.tmp");
        fs::write(&busy, b"half").unwrap();
        let b = ArtifactStore::open_shared(&dir).unwrap();
        assert!(busy.exists());
        assert_eq!(b.get::<i32>(&key).unwrap(), Some(1));
        // an exclusive open (the merge) is refused while any shard holds it
        drop((a, b));
        assert!(matches!(
            ArtifactStore::open(&dir),
            Err(StoreError::Locked { .. })
        ));
        FileExt::unlock(&f).unwrap();
        // ... and a shard is refused while the merge holds it
        let merge = ArtifactStore::open(&dir).unwrap();
        assert!(
            !busy.exists(),
            "the exclusive open removes stray temporary files"
        );
        assert!(matches!(
            FileExt::try_lock_shared(&f),
            Err(fs4::TryLockError::WouldBlock)
        ));
        drop(merge);
        drop(f);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn raw_payloads_are_checked_and_retain_keeps_only_the_given_keys() {
        let dir = tmpdir("raw");
        let store = ArtifactStore::open(&dir).unwrap();
        let keys: Vec<StageKey> = (0..3)
            .map(|i| StageKey::new("state", 1, &i, &[]).unwrap())
            .collect();
        let bytes = |i: u8| vec![i, 0xff, 0x00, b'\n', 7];
        for (i, k) in keys.iter().enumerate() {
            store.put_bytes(k, &bytes(i as u8)).unwrap();
        }
        assert_eq!(store.get_bytes(&keys[1]).unwrap(), Some(bytes(1)));
        // a flipped byte is detected and moved aside
        let path = store.path_of(&keys[2]);
        let mut bad = fs::read(&path).unwrap();
        let last = bad.len() - 1;
        bad[last] ^= 0x10;
        fs::write(&path, &bad).unwrap();
        assert_eq!(store.get_bytes(&keys[2]).unwrap(), None);
        assert!(path.with_extension("art.corrupt").exists());
        store.put_bytes(&keys[2], &bytes(2)).unwrap();
        store.retain("state", &[&keys[0], &keys[2]]).unwrap();
        assert!(store.contains(&keys[0]) && store.contains(&keys[2]));
        assert!(!store.contains(&keys[1]));
        assert!(path.with_extension("art.corrupt").exists(), "kept aside");
        store.retain("absent-stage", &[]).unwrap();
        drop(store);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn content_hash_is_stable_and_sensitive() {
        let a = content_hash(&vec![1.0_f64, 2.0]).unwrap();
        assert_eq!(a, content_hash(&vec![1.0_f64, 2.0]).unwrap());
        assert_ne!(
            a,
            content_hash(&vec![1.0_f64, 2.000_000_000_000_001]).unwrap()
        );
        assert_eq!(a.len(), 64);
    }

    #[test]
    fn content_hasher_separates_slices_and_values() {
        let h = |f: &dyn Fn(&mut ContentHasher)| {
            let mut c = ContentHasher::new();
            f(&mut c);
            c.finish()
        };
        let a = h(&|c| {
            c.f64s(&[1.0, 2.0]).usizes(&[3]);
        });
        assert_eq!(a.len(), 64);
        assert_eq!(
            a,
            h(&|c| {
                c.f64s(&[1.0, 2.0]).usizes(&[3]);
            })
        );
        for other in [
            h(&|c| {
                c.f64s(&[1.0]).f64s(&[2.0]).usizes(&[3]);
            }),
            h(&|c| {
                c.f64s(&[1.0, 2.0 + f64::EPSILON * 2.0]).usizes(&[3]);
            }),
            h(&|c| {
                c.f64s(&[1.0, 2.0]).usizes(&[4]);
            }),
            h(&|c| {
                c.f64s(&[1.0, 2.0]).usizes(&[3]).text("");
            }),
        ] {
            assert_ne!(a, other);
        }
    }
}
