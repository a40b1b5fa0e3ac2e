//! `railnoise lighthill --openfoam CASE | --vtu SERIES.pvd ...`: Lighthill sources of an
//! external 2-D LES through the acoustic slab, band spectra at receivers.

use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;
use railnoise_core::{Air, BandFraction, BandSet};
use railnoise_lighthill::external_slab::{slab_spectra, SlabOptions, SlabReport};
use railnoise_lighthill::{Association, Frame, OpenFoamCase, VelocitySeries, VtuSeries};

use super::{CliError, CliResult};

#[derive(Args)]
#[command(
    group(clap::ArgGroup::new("input").required(true).args(["openfoam", "vtu"])),
    after_help = "Reads the velocity time series of an external LES (an OpenFOAM case's ASCII time \
                  directories with the cell centres of `postProcess -func writeCellCentres`, or a .pvd \
                  collection of .vtu files with the array U), resamples it (nearest sample) onto a \
                  structured source grid over --box, forms T_ij = rho0 u_i u_j with Hann/Welch blocks and a \
                  streaming DFT, tapers it at the box faces, maps it onto a 2-D acoustic slab (the y-z \
                  plane, one cell across x, cylindrical infinite elements) and solves one LU per DFT bin. \
                  The flow must lie in the y-z plane after --axes (e.g. --axes yxz for an x-z OpenFOAM \
                  case with y empty). Writes bins.csv (mean square and SPL per bin and receiver), \
                  bands.csv (with --bands) and lighthill.json (also the reading, resampling and solve \
                  times). The time directories must be equally spaced."
)]
pub struct LighthillArgs {
    /// OpenFOAM case folder (time directories with an ASCII `U`).
    #[arg(long, value_name = "CASE_DIR")]
    openfoam: Option<PathBuf>,
    /// VTK series: a .pvd collection of .vtu files.
    #[arg(long, value_name = "SERIES.pvd")]
    vtu: Option<PathBuf>,
    /// Cell-centre file of the OpenFOAM case [default: 0/C, constant/C or <first time>/C].
    #[arg(long)]
    centres: Option<PathBuf>,
    /// Velocity array name in the .vtu files.
    #[arg(long, default_value = "U")]
    field: String,
    /// The series' axis for the project's x, y and z (a permutation of xyz).
    #[arg(long, default_value = "xyz")]
    axes: String,
    /// Source box in the project's axes, m: xmin,ymin,zmin,xmax,ymax,zmax.
    #[arg(
        long = "box",
        value_delimiter = ',',
        required = true,
        allow_hyphen_values = true
    )]
    source_box: Vec<f64>,
    /// Source-grid spacing in y and z, m (at or below the LES's spacing).
    #[arg(long)]
    spacing: f64,
    /// Tapered fraction of the box at each end, in [0, 0.5].
    #[arg(long, default_value_t = 0.25)]
    taper: f64,
    /// Largest distance from a source-grid centre to its LES sample, m [default: 2 × spacing].
    #[arg(long)]
    max_gap: Option<f64>,
    /// Samples per Welch block.
    #[arg(long, default_value_t = 32)]
    block_len: usize,
    /// Welch overlap, in [0, 0.75].
    #[arg(long, default_value_t = 0.5)]
    overlap: f64,
    /// Welch blocks.
    #[arg(long, default_value_t = 3)]
    blocks: usize,
    /// First time step used (skips the start-up).
    #[arg(long, default_value_t = 0)]
    first_step: usize,
    /// Bands FROM:TO (nominal centres, Hz) for bands.csv; every bin otherwise.
    #[arg(long, value_name = "FROM:TO")]
    bands: Option<String>,
    /// Octave bands instead of 1/3 octaves.
    #[arg(long)]
    octave: bool,
    /// Air density, kg/m³.
    #[arg(long, default_value_t = 1.225)]
    density: f64,
    /// Speed of sound, m/s.
    #[arg(long, default_value_t = 340.0)]
    speed_of_sound: f64,
    /// Acoustic cells (Q2) across the box's smaller side.
    #[arg(long, default_value_t = 8.0)]
    cells_across: f64,
    /// Receiver radii from the box centre, m (beyond the acoustic slab).
    #[arg(long, value_delimiter = ',', required = true)]
    radius: Vec<f64>,
    /// Receiver angles in the y-z plane from +y towards +z, degrees.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0,45,90,135,180,225,270,315",
        allow_hyphen_values = true
    )]
    angles: Vec<f64>,
    /// Output folder.
    #[arg(long, default_value = "out/lighthill")]
    out: PathBuf,
    /// Print lighthill.json to stdout as well.
    #[arg(long)]
    json: bool,
}

