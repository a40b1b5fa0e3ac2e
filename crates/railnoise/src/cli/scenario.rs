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
            let s = match Scenario::from_file(&file) {
                Ok(s) => s,
                Err(e) if json => {
                    // The answer is the JSON; the exit code still says "invalid".
                    super::print_json(&serde_json::json!({
                        "valid": false,
                        "file": file.display().to_string(),
                        "errors": [e.to_string()],
                    }))?;
                    return Err(e.into());
                }
                Err(e) => return Err(e.into()),
            };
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
