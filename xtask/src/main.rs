//! `cargo xtask`: developer tasks for railnoise.
//!
//! * `cargo xtask validate [--out DIR] [--only SUITE]...` runs the validation suites and writes
//!   a report with the measured error beside each reference.
//! * `cargo xtask bench-report` summarises criterion results from `target/criterion`.
//! * `cargo xtask tidy` checks layout rules (also run as a test).
//! * `cargo xtask feature-check` checks every publishable crate alone with
//!   `--no-default-features` and with each of its features (CI runs it in the dev profile:
//!   `cargo run -p xtask -- feature-check`).

mod bench_report;
mod features;
mod tidy;
mod validate;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "xtask", about = "railnoise developer tasks")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Check layout rules: crate docs, front-end dependencies.
    Tidy,
    /// `cargo check` each publishable crate alone: `--no-default-features`, then each feature.
    FeatureCheck,
    /// Summarise criterion results (run `cargo bench -p railnoise-benches` first).
    BenchReport {
        /// Where to write the markdown table.
        #[arg(long, default_value = "target/bench-report.md")]
        out: std::path::PathBuf,
    },
    /// Run the verification and validation suites and write a report.
    Validate {
        /// Output folder for report.md and the CSV tables.
        #[arg(long, default_value = "target/validation")]
        out: std::path::PathBuf,
        /// Run only these suites (core, post, rolling, helmholtz, fem, flow, mesh, structure, seed).
        #[arg(long)]
        only: Vec<String>,
    },
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.cmd {
        Cmd::Tidy => tidy::run(&tidy::workspace_root()),
        Cmd::FeatureCheck => features::run(&tidy::workspace_root()),
        Cmd::BenchReport { out } => {
            let root = tidy::workspace_root();
            let target = std::env::var_os("CARGO_TARGET_DIR")
                .map(std::path::PathBuf::from)
                .unwrap_or_else(|| root.join("target"));
            bench_report::run(&target, &root.join(out))
        }
        Cmd::Validate { out, only } => validate::run(&tidy::workspace_root().join(out), &only)
            .and_then(|failures| {
                if failures == 0 {
                    Ok(())
                } else {
                    Err(format!("{failures} comparison(s) outside tolerance"))
                }
            }),
    };
    if let Err(e) = result {
        eprintln!("xtask: {e}");
        std::process::exit(1);
    }
}
