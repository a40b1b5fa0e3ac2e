//! Command-line parsing and dispatch. One module per command group.

mod axle_box;
mod bands;
mod flow;
mod lighthill;
mod mesh;
mod receptance_periodic;
mod run;
mod run_aero;
mod run_fe;
mod run_radiation;
mod scenario;
mod slurm;
mod spectrum;
mod structure;
mod surface;
mod track;
mod verify;
mod verify_acoustic;
mod verify_coupling;
mod verify_flow;
mod verify_lighthill;
mod verify_periodic;
mod verify_radiation;
mod verify_structure;
mod wheel_modes;

use clap::{Parser, Subcommand};

/// Errors a command reports: one line on stderr and exit code 1.
pub type CliError = Box<dyn std::error::Error + Send + Sync>;

/// Result of a command.
pub type CliResult = Result<(), CliError>;

#[derive(Parser)]
#[command(
    name = "railnoise",
    version,
    about = "Wheel–rail rolling and aerodynamic noise of high-speed trains",
    long_about = "railnoise predicts the noise of a high-speed train's wheel–rail region: rolling noise \
                  (roughness → wheel, rail and slab vibration → radiation) and aerodynamic noise \
                  (LES → Lighthill sources), in one acoustic domain with infinite elements.\n\n\
                  Start with `railnoise scenario show > my.toml`, edit, then run the commands below."
)]
struct Cli {
    /// Log verbosity; RUST_LOG overrides it.
    #[arg(long, global = true, default_value = "warn",
          value_parser = ["off", "error", "warn", "info", "debug", "trace"])]
    log: String,
    /// Memory a solver may allocate (bytes, or with k/M/G/T, e.g. 8G); a larger estimate is
    /// refused before allocating [default: RAILNOISE_MAX_MEMORY, else MemAvailable].
    #[arg(long, global = true, value_parser = parse_max_memory)]
    max_memory: Option<u64>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Show or check a scenario (the TOML input of every job).
    #[command(subcommand)]
    Scenario(scenario::ScenarioCmd),
    /// List IEC 61260-1 frequency bands: centre, edges and nominal label.
    Bands(bands::BandsArgs),
    /// Band SPLs (dB re 20 µPa, A/C/Z-weighted) of a sound pressure time series in a CSV file.
    Spectrum(spectrum::SpectrumArgs),
    /// Verification cases against exact solutions (JSON with --json).
    #[command(subcommand)]
    Verify(verify::VerifyCmd),
    /// FE point receptance of the seed's rail (track) or wheel at the contact point.
    Receptance(structure::ReceptanceArgs),
    /// Lowest natural modes of the seed's rail, wheel or track (shift-invert Lanczos).
    Modes(structure::ModesArgs),
    /// The main job: run a scenario (the seed when omitted) and write tables, plots and a report.
    Run(run::RunArgs),
    /// Write the sbatch scripts of a sharded run: an array job of band shards, then a merge.
    Slurm(slurm::SlurmArgs),
    /// Evaluate one analytic track model: receptance, mobility and decay rate.
    Track(track::TrackArgs),
    /// Meshes: CHN60 section properties, the seed track and air, Gmsh file summaries.
    #[command(subcommand)]
    Mesh(mesh::MeshCmd),
    /// The wheel–rail LES (seed §3.2.1): probes, VTK snapshots, checkpoint/resume, progress with ETA.
    Flow(flow::FlowArgs),
    /// Lighthill sources of an external 2-D LES (OpenFOAM time directories or a VTU series): band spectra at receivers.
    Lighthill(lighthill::LighthillArgs),
    /// Axle-box vibration of the seed's validation case (225 km/h): spectrum and overall level.
    AxleBox(axle_box::AxleBoxArgs),
    /// Surface vibration of the FE wheel or track for a contact-force spectrum (tables, VTU).
    SurfaceVelocity(surface::SurfaceArgs),
    /// The analytic path's modal wheel from the FE wheel's modes (a mode table CSV).
    WheelModes(wheel_modes::WheelModesArgs),
}

