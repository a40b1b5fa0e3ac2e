//! `railnoise wheel-modes`: the analytic path's modal wheel from the FE wheel's modes.

use std::path::PathBuf;

use clap::Args;
use railnoise::wheel_modes::fe_wheel_modes;
use railnoise_rolling::wheel::modes_csv;

use super::CliResult;

#[derive(Args)]
#[command(
    after_help = "Modal masses at the contact m = 1/φ(c)² of the mass-normalised FE modes (degenerate \
                  pairs merged), radiating modal masses m_rad = β S_family / ∫ψ_n² dS over the \
                  wheel surface, family and nodal diameters from the mode shape. The committed \
                  table crates/railnoise-rolling/data/wheel/fe_seed_wheel_modes.csv (the analytic path's default wheel, \
                  `fe-seed`) was made with `railnoise wheel-modes --out \
                  crates/railnoise-rolling/data/wheel/fe_seed_wheel_modes.csv`."
)]
pub struct WheelModesArgs {
    /// Scenario file (TOML); the built-in seed scenario when omitted.
    scenario: Option<PathBuf>,
    /// Highest natural frequency kept, Hz (the upper edge of the 5 kHz band is 5.6 kHz).
    #[arg(long = "max-hz", default_value_t = 6000.0)]
    max_hz: f64,
    /// FE wheel element size in the profile, m.
    #[arg(long = "wheel-h")]
    wheel_h: Option<f64>,
    /// Write the mode table (CSV, the format of `railnoise_rolling::wheel::parse_modes_csv`) here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn run(a: WheelModesArgs) -> CliResult {
    let (scenario, _) = super::load_scenario(a.scenario.as_deref())?;
    let r = fe_wheel_modes(&scenario, a.wheel_h, a.max_hz)?;
    let mut cmd = String::from("railnoise wheel-modes");
    if let Some(p) = &a.scenario {
        cmd += &format!(" {}", p.display());
    }
    cmd += &format!(" --max-hz {}", a.max_hz);
    if let Some(h) = a.wheel_h {
        cmd += &format!(" --wheel-h {h}");
    }
    if let Some(p) = &a.out {
        cmd += &format!(" --out {}", p.display());
    }
    let comment = format!(
        "Modes at the contact of the FE wheel ({} reduced DOFs, element size {} m, {} FE modes \
         {}–{} Hz; degenerate pairs merged).\nMade by: {cmd}\nSee railnoise::wheel_modes for \
         the definitions.",
        r.dofs,
        r.element_size,
        r.fe_modes,
        railnoise::wheel_modes::MIN_FREQUENCY_HZ,
        a.max_hz
    );
    let csv = modes_csv(&comment, &r.modes);
    if let Some(p) = &a.out {
        std::fs::write(p, &csv)?;
    }
    if a.json {
        return super::print_json(&serde_json::json!({
            "modes": r.modes,
            "dofs": r.dofs,
            "fe_modes": r.fe_modes,
        }));
    }
    super::print_text(&csv)
}
