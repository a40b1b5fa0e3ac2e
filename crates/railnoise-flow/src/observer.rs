//! Snapshots, observers (probes, VTK files), checkpoints and the run loop.

use crate::error::FlowError;
use crate::grid::Grid;
use crate::solver::{FlowSolver, StepReport};
use std::io::Write;
use std::path::{Path, PathBuf};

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
pub trait FlowObserver {
    /// Called after each snapshot step.
    fn observe(&mut self, snapshot: &Snapshot<'_>) -> Result<(), FlowError>;
    /// Called once at the end of the run.
    fn finish(&mut self) -> Result<(), FlowError> {
        Ok(())
    }
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> FlowError {
    FlowError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Velocity and pressure at fixed points, one CSV row per snapshot:
/// `step,time,<name>_u,<name>_v,<name>_w,<name>_p,...` (m/s, Pa).
pub struct ProbeWriter {
    path: PathBuf,
    probes: Vec<(String, [f64; 3])>,
    out: std::io::BufWriter<std::fs::File>,
}

impl ProbeWriter {
    /// Create (or append to, when resuming) the CSV file. `probes` are (name, position in m).
    pub fn create(
        path: &Path,
        probes: Vec<(String, [f64; 3])>,
        append: bool,
    ) -> Result<ProbeWriter, FlowError> {
        let exists = append && path.exists();
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(exists)
            .write(true)
            .truncate(!exists)
            .open(path)
            .map_err(|e| io_err(path, e))?;
        let mut out = std::io::BufWriter::new(file);
        if !exists {
            let mut header = String::from("step,time");
            for (name, _) in &probes {
                for c in ["u", "v", "w", "p"] {
                    header.push_str(&format!(",{name}_{c}"));
                }
            }
            writeln!(out, "{header}").map_err(|e| io_err(path, e))?;
        }
        Ok(ProbeWriter {
            path: path.to_path_buf(),
            probes,
            out,
        })
    }
}

impl FlowObserver for ProbeWriter {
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
    fn finish(&mut self) -> Result<(), FlowError> {
        self.out.flush().map_err(|e| io_err(&self.path, e))
    }
}

/// VTK XML rectilinear-grid files (`.vtr`, cell data: velocity, pressure) every `every`-th
/// snapshot, with a ParaView `.pvd` collection written at the end.
pub struct VtrWriter {
    dir: PathBuf,
    prefix: String,
    every: u64,
    count: u64,
    written: Vec<(f64, String)>,
}

impl VtrWriter {
    /// Write into `dir` as `<prefix>_<step>.vtr`.
    pub fn new(dir: &Path, prefix: &str, every: u64) -> Result<VtrWriter, FlowError> {
        std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        Ok(VtrWriter {
            dir: dir.to_path_buf(),
            prefix: prefix.into(),
            every: every.max(1),
            count: 0,
            written: vec![],
        })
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
    std::fs::write(path, t).map_err(|e| io_err(path, e))
}

impl FlowObserver for VtrWriter {
    fn observe(&mut self, s: &Snapshot<'_>) -> Result<(), FlowError> {
        self.count += 1;
        if !(self.count - 1).is_multiple_of(self.every) {
            return Ok(());
        }
        let name = format!("{}_{:07}.vtr", self.prefix, s.step);
        write_vtr(&self.dir.join(&name), s)?;
        self.written.push((s.time, name));
        Ok(())
    }
    fn finish(&mut self) -> Result<(), FlowError> {
        let mut t = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n");
        for (time, name) in &self.written {
            t.push_str(&format!(
                "<DataSet timestep=\"{time:.9e}\" file=\"{name}\"/>\n"
            ));
        }
        t.push_str("</Collection>\n</VTKFile>\n");
        let path = self.dir.join(format!("{}.pvd", self.prefix));
        std::fs::write(&path, t).map_err(|e| io_err(&path, e))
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
        let g = &self.cfg.grid;
        let mut bytes = Vec::with_capacity(64 + 32 * g.padded_len());
        bytes.extend_from_slice(CHECKPOINT_MAGIC);
        for v in [g.nx as u64, g.ny as u64, g.nz as u64, self.step] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        bytes.extend_from_slice(&self.time.to_le_bytes());
        for field in self.u.iter().chain(std::iter::once(&self.p)) {
            for v in field {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        let tmp = path.with_extension("tmp");
        std::fs::write(&tmp, &bytes).map_err(|e| io_err(&tmp, e))?;
        std::fs::rename(&tmp, path).map_err(|e| io_err(path, e))
    }

    /// Load a checkpoint written by [`FlowSolver::save_checkpoint`] for the same grid.
    pub fn load_checkpoint(&mut self, path: &Path) -> Result<(), FlowError> {
        let bytes = std::fs::read(path).map_err(|e| io_err(path, e))?;
        let bad = |m: String| FlowError::Checkpoint {
            path: path.display().to_string(),
            message: m,
        };
        let g = &self.cfg.grid;
        let len = g.padded_len();
        let want = 8 + 5 * 8 + 4 * len * 8;
        if bytes.len() < 8 || &bytes[..8] != CHECKPOINT_MAGIC {
            return Err(bad("not a railnoise flow checkpoint".into()));
        }
        if bytes.len() != want {
            return Err(bad(format!(
                "{} bytes, expected {want} for this grid",
                bytes.len()
            )));
        }
        let word = |i: usize| {
            u64::from_le_bytes(bytes[8 + 8 * i..16 + 8 * i].try_into().expect("8 bytes"))
        };
        let dims = [word(0) as usize, word(1) as usize, word(2) as usize];
        if dims != [g.nx, g.ny, g.nz] {
            return Err(bad(format!(
                "grid {dims:?}, this run has {:?}",
                [g.nx, g.ny, g.nz]
            )));
        }
        let step = word(3);
        let time = f64::from_bits(word(4));
        let mut off = 48;
        let mut read = |dst: &mut Vec<f64>| {
            for v in dst.iter_mut() {
                *v = f64::from_le_bytes(bytes[off..off + 8].try_into().expect("8 bytes"));
                off += 8;
            }
        };
        for c in 0..3 {
            read(&mut self.u[c]);
        }
        read(&mut self.p);
        self.step = step;
        self.time = time;
        self.apply_ghosts();
        Ok(())
    }
}

const CHECKPOINT_MAGIC: &[u8; 8] = b"RNFLOWC1";

/// How to run: total steps, snapshot and checkpoint intervals.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Total number of steps of the run (a resumed run continues up to it).
    pub steps: u64,
    /// Snapshot every this many steps (observers are called then).
    pub snapshot_every: u64,
    /// Checkpoint every this many steps (0: never).
    pub checkpoint_every: u64,
    /// Checkpoint file; if it exists when the run starts, the run resumes from it.
    pub checkpoint: Option<PathBuf>,
}

/// Run to `opts.steps`, resuming from the checkpoint if there is one; every
/// step's CFL report goes to `progress`. Returns whether the run resumed.
pub fn run(
    solver: &mut FlowSolver,
    opts: &RunOptions,
    observers: &mut [&mut dyn FlowObserver],
    mut progress: impl FnMut(&StepReport),
) -> Result<bool, FlowError> {
    let mut resumed = false;
    if let Some(cp) = &opts.checkpoint {
        if cp.exists() {
            solver.load_checkpoint(cp)?;
            resumed = true;
            tracing::info!("resumed from {} at step {}", cp.display(), solver.steps());
        }
    }
    let mut buf = SnapshotBuffers::default();
    let remaining = opts.steps.saturating_sub(solver.steps());
    let every = opts.snapshot_every.max(1);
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
                s.save_checkpoint(cp)?;
            }
        }
        Ok(())
    });
    for o in observers.iter_mut() {
        o.finish()?;
    }
    if let Some(cp) = &opts.checkpoint {
        // Keep the last good state on disk whatever happened.
        solver.save_checkpoint(cp)?;
    }
    result.map(|_| resumed)
}
