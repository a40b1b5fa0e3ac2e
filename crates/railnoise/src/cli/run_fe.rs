//! `railnoise run --model fe`: the FE rolling-noise chain (`railnoise::fe_chain`), with a
//! progress bar, resume from the artifact store (`OUT/store`, stage `acoustic_band`, or
//! `reduced_band` with `--radiation 2.5d`), shards
//! (`--shard`), and the analytic path beside it in the report.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use railnoise::fe_chain::{report, run_fe, run_fe_shard, AirSource, FeOptions, FeProgress};
use railnoise::pipeline::Writer;
use railnoise::scenario::FeTrackModel;
use railnoise::shard::Shard;
use railnoise::stages::run_rolling;
use railnoise::Scenario;

use super::CliResult;

/// Options of the FE chain (used with `--model fe`).
#[derive(Args, Debug, Clone)]
pub struct FeArgs {
    /// FE chain: largest acoustic system per band (P2 nodes + infinite-element DOFs); bands
    /// that would need more are solved on the finest affordable mesh and flagged.
    #[arg(long, default_value_t = 120_000)]
    max_dofs: usize,
    /// FE chain: force this refinement level of the built-in air mesh for every band
    /// (0 = the coarse fixture, each level halves the elements); bands the level cannot
    /// resolve are an error.
    #[arg(long)]
    level: Option<usize>,
    /// FE chain: your own air mesh (Gmsh MSH 4.1: region `air` of linear tets; face sets
    /// `rail_surface_air`, `wheel_surface_air`, `track_surface_air`, `arc`, in the seed's
    /// coordinates), used as it is for every band.
    #[arg(long, conflicts_with_all = ["level", "air_geo"])]
    air_mesh: Option<PathBuf>,
    /// FE chain: your own air geometry (.geo), meshed by the `gmsh` program (RAILNOISE_GMSH
    /// overrides its path); the same names as --air-mesh.
    #[arg(long, conflicts_with = "level")]
    air_geo: Option<PathBuf>,
    /// FE chain: do not write p_<band>.vtu.
    #[arg(long)]
    no_vtu: bool,
    /// FE chain: element size of the FE wheel's profile, m (default 0.04).
    #[arg(long)]
    wheel_h: Option<f64>,
    /// FE chain: element size of the FE rail along the track, m (default 0.1).
    #[arg(long)]
    rail_h: Option<f64>,
    /// FE chain: the track model (overrides the scenario's `track.model`): fe-8-span (the
    /// finite model of `slab_track.spans` spans) or periodic (the infinite track from one
    /// fastener span; the report then compares both with the analytic track).
    #[arg(long, value_enum)]
    track: Option<FeTrackModel>,
    /// FE chain: radiation model (overrides the scenario's `acoustic_domain.radiation`): 3d
    /// (the air domain with infinite elements; resolves the low bands) or 2.5d (2.5D track
    /// and axisymmetric wheel at 8 P2 elements per wavelength in every band to 5 kHz).
    #[arg(long, value_enum)]
    radiation: Option<railnoise::scenario::RadiationChoice>,
    /// FE chain, with --radiation 2.5d: also run the 3-D air domain (its tables in
    /// <out>/3d/) and add the two paths side by side, per component, to report.md in the
    /// bands where the 3-D mesh has at least 6 P2 elements per wavelength.
    #[arg(long)]
    compare_3d: bool,
    /// FE chain, with --radiation 2.5d and the periodic track: the source's span window
    /// −N..=N grows until the rail's energy ∫|v_n|² dS in spans ±N is at most this fraction
    /// of span 0's, in (0, 1).
    #[arg(long, default_value_t = 1e-4)]
    span_tolerance: f64,
    /// FE chain, with --radiation 2.5d and the periodic track: most spans per side of the
    /// source window (≥ 1); a band that reaches it is flagged unresolved, with a warning.
    #[arg(long, default_value_t = 100)]
    max_spans: usize,
    /// FE chain: structure–air coupling (overrides the scenario's
    /// `acoustic_domain.coupling`): one-way (the default) or strong (the partitioned fixed
    /// point of eq. 2 with the fluid traction on the steel; summary.json and report.md then
    /// give the one-way levels beside it and their largest difference per band; the 3-D air
    /// and the fe-8-span track only).
    #[arg(long, value_enum)]
    coupling: Option<railnoise::scenario::CouplingChoice>,
}