fn bands(spec: &str, octave: bool) -> Result<BandSet, CliError> {
    let (a, b) = spec
        .split_once(':')
        .ok_or_else(|| format!("--bands {spec}: expected FROM:TO in Hz, e.g. 0.1:1"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("--bands {spec}: `{s}` is not a number"))
    };
    let fraction = if octave {
        BandFraction::Octave
    } else {
        BandFraction::Third
    };
    Ok(BandSet::from_range(fraction, parse(a)?, parse(b)?)?)
}

fn spl(ms: f64) -> f64 {
    10.0 * (ms / 4e-10).log10()
}

fn table(path: &std::path::Path, freq: &[f64], ms: &[Vec<f64>], r: &SlabReport) -> CliResult {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    write!(f, "frequency_hz")?;
    for (i, _) in r.receivers.iter().enumerate() {
        write!(f, ",r{i}_mean_square_pa2,r{i}_spl_db")?;
    }
    writeln!(f)?;
    for (fq, row) in freq.iter().zip(ms) {
        write!(f, "{fq}")?;
        for v in row {
            write!(f, ",{v:e},{:.3}", spl(*v))?;
        }
        writeln!(f)?;
    }
    Ok(f.flush()?)
}

pub fn run(a: LighthillArgs) -> CliResult {
    let frame = Frame::from_letters(&a.axes, [0.0; 3])?;
    let series: Box<dyn VelocitySeries> = match (&a.openfoam, &a.vtu) {
        (Some(dir), _) => Box::new(OpenFoamCase::open(dir, a.centres.as_deref())?),
        (None, Some(pvd)) => Box::new(VtuSeries::open(pvd, &a.field, Association::Auto)?),
        (None, None) => return Err("give --openfoam CASE_DIR or --vtu SERIES.pvd".into()),
    };
    let b = &a.source_box;
    if b.len() != 6 {
        return Err(format!(
            "--box: {} numbers given, expected 6: xmin,ymin,zmin,xmax,ymax,zmax (m)",
            b.len()
        )
        .into());
    }
    let o = SlabOptions {
        frame,
        box_min: [b[0], b[1], b[2]],
        box_max: [b[3], b[4], b[5]],
        spacing: a.spacing,
        taper: a.taper,
        max_gap: a.max_gap.unwrap_or(2.0 * a.spacing),
        block_len: a.block_len,
        overlap: a.overlap,
        blocks: a.blocks,
        first_step: a.first_step,
        bands: a.bands.as_deref().map(|s| bands(s, a.octave)).transpose()?,
        air: Air {
            density: a.density,
            speed_of_sound: a.speed_of_sound,
            ..Air::default()
        },
        cells_across: a.cells_across,
        ie_order: 6,
        radii: a.radius.clone(),
        angles_deg: a.angles.clone(),
    };
    let r = slab_spectra(series.as_ref(), &o)?;
    std::fs::create_dir_all(&a.out)?;
    table(&a.out.join("bins.csv"), &r.bin_hz, &r.bin_mean_square, &r)?;
    if !r.band_hz.is_empty() {
        table(
            &a.out.join("bands.csv"),
            &r.band_hz,
            &r.band_mean_square,
            &r,
        )?;
    }
    let json = serde_json::json!({
        "input": a.openfoam.as_ref().or(a.vtu.as_ref()).map(|p| p.display().to_string()),
        "options": o,
        "result": r,
    });
    std::fs::write(
        a.out.join("lighthill.json"),
        serde_json::to_string_pretty(&json)?,
    )?;
    if a.json {
        super::print_json(&json)
    } else {
        super::print_text(&format!(
            "{} steps × {} samples → {} source cells, {} Welch blocks, bins every {:.4} Hz; \
             peak at {:.4} Hz; read {:.2} s, resample {:.3} s, solve {:.1} s; wrote {}\n",
            r.feed.steps,
            r.feed.samples,
            r.source_cells,
            r.blocks,
            r.resolution_hz,
            r.peak_hz,
            r.feed.read_s,
            r.feed.locate_s + r.feed.resample_s,
            r.solve_s,
            a.out.display()
        ))
    }
}