/// Parse the command line, run the command, map errors to exit codes.
pub fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    init_tracing(&cli.log);
    if let Some(bytes) = cli.max_memory {
        railnoise_core::memory::set_memory_limit(bytes);
    }
    // The long runs stop at a safe point on SIGINT/SIGTERM (railnoise::interrupt): the FE
    // chain between bands, the LES after a step. `receptance --store` keeps the default
    // (immediate exit): it writes each row as it finishes, so a kill loses nothing stored.
    if matches!(cli.command, Command::Run(_) | Command::Flow(_)) {
        if let Err(e) = railnoise::interrupt::install() {
            tracing::warn!("SIGINT/SIGTERM handler not installed: {e}");
        }
    }
    let result = match cli.command {
        Command::Scenario(cmd) => scenario::run(cmd),
        Command::Bands(args) => bands::run(args),
        Command::Spectrum(args) => spectrum::run(args),
        Command::Verify(cmd) => verify::run(cmd),
        Command::Flow(args) => flow::run(args),
        Command::Lighthill(args) => lighthill::run(args),
        Command::Receptance(args) => structure::receptance(args),
        Command::Modes(args) => structure::modes(args),
        Command::Run(args) => run::run(args),
        Command::Slurm(args) => slurm::run(args),
        Command::Track(args) => track::run(args),
        Command::Mesh(cmd) => mesh::run(cmd),
        Command::AxleBox(args) => axle_box::run(args),
        Command::SurfaceVelocity(args) => surface::run(args),
        Command::WheelModes(args) => wheel_modes::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => match railnoise::interrupt::find(e.as_ref()) {
            Some(i) => {
                eprintln!("railnoise: {i}");
                std::process::ExitCode::from(railnoise::interrupt::EXIT_CODE)
            }
            None => {
                eprintln!("railnoise: error: {}", error_chain(e.as_ref()));
                std::process::ExitCode::FAILURE
            }
        },
    }
}

/// The error and its sources on one line, `outer: cause: root cause`; a source whose text
/// the message already contains is not repeated.
pub fn error_chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let part = s.to_string();
        if !part.is_empty() && !text.contains(&part) {
            text.push_str(": ");
            text.push_str(&part);
        }
        source = s.source();
    }
    text.replace('\n', "; ")
}

/// `--max-memory` as bytes (`8G`, `512M`, a plain byte count).
fn parse_max_memory(text: &str) -> Result<u64, String> {
    railnoise_core::memory::parse_size(text).map_err(|e| e.to_string())
}

fn init_tracing(level: &str) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .try_init();
}

/// Print a serialisable value as pretty JSON on stdout.
/// A closed pipe (`railnoise ... | head`) is not an error.
pub fn print_json<T: serde::Serialize>(value: &T) -> CliResult {
    use std::io::Write as _;
    let text = serde_json::to_string_pretty(value)?;
    match writeln!(std::io::stdout().lock(), "{text}") {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}

/// Print text on stdout. A closed pipe (`railnoise ... | head`) is not an error.
pub fn print_text(text: &str) -> CliResult {
    use std::io::Write as _;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}

/// The scenario at `path` (the built-in seed when `None`) and the folder its relative file
/// names (roughness CSVs) are read from.
pub fn load_scenario(
    path: Option<&std::path::Path>,
) -> Result<(railnoise::Scenario, std::path::PathBuf), CliError> {
    Ok(match path {
        Some(p) => (
            railnoise::Scenario::from_file(p)?,
            p.parent()
                .map(std::path::PathBuf::from)
                .unwrap_or_else(|| std::path::PathBuf::from(".")),
        ),
        None => (railnoise::Scenario::seed(), std::path::PathBuf::from(".")),
    })
}
