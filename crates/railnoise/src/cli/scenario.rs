//! `railnoise scenario show|check`.

use clap::Subcommand;
use railnoise::Scenario;

use super::CliResult;

#[derive(Subcommand)]
pub enum ScenarioCmd {
    /// Print the built-in seed scenario as TOML, to copy and edit.
    Show,
    /// Validate a scenario file: syntax, unknown keys, value ranges.
    Check {
        /// The scenario file.
        file: std::path::PathBuf,
        /// Print `{"valid":true,...}` as JSON.
        #[arg(long)]
        json: bool,
    },
}

pub fn run(cmd: ScenarioCmd) -> CliResult {
    match cmd {
        ScenarioCmd::Show => super::print_text(&Scenario::seed().to_toml_string()),
        ScenarioCmd::Check { file, json } => {
            let s = Scenario::from_file(&file)?;
            if json {
                super::print_json(&serde_json::json!({
                    "valid": true,
                    "file": file.display().to_string(),
                    "title": s.title,
                }))
            } else {
                super::print_text(&format!("{}: valid ({})\n", file.display(), s.title))
            }
        }
    }
}