impl FeArgs {
    /// The radiation model: `--radiation`, else the scenario's.
    pub(super) fn radiation(&self, s: &Scenario) -> railnoise::scenario::RadiationChoice {
        self.radiation.unwrap_or(s.acoustic_domain.radiation)
    }

    /// The options of the 2.5D + axisymmetric radiation (`--wheel-h`, `--rail-h`,
    /// `--span-tolerance`, `--max-spans`).
    pub(super) fn reduced_options(&self) -> railnoise::fe_chain::radiation::ReducedOptions {
        railnoise::fe_chain::radiation::ReducedOptions {
            structure_h: (self.wheel_h, self.rail_h),
            window: railnoise::fe_chain::radiation::SpanWindowOptions {
                tolerance: self.span_tolerance,
                max_spans: self.max_spans,
            },
            ..Default::default()
        }
    }

    pub(super) fn options(&self) -> FeOptions {
        let air = match (&self.air_mesh, &self.air_geo) {
            (Some(m), _) => AirSource::Msh(m.clone()),
            (None, Some(g)) => AirSource::Geo(g.clone()),
            (None, None) => AirSource::Fixture { level: self.level },
        };
        FeOptions {
            max_dofs: self.max_dofs,
            air,
            vtu: !self.no_vtu,
            structure_h: (self.wheel_h, self.rail_h),
        }
    }
}

/// The progress bar of a run and the callback that drives it.
fn progress_bar() -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} bands to compute  {elapsed} (time left {eta})  {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

fn show(bar: &indicatif::ProgressBar, p: FeProgress<'_>) {
    let todo_total = bar.length().unwrap_or(0).max(p.to_compute as u64);
    if bar.length() != Some(todo_total) {
        bar.set_length(todo_total);
    }
    bar.set_position(todo_total - p.to_compute as u64);
    bar.set_message(format!("band {}/{}: {}", p.done, p.total, p.message));
}

/// The scenario with `--track` and `--coupling` applied (validated when they change anything).
pub(super) fn with_track<'a>(
    scenario: &'a Scenario,
    a: &FeArgs,
    owned: &'a mut Option<Scenario>,
) -> Result<&'a Scenario, super::CliError> {
    let track = a.track.filter(|t| *t != scenario.track.model);
    let coupling = a
        .coupling
        .filter(|c| *c != scenario.acoustic_domain.coupling);
    if track.is_none() && coupling.is_none() {
        return Ok(scenario);
    }
    let mut changed = scenario.clone();
    if let Some(t) = track {
        changed.track.model = t;
    }
    if let Some(c) = coupling {
        changed.acoustic_domain.coupling = c;
    }
    changed.validate()?;
    Ok(owned.insert(changed))
}

/// `--shard`: this shard's bands into OUT/store, no tables.
pub fn run_shard(
    scenario: &Scenario,
    base: &Path,
    out: &Path,
    json: bool,
    a: &FeArgs,
    shard: Shard,
    quiet: bool,
) -> CliResult {
    if a.radiation(scenario) == railnoise::scenario::RadiationChoice::TwoPointFiveD {
        // the shards compute 3-D `acoustic_band`s: a 2.5D run must not silently become one
        return Err(format!(
            "--shard {shard} (or mpirun) with --radiation 2.5d (acoustic_domain.radiation): the \
             reduced path is not sharded; its whole 18-band run takes about 2 min on one machine \
             and keeps its bands in {}/store: run it without --shard (or set radiation = \"3d\" \
             to shard the 3-D chain)",
            out.display()
        )
        .into());
    }
    let mut owned = None;
    let scenario = with_track(scenario, a, &mut owned)?;
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        progress_bar()
    };
    let r = run_fe_shard(scenario, base, out, &a.options(), shard, &|p| show(&bar, p))?;
    bar.finish_and_clear();
    if quiet {
        tracing::info!(
            "shard {}: computed bands {:?} Hz",
            r.shard,
            r.computed_bands_hz
        );
        return Ok(());
    }
    if json {
        return super::print_json(&r);
    }
    super::print_text(&format!(
        "shard {}: computed {} bands {:?} Hz, {} were cached, {} belong to other shards; {:.0} % \
         of the expected cost; no tables written: run `railnoise run` without --shard on {} to \
         assemble ({:.1} s)\n",
        r.shard,
        r.computed_bands_hz.len(),
        r.computed_bands_hz,
        r.cached_bands_hz.len(),
        r.other_bands,
        100.0 * r.cost_share,
        out.display(),
        r.elapsed_s
    ))
}

