//! `railnoise receptance` and `railnoise modes`: the FE wheel and track of the seed.

use clap::{Args, ValueEnum};
use railnoise::structures::{
    seed_track, seed_wheel, structure_key, StructureKind, TrackFoundation,
};
use railnoise::Scenario;
use railnoise_structure::{log_frequencies, SeedStructure, SweepStore};

use railnoise_core::Short;

use super::CliResult;

/// Which structure.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Which {
    /// The CHN60 rail on fasteners on the CRTS II slab track (the track receptance a_r).
    Rail,
    /// The 920 mm wheel with its unsprung mass (a_w).
    Wheel,
    /// The rail on fasteners on rigid ground (no slab), for comparison with analytic models.
    RigidRail,
    /// The same as `rail` (modes of the whole track).
    Track,
}

#[derive(Args)]
pub struct ReceptanceArgs {
    /// rail or wheel (or rigid-rail).
    which: Which,
    /// Scenario file (default: the built-in seed scenario).
    #[arg(long)]
    scenario: Option<std::path::PathBuf>,
    /// Lowest frequency, Hz.
    #[arg(long, default_value_t = 50.0)]
    from: f64,
    /// Highest frequency, Hz.
    #[arg(long, default_value_t = 5000.0)]
    to: f64,
    /// Frequencies per 1/3 octave (log-spaced).
    #[arg(long = "per-band", default_value_t = 3)]
    per_band: usize,
    /// Element size, m (rail: along x; wheel: in the profile).
    #[arg(long)]
    h: Option<f64>,
    /// Keep each finished frequency in this artifact-store folder (keyed by the structure's
    /// content and the scenario fields it reads) and resume from it.
    #[arg(long, value_name = "DIR")]
    store: Option<std::path::PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
    /// Also write K, K_η, C, M, the unit contact load (Matrix Market) and a
    /// manifest.json to this directory.
    #[arg(long = "export-matrix", value_name = "DIR")]
    export_matrix: Option<std::path::PathBuf>,
    /// The rail's periodic (infinite-track) model, see `receptance_periodic`.
    #[command(flatten)]
    pub periodic: super::receptance_periodic::PeriodicArgs,
}

#[derive(Args)]
pub struct ModesArgs {
    /// rail, wheel or track.
    which: Which,
    /// Scenario file (default: the built-in seed scenario).
    #[arg(long)]
    scenario: Option<std::path::PathBuf>,
    /// Number of modes.
    #[arg(long, default_value_t = 10)]
    count: usize,
    /// Lowest frequency of interest, Hz (modes below it, e.g. rigid-body ones, are skipped).
    #[arg(long = "min-hz", default_value_t = 1.0)]
    min_hz: f64,
    /// Element size, m.
    #[arg(long)]
    h: Option<f64>,
    /// JSON output.
    #[arg(long)]
    json: bool,
    /// Also write K, K_η, C, M, the unit contact load (Matrix Market) and a
    /// manifest.json to this directory.
    #[arg(long = "export-matrix", value_name = "DIR")]
    export_matrix: Option<std::path::PathBuf>,
}

/// Build the structure from the scenario.
pub fn build(
    which: Which,
    scenario: &Scenario,
    h: Option<f64>,
) -> Result<SeedStructure, super::CliError> {
    Ok(match which {
        Which::Wheel => seed_wheel(scenario, h)?,
        Which::RigidRail => seed_track(scenario, h, TrackFoundation::Rigid)?,
        Which::Rail | Which::Track => seed_track(scenario, h, TrackFoundation::Slab)?,
    })
}

