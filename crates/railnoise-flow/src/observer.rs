//! Snapshots, observers (probes, VTK files), checkpoints and the run loop.

use crate::error::FlowError;
use crate::grid::Grid;
use crate::solver::{FlowSolver, StepReport};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// One instant of the flow, as observers see it: cell-centred fields on the grid.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot<'a> {
    /// Steps taken.
    pub step: u64,
    /// Time, s.
    pub time: f64,
    /// The grid (cell centres via [`Grid::cell_centre`] with 1-based indices).
    pub grid: &'a Grid,
    /// Velocity at the interior cell centres, m/s, x fastest (`i + nx(j + ny k)`, 0-based).
    pub velocity: &'a [[f64; 3]],
    /// Pressure at the interior cell centres, Pa, same order.
    pub pressure: &'a [f64],
    /// Density, kg/m³.
    pub density: f64,
}

impl Snapshot<'_> {
    /// Trilinear interpolation of the cell-centred velocity and pressure at `x` (clamped to the box).
    pub fn sample(&self, x: [f64; 3]) -> ([f64; 3], f64) {
        let g = self.grid;
        let n = [g.nx, g.ny, g.nz];
        let mut lo = [0usize; 3];
        let mut w = [0.0f64; 3];
        for d in 0..2 {
            let h = if d == 0 { g.dx } else { g.dy };
            let t = ((x[d] - g.origin[d]) / h - 0.5).clamp(0.0, (n[d] - 1) as f64);
            lo[d] = (t.floor() as usize).min(n[d].saturating_sub(2));
            w[d] = if n[d] > 1 { t - lo[d] as f64 } else { 0.0 };
        }
        if g.nz > 1 {
            let zc = |k: usize| g.zc(k + 1);
            let mut k = 0;
            while k + 2 < g.nz && zc(k + 1) <= x[2] {
                k += 1;
            }
            lo[2] = k;
            w[2] = ((x[2] - zc(k)) / (zc(k + 1) - zc(k))).clamp(0.0, 1.0);
        }
        let mut u = [0.0; 3];
        let mut p = 0.0;
        for c in 0..8usize {
            let off = [c & 1, (c >> 1) & 1, (c >> 2) & 1];
            let mut wt = 1.0;
            let mut ijk = [0usize; 3];
            for d in 0..3 {
                ijk[d] = (lo[d] + off[d]).min(n[d] - 1);
                wt *= if off[d] == 1 { w[d] } else { 1.0 - w[d] };
            }
            if wt == 0.0 {
                continue;
            }
            let q = ijk[0] + n[0] * (ijk[1] + n[1] * ijk[2]);
            for d in 0..3 {
                u[d] += wt * self.velocity[q][d];
            }
            p += wt * self.pressure[q];
        }
        (u, p)
    }
}