pub fn run(
    scenario: &Scenario,
    base: &Path,
    out: &Path,
    json: bool,
    a: &FeArgs,
    start: Instant,
) -> CliResult {
    let mut owned = None;
    let scenario = with_track(scenario, a, &mut owned)?;
    let bar = progress_bar();
    let progress = |p: FeProgress<'_>| show(&bar, p);
    // the rolling chain's artifact keys do not depend on the aero settings
    let mut rolling_s = scenario.clone();
    rolling_s.aero = Default::default();
    let radiation = a.radiation(scenario);
    let r = match radiation {
        railnoise::scenario::RadiationChoice::ThreeD => {
            run_fe(&rolling_s, base, Some(out), &a.options(), &progress)?
        }
        railnoise::scenario::RadiationChoice::TwoPointFiveD
            if scenario.acoustic_domain.coupling == railnoise::scenario::CouplingChoice::Strong =>
        {
            return Err(
                "--coupling strong (acoustic_domain.coupling = \"strong\") needs the 3-D \
                        air: allowed with --radiation 2.5d is \"one-way\" only"
                    .into(),
            );
        }
        railnoise::scenario::RadiationChoice::TwoPointFiveD => {
            std::fs::create_dir_all(out)?;
            super::run_radiation::run_reduced(
                &rolling_s,
                base,
                out,
                &a.reduced_options(),
                &progress,
            )?
        }
        other => return Err(format!("radiation model {other:?} is not supported by run").into()),
    };
    bar.finish_and_clear();
    // the analytic path on the same scenario, for the side-by-side report
    let analytic = run_rolling(scenario, base, &mut Writer::new(None)?)?;
    let files = report::write_all(out, &r, Some(&analytic), &scenario.title)?;
    if a.compare_3d && radiation == railnoise::scenario::RadiationChoice::TwoPointFiveD {
        super::run_radiation::compare_3d(scenario, base, out, &r, &a.options(), &progress)?;
    }
    let aero_line = if scenario.aero.enabled {
        Some(super::run_aero::run(scenario, out, &a.options(), &r)?)
    } else {
        None
    };
    if json {
        let text = std::fs::read_to_string(out.join("summary.json"))?;
        println!("{text}");
    } else {
        let v5 = r
            .receivers
            .iter()
            .filter(|x| x.set == "vertical-1m")
            .filter_map(|x| x.total.overall_dba.map(|l| (x.z, l)))
            .fold(
                (f64::NAN, f64::NEG_INFINITY),
                |m, x| if x.1 > m.1 { x } else { m },
            );
        let unresolved = r.bands.iter().filter(|b| !b.resolved).count();
        println!(
            "{}: FE chain, {} bands ({} computed, {} not resolved); shares rail {:.1} %, wheel {:.1} %, \
             slab {:.2} %; vertical-line maximum {:.1} dB(A) at {} m; wrote {} files (and the bands in store/) to {} in {:.1} s",
            scenario.title,
            r.bands.len(),
            r.computed_bands,
            unresolved,
            100.0 * r.shares.rail,
            100.0 * r.shares.wheel,
            100.0 * r.shares.slab,
            v5.1,
            v5.0,
            files.len(),
            out.display(),
            start.elapsed().as_secs_f64()
        );
        if let Some(l) = aero_line {
            println!("{l}");
        }
    }
    Ok(())
}