pub fn receptance(a: ReceptanceArgs) -> CliResult {
    let (scenario, _) = super::load_scenario(a.scenario.as_deref())?;
    // Checked here so the messages name the options typed. Above 20 kHz (the top of the
    // audio range, and of every band set railnoise uses) an FE model of this size resolves
    // nothing: such a request is refused, not capped.
    railnoise_core::check_range("--from", a.from, 1e-3, 20_000.0)?;
    if a.to <= a.from {
        return Err(format!(
            "--to = {} must be above --from = {} (to_hz > from_hz)",
            Short(a.to),
            Short(a.from)
        )
        .into());
    }
    railnoise_core::check_range("--to", a.to, a.from, 20_000.0)?;
    railnoise_core::check_count("--per-band", a.per_band as f64, 1, 100)?;
    let freqs = log_frequencies(a.from, a.to, a.per_band)?;
    if a.periodic.is_periodic() {
        let foundation = match a.which {
            Which::Rail | Which::Track => TrackFoundation::Slab,
            Which::RigidRail => TrackFoundation::Rigid,
            Which::Wheel => {
                return Err(
                    "--model periodic applies to the track (rail, rigid-rail), not the wheel"
                        .into(),
                )
            }
        };
        return super::receptance_periodic::run(
            foundation,
            &scenario,
            a.h,
            &freqs,
            &a.periodic,
            a.json,
        );
    }
    eprintln!("railnoise: building the {} model …", name(a.which));
    let s = build(a.which, &scenario, a.h)?;
    eprintln!(
        "railnoise: {} DOFs, {} frequencies",
        s.n_dofs(),
        freqs.len()
    );
    export(&s, &a.export_matrix)?;
    // The store answers only for the structure that made it: its key covers every scenario
    // field the structure reads (issue #17, item 1).
    let kind = match a.which {
        Which::Wheel => StructureKind::Wheel,
        Which::RigidRail => StructureKind::Track(TrackFoundation::Rigid),
        Which::Rail | Which::Track => StructureKind::Track(TrackFoundation::Slab),
    };
    let key = structure_key(&scenario, kind, a.h)?;
    let store = match &a.store {
        Some(p) => Some(SweepStore::open(
            p,
            &format!(
                "{} receptance, {} dofs, inputs {}",
                name(a.which),
                s.n_dofs(),
                key.hash()
            ),
        )?),
        None => None,
    };
    let bar = indicatif::ProgressBar::new(freqs.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frequencies {elapsed}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let table = s.point_receptance(&freqs, store.as_ref(), || bar.inc(1))?;
    bar.finish_and_clear();
    if a.json {
        super::print_json(&serde_json::json!({ "receptance": table.points, "dofs": s.n_dofs() }))
    } else {
        println!(
            "{:>10} {:>13} {:>13} {:>13} {:>9}",
            "f_hz", "re", "im", "magnitude", "phase"
        );
        for p in &table.points {
            println!(
                "{:>10.2} {:>13.5e} {:>13.5e} {:>13.5e} {:>9.4}",
                p.frequency_hz, p.re, p.im, p.magnitude, p.phase_rad
            );
        }
        Ok(())
    }
}

fn export(s: &SeedStructure, dir: &Option<std::path::PathBuf>) -> CliResult {
    if let Some(d) = dir {
        // The folder itself is created, not a tree of missing parents (a typo in a path
        // would otherwise silently create it).
        if let Some(parent) = d.parent().filter(|p| !p.as_os_str().is_empty()) {
            if !parent.is_dir() {
                return Err(format!(
                    "--export-matrix {}: the parent folder {} does not exist (create it first)",
                    d.display(),
                    parent.display()
                )
                .into());
            }
        }
        railnoise::output::prepare_dir(d)?;
        s.export_matrix_market(d)?;
        eprintln!(
            "railnoise: wrote K, K_eta, C, M, f ({} DOFs) and manifest.json to {}",
            s.n_dofs(),
            d.display()
        );
    }
    Ok(())
}

fn name(w: Which) -> &'static str {
    match w {
        Which::Rail => "rail (track)",
        Which::Track => "track",
        Which::Wheel => "wheel",
        Which::RigidRail => "rail on rigid ground",
    }
}

pub fn modes(a: ModesArgs) -> CliResult {
    let (scenario, _) = super::load_scenario(a.scenario.as_deref())?;
    let s = build(a.which, &scenario, a.h)?;
    export(&s, &a.export_matrix)?;
    let modes = s.modes(a.count, a.min_hz)?;
    if a.json {
        let list: Vec<_> = modes
            .iter()
            .map(|m| serde_json::json!({ "frequency_hz": m.frequency_hz }))
            .collect();
        super::print_json(&serde_json::json!({ "modes": list, "dofs": s.n_dofs() }))
    } else {
        for (i, m) in modes.iter().enumerate() {
            println!("{:>4} {:>12.3} Hz", i + 1, m.frequency_hz);
        }
        Ok(())
    }
}