/// Receives each snapshot of a run (the Lighthill accumulator, probes, VTK writers).
///
/// [`run`] calls [`FlowObserver::start`] once with the step the run starts from (0, or the
/// checkpoint's step on resume), [`FlowObserver::observe`] after each snapshot step,
/// [`FlowObserver::flush`] just before each checkpoint is written and
/// [`FlowObserver::finish`] at the end. An observer that writes files keeps them exact under
/// interruption by making everything up to a checkpoint durable in `flush` and dropping
/// whatever lies after the checkpoint's step in `start`; an observer that accumulates in
/// memory must persist its state in `flush` and restore it in `start`.
pub trait FlowObserver {
    /// Called once before the first step: the run starts at `step` (the checkpoint's step when
    /// resuming, else 0) with a snapshot every `snapshot_every` steps.
    fn start(&mut self, step: u64, snapshot_every: u64) -> Result<(), FlowError> {
        let _ = (step, snapshot_every);
        Ok(())
    }
    /// Called after each snapshot step.
    fn observe(&mut self, snapshot: &Snapshot<'_>) -> Result<(), FlowError>;
    /// Called before each checkpoint: everything observed so far must be on disk.
    fn flush(&mut self) -> Result<(), FlowError> {
        Ok(())
    }
    /// Called once at the end of the run.
    fn finish(&mut self) -> Result<(), FlowError> {
        self.flush()
    }
}

fn io_err(path: &Path, source: std::io::Error) -> FlowError {
    FlowError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Write `bytes` to `path` through a temporary file and a rename, so that a reader (or a
/// resumed run) sees the old or the new content, never a torn file.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FlowError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    {
        let mut f = std::fs::File::create(&tmp).map_err(|e| io_err(&tmp, e))?;
        f.write_all(bytes).map_err(|e| io_err(&tmp, e))?;
        f.sync_data().map_err(|e| io_err(&tmp, e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| io_err(path, e))
}

/// Velocity and pressure at fixed points, one CSV row per snapshot:
/// `step,time,<name>_u,<name>_v,<name>_w,<name>_p,...` (m/s, Pa).
///
/// On [`FlowObserver::start`] at step S the file keeps its header and the rows of steps ≤ S
/// (a row after S, or a torn last line, came from after the checkpoint and is cut), and the
/// rows kept must end at the last snapshot step ≤ S: a resumed run repeats and loses no row.
/// [`FlowObserver::flush`] makes the rows durable before each checkpoint.
pub struct ProbeWriter {
    path: PathBuf,
    probes: Vec<(String, [f64; 3])>,
    header: String,
    out: std::io::BufWriter<std::fs::File>,
}

impl ProbeWriter {
    /// Create the CSV file, or open it for appending when `append` (the rows to keep are then
    /// chosen by [`FlowObserver::start`]). `probes` are (name, position in m).
    pub fn create(
        path: &Path,
        probes: Vec<(String, [f64; 3])>,
        append: bool,
    ) -> Result<ProbeWriter, FlowError> {
        let mut header = String::from("step,time");
        for (name, _) in &probes {
            for c in ["u", "v", "w", "p"] {
                header.push_str(&format!(",{name}_{c}"));
            }
        }
        let file = std::fs::OpenOptions::new()
            .create(true)
            .read(true)
            .write(true)
            .truncate(!append)
            .open(path)
            .map_err(|e| io_err(path, e))?;
        let mut w = ProbeWriter {
            path: path.to_path_buf(),
            probes,
            header,
            out: std::io::BufWriter::new(file),
        };
        if !append {
            w.cut(0, 0)?;
        }
        Ok(w)
    }

    /// Keep the header and the rows of steps ≤ `step`; write the header if the file is empty.
    fn cut(&mut self, step: u64, snapshot_every: u64) -> Result<(), FlowError> {
        use std::io::{BufRead, Seek};
        let path = self.path.clone();
        let file = self.out.get_mut();
        file.seek(std::io::SeekFrom::Start(0))
            .map_err(|e| io_err(&path, e))?;
        let mut reader = std::io::BufReader::new(&*file);
        let mut line = Vec::new();
        let mut keep = 0u64;
        let mut last_step = 0u64;
        let mut first = true;
        loop {
            line.clear();
            let n = reader
                .read_until(b'\n', &mut line)
                .map_err(|e| io_err(&path, e))?;
            if n == 0 || line.last() != Some(&b'\n') {
                break; // end of file, or a line torn by a kill
            }
            let text = String::from_utf8_lossy(&line[..n - 1]);
            if first {
                if text != self.header {
                    return Err(FlowError::Checkpoint {
                        path: path.display().to_string(),
                        message: "the probe columns differ from this run's probes (another \
                                  scenario wrote this file)"
                            .into(),
                    });
                }
                first = false;
                keep += n as u64;
                continue;
            }
            match text.split(',').next().and_then(|t| t.parse::<u64>().ok()) {
                Some(s) if s <= step && s > last_step => {
                    last_step = s;
                    keep += n as u64;
                }
                _ => break,
            }
        }
        drop(reader);
        let expected = step
            .checked_div(snapshot_every)
            .map_or(0, |n| n * snapshot_every);
        if last_step != expected {
            return Err(FlowError::Checkpoint {
                path: path.display().to_string(),
                message: format!(
                    "its rows end at step {last_step} but the run resumes at step {step} \
                     (last probe row expected at step {expected}): rows are missing"
                ),
            });
        }
        file.set_len(keep).map_err(|e| io_err(&path, e))?;
        file.seek(std::io::SeekFrom::End(0))
            .map_err(|e| io_err(&path, e))?;
        if first {
            let header = self.header.clone();
            writeln!(self.out, "{header}").map_err(|e| io_err(&path, e))?;
        }
        Ok(())
    }
}

impl FlowObserver for ProbeWriter {
    fn start(&mut self, step: u64, snapshot_every: u64) -> Result<(), FlowError> {
        self.out.flush().map_err(|e| io_err(&self.path, e))?;
        self.cut(step, snapshot_every)
    }
    fn observe(&mut self, s: &Snapshot<'_>) -> Result<(), FlowError> {
        let mut line = format!("{},{:.9e}", s.step, s.time);
        for (_, x) in &self.probes {
            let (u, p) = s.sample(*x);
            line.push_str(&format!(
                ",{:.6e},{:.6e},{:.6e},{:.6e}",
                u[0], u[1], u[2], p
            ));
        }
        writeln!(self.out, "{line}").map_err(|e| io_err(&self.path, e))
    }
    fn flush(&mut self) -> Result<(), FlowError> {
        self.out.flush().map_err(|e| io_err(&self.path, e))?;
        self.out
            .get_ref()
            .sync_data()
            .map_err(|e| io_err(&self.path, e))
    }
}

/// VTK XML rectilinear-grid files (`.vtr`, cell data: velocity, pressure) every `every`-th
/// snapshot (snapshot steps `every·snapshot_every·m + snapshot_every`, m = 0, 1, …, whatever
/// the interruptions), with a ParaView `.pvd` collection rewritten at each checkpoint and at
/// the end. On [`FlowObserver::start`] at step S the collection keeps the files of steps ≤ S
/// (from earlier runs into the same folder) and the files after S are deleted: one continuous
/// series however often the run was resumed.
pub struct VtrWriter {
    dir: PathBuf,
    prefix: String,
    every: u64,
    snapshot_every: u64,
    written: Vec<(u64, f64, String)>,
}

impl VtrWriter {
    /// Write into `dir` as `<prefix>_<step>.vtr`.
    pub fn new(dir: &Path, prefix: &str, every: u64) -> Result<VtrWriter, FlowError> {
        std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        Ok(VtrWriter {
            dir: dir.to_path_buf(),
            prefix: prefix.into(),
            every: every.max(1),
            snapshot_every: 1,
            written: vec![],
        })
    }

    fn pvd_path(&self) -> PathBuf {
        self.dir.join(format!("{}.pvd", self.prefix))
    }

    /// The step of a file `<prefix>_<step>.vtr`.
    fn step_of(&self, name: &str) -> Option<u64> {
        name.strip_prefix(&self.prefix)?
            .strip_prefix('_')?
            .strip_suffix(".vtr")?
            .parse()
            .ok()
    }

    /// The (step, time, file) entries of an existing collection.
    fn read_pvd(&self) -> Result<Vec<(u64, f64, String)>, FlowError> {
        let path = self.pvd_path();
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
            Err(e) => return Err(io_err(&path, e)),
        };
        let attr = |line: &str, key: &str| -> Option<String> {
            let rest = &line[line.find(&format!("{key}=\""))? + key.len() + 2..];
            Some(rest[..rest.find('"')?].to_string())
        };
        let mut out = vec![];
        for line in text.lines().filter(|l| l.contains("<DataSet")) {
            let entry = (|| {
                let file = attr(line, "file")?;
                let time = attr(line, "timestep")?.parse().ok()?;
                Some((self.step_of(&file)?, time, file))
            })();
            match entry {
                Some(e) => out.push(e),
                None => {
                    return Err(FlowError::Checkpoint {
                        path: path.display().to_string(),
                        message: format!("unreadable collection entry {:?}", line.trim()),
                    })
                }
            }
        }
        Ok(out)
    }

    fn write_pvd(&self) -> Result<(), FlowError> {
        let mut t = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n");
        for (_, time, name) in &self.written {
            t.push_str(&format!(
                "<DataSet timestep=\"{time:.9e}\" file=\"{name}\"/>\n"
            ));
        }
        t.push_str("</Collection>\n</VTKFile>\n");
        write_atomic(&self.pvd_path(), t.as_bytes())
    }
}

/// Write one snapshot as a `.vtr` file (ASCII).
pub fn write_vtr(path: &Path, s: &Snapshot<'_>) -> Result<(), FlowError> {
    let g = s.grid;
    let mut t = String::new();
    t.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n");
    let ext = format!("0 {} 0 {} 0 {}", g.nx, g.ny, g.nz);
    t.push_str(&format!(
        "<RectilinearGrid WholeExtent=\"{ext}\">\n<Piece Extent=\"{ext}\">\n"
    ));
    t.push_str("<CellData Vectors=\"velocity\" Scalars=\"pressure\">\n");
    t.push_str("<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for v in s.velocity {
        t.push_str(&format!("{:.6e} {:.6e} {:.6e}\n", v[0], v[1], v[2]));
    }
    t.push_str("</DataArray>\n<DataArray type=\"Float64\" Name=\"pressure\" format=\"ascii\">\n");
    for p in s.pressure {
        t.push_str(&format!("{p:.6e}\n"));
    }
    t.push_str("</DataArray>\n</CellData>\n<Coordinates>\n");
    let axis = |name: &str, v: Vec<f64>| {
        let body: Vec<String> = v.iter().map(|x| format!("{x:.9e}")).collect();
        format!(
            "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">\n{}\n</DataArray>\n",
            body.join(" ")
        )
    };
    t.push_str(&axis("x", (0..=g.nx).map(|i| g.xf(i)).collect()));
    t.push_str(&axis("y", (0..=g.ny).map(|j| g.yf(j)).collect()));
    t.push_str(&axis("z", g.z_faces.clone()));
    t.push_str("</Coordinates>\n</Piece>\n</RectilinearGrid>\n</VTKFile>\n");
    write_atomic(path, t.as_bytes())
}

impl FlowObserver for VtrWriter {
    fn start(&mut self, step: u64, snapshot_every: u64) -> Result<(), FlowError> {
        self.snapshot_every = snapshot_every.max(1);
        self.written = self.read_pvd()?;
        self.written.retain(|(s, _, _)| *s <= step);
        // Files after the checkpoint (or of an abandoned run) would break the series.
        let entries = std::fs::read_dir(&self.dir).map_err(|e| io_err(&self.dir, e))?;
        for entry in entries {
            let entry = entry.map_err(|e| io_err(&self.dir, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if self.step_of(&name).is_some_and(|s| s > step) {
                std::fs::remove_file(entry.path()).map_err(|e| io_err(&entry.path(), e))?;
            }
        }
        self.write_pvd()
    }
    fn observe(&mut self, s: &Snapshot<'_>) -> Result<(), FlowError> {
        // Chosen by the step, not by a count of this invocation's snapshots, so a resumed run
        // continues the same series.
        let index = (s.step / self.snapshot_every).saturating_sub(1);
        if !index.is_multiple_of(self.every) {
            return Ok(());
        }
        let name = format!("{}_{:07}.vtr", self.prefix, s.step);
        write_vtr(&self.dir.join(&name), s)?;
        self.written.retain(|(step, _, _)| *step < s.step);
        self.written.push((s.step, s.time, name));
        Ok(())
    }
    fn flush(&mut self) -> Result<(), FlowError> {
        self.write_pvd()
    }
}

/// Reusable buffers for snapshots (so a run allocates them once).
#[derive(Debug, Default, Clone)]
pub struct SnapshotBuffers {
    /// Cell-centred velocity.
    pub velocity: Vec<[f64; 3]>,
    /// Cell-centred pressure, Pa.
    pub pressure: Vec<f64>,
}

impl FlowSolver {
    /// The current snapshot, built in `buf`.
    pub fn snapshot<'a>(&'a self, buf: &'a mut SnapshotBuffers) -> Snapshot<'a> {
        self.cell_velocity_into(&mut buf.velocity);
        self.cell_pressure_into(&mut buf.pressure);
        Snapshot {
            step: self.step,
            time: self.time,
            grid: &self.cfg.grid,
            velocity: &buf.velocity,
            pressure: &buf.pressure,
            density: self.cfg.density,
        }
    }

    /// Write the state (velocity, pressure, time, step) to a binary checkpoint; the file is
    /// replaced atomically, so an interrupted write never corrupts the previous checkpoint.
    pub fn save_checkpoint(&self, path: &Path) -> Result<(), FlowError> {
        self.save_checkpoint_with_key(path, "")
    }

    /// [`FlowSolver::save_checkpoint`] with the identity of the inputs that made the state
    /// (any text, e.g. the case as JSON and the program version); [`FlowSolver::load_checkpoint_with_key`]
    /// refuses the file for another key.
    pub fn save_checkpoint_with_key(&self, path: &Path, key: &str) -> Result<(), FlowError> {
        let g = &self.cfg.grid;
        let mut bytes = Vec::with_capacity(64 + key.len() + 32 * g.padded_len());
        bytes.extend_from_slice(CHECKPOINT_MAGIC);
        bytes.extend_from_slice(&(key.len() as u64).to_le_bytes());
        bytes.extend_from_slice(key.as_bytes());
        for v in [g.nx as u64, g.ny as u64, g.nz as u64, self.step] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        bytes.extend_from_slice(&self.time.to_le_bytes());
        for field in self.u.iter().chain(std::iter::once(&self.p)) {
            for v in field {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        write_atomic(path, &bytes)
    }

    /// Load a checkpoint written by [`FlowSolver::save_checkpoint`] for the same grid.
    pub fn load_checkpoint(&mut self, path: &Path) -> Result<(), FlowError> {
        self.load_checkpoint_with_key(path, "")
    }

    /// Load a checkpoint written by [`FlowSolver::save_checkpoint_with_key`] with the same key
    /// ([`FlowError::CheckpointMismatch`] otherwise) for the same grid. The state is replaced
    /// only when the whole file is valid.
    pub fn load_checkpoint_with_key(&mut self, path: &Path, key: &str) -> Result<(), FlowError> {
        let bytes = std::fs::read(path).map_err(|e| io_err(path, e))?;
        let bad = |m: String| FlowError::Checkpoint {
            path: path.display().to_string(),
            message: m,
        };
        if bytes.len() < 16 || &bytes[..8] == OLD_CHECKPOINT_MAGIC {
            if bytes.starts_with(OLD_CHECKPOINT_MAGIC) {
                return Err(FlowError::CheckpointMismatch {
                    path: path.display().to_string(),
                    stored: "(an older railnoise's checkpoint without the inputs it was made with)"
                        .into(),
                    expected: key.into(),
                });
            }
            return Err(bad("not a railnoise flow checkpoint".into()));
        }
        if &bytes[..8] != CHECKPOINT_MAGIC {
            return Err(bad("not a railnoise flow checkpoint".into()));
        }
        let word_at = |off: usize| -> Option<u64> {
            Some(u64::from_le_bytes(
                bytes.get(off..off + 8)?.try_into().ok()?,
            ))
        };
        let key_len = word_at(8).unwrap_or(u64::MAX);
        let data = usize::try_from(key_len)
            .ok()
            .and_then(|n| n.checked_add(16))
            .filter(|&d| d <= bytes.len())
            .ok_or_else(|| bad("truncated header".into()))?;
        let stored = String::from_utf8_lossy(&bytes[16..data]);
        if stored != key {
            return Err(FlowError::CheckpointMismatch {
                path: path.display().to_string(),
                stored: stored.into_owned(),
                expected: key.into(),
            });
        }
        let g = &self.cfg.grid;
        let len = g.padded_len();
        let want = data + 5 * 8 + 4 * len * 8;
        if bytes.len() != want {
            return Err(bad(format!(
                "{} bytes, expected {want} for this grid",
                bytes.len()
            )));
        }
        let word = |i: usize| word_at(data + 8 * i).unwrap_or(0);
        let dims = [word(0) as usize, word(1) as usize, word(2) as usize];
        if dims != [g.nx, g.ny, g.nz] {
            return Err(bad(format!(
                "grid {dims:?}, this run has {:?}",
                [g.nx, g.ny, g.nz]
            )));
        }
        let step = word(3);
        let time = f64::from_bits(word(4));
        let mut values = bytes[data + 40..]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]));
        for c in 0..3 {
            self.u[c]
                .iter_mut()
                .zip(&mut values)
                .for_each(|(v, x)| *v = x);
        }
        self.p.iter_mut().zip(&mut values).for_each(|(v, x)| *v = x);
        self.step = step;
        self.time = time;
        self.apply_ghosts();
        Ok(())
    }
}

const CHECKPOINT_MAGIC: &[u8; 8] = b"RNFLOWC2";
const OLD_CHECKPOINT_MAGIC: &[u8; 8] = b"RNFLOWC1";

/// How to run: total steps, snapshot and checkpoint intervals.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Total number of steps of the run (a resumed run continues up to it).
    pub steps: u64,
    /// Snapshot every this many steps (observers are called then).
    pub snapshot_every: u64,
    /// Checkpoint every this many steps (0: never).
    pub checkpoint_every: u64,
    /// Checkpoint file; if it exists when the run starts, the run resumes from it.
    pub checkpoint: Option<PathBuf>,
    /// Identity of the inputs (see [`FlowSolver::save_checkpoint_with_key`]): a checkpoint
    /// written with another key is refused with [`FlowError::CheckpointMismatch`].
    pub checkpoint_key: String,
    /// Polled after every step: once true, the run stops there with
    /// [`FlowError::Interrupted`], after flushing the observers and writing the checkpoint
    /// (a front end sets it from SIGINT/SIGTERM).
    pub interrupt: Option<Arc<AtomicBool>>,
}

/// Run to `opts.steps`, resuming from the checkpoint if there is one; every
/// step's CFL report goes to `progress`. Returns whether the run resumed.
///
/// Observers are flushed before each checkpoint is written, so the files they write
/// never lag the checkpoint; on resume they are cut back to its step
/// ([`FlowObserver::start`]). A run killed at any instant and rerun therefore
/// produces each snapshot exactly once.
pub fn run(
    solver: &mut FlowSolver,
    opts: &RunOptions,
    observers: &mut [&mut dyn FlowObserver],
    mut progress: impl FnMut(&StepReport),
) -> Result<bool, FlowError> {
    let mut resumed = false;
    if let Some(cp) = &opts.checkpoint {
        if cp.exists() {
            solver.load_checkpoint_with_key(cp, &opts.checkpoint_key)?;
            resumed = true;
            tracing::info!("resumed from {} at step {}", cp.display(), solver.steps());
        }
    }
    let every = opts.snapshot_every.max(1);
    for o in observers.iter_mut() {
        o.start(solver.steps(), every)?;
    }
    let mut buf = SnapshotBuffers::default();
    let remaining = opts.steps.saturating_sub(solver.steps());
    let result = solver.advance(remaining, |s, report| {
        progress(report);
        if report.step % every == 0 && !observers.is_empty() {
            let snap = s.snapshot(&mut buf);
            for o in observers.iter_mut() {
                o.observe(&snap)?;
            }
        }
        if let Some(cp) = &opts.checkpoint {
            if opts.checkpoint_every > 0 && report.step % opts.checkpoint_every == 0 {
                for o in observers.iter_mut() {
                    o.flush()?;
                }
                s.save_checkpoint_with_key(cp, &opts.checkpoint_key)?;
            }
        }
        if opts
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::SeqCst))
        {
            return Err(FlowError::Interrupted { step: report.step });
        }
        Ok(())
    });
    for o in observers.iter_mut() {
        o.finish()?;
    }
    if let Some(cp) = &opts.checkpoint {
        // Keep the last good state on disk whatever happened.
        solver.save_checkpoint_with_key(cp, &opts.checkpoint_key)?;
    }
    result.map(|_| resumed)
}
