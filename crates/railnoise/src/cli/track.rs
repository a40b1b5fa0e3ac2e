//! `railnoise track FILE.toml --freq F... [--json]`: evaluate one analytic track model.

use std::path::PathBuf;

use clap::Args;
use railnoise_core::Receptance;
use railnoise_rolling::{
    BeamTheory, ContinuousTrack, DiscreteTrack, Elastic, LoadPosition, RailBeam, Support,
};
use serde::{Deserialize, Serialize};

use super::{CliError, CliResult};

#[derive(Args)]
#[command(
    after_help = "The TOML file holds `model` (euler-bernoulli-continuous, timoshenko-continuous \
    or timoshenko-discrete), `layers` (1 or 2) and the tables [rail] (youngs_modulus, shear_modulus, \
    density, area, second_moment, shear_coefficient, loss_factor, mass_per_length), [pad] (stiffness, \
    damping or loss_factor), [support] (mass, spacing, supports), [foundation] (stiffness, damping or \
    loss_factor) and [load] (position = \"above-support\" or \"mid-span\").\n\nUnits: continuous models \
    take pad and foundation stiffness and damping per metre of rail (N/m², N·s/m²) and the support mass \
    per metre (kg/m); the discrete model takes them per support (N/m, N·s/m, kg). The decay rate is \
    20 lg(e)·|Im k| of the least attenuated wave for continuous models and the EN 15461 estimator over \
    a 29-point grid for the discrete one. Output: receptance (m/N, e^{+iωt}), point mobility |iωa| \
    (m/(N·s)) at the load, decay rate (dB/m)."
)]
pub struct TrackArgs {
    /// Track description (TOML).
    file: PathBuf,
    /// Frequencies, Hz.
    #[arg(long, num_args = 1.., required = true, allow_negative_numbers = true)]
    freq: Vec<f64>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrackFile {
    model: String,
    layers: u32,
    rail: RailTable,
    pad: LayerTable,
    #[serde(default)]
    support: SupportTable,
    foundation: Option<LayerTable>,
    load: Option<LoadTable>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RailTable {
    youngs_modulus: f64,
    shear_modulus: Option<f64>,
    density: f64,
    area: f64,
    second_moment: f64,
    shear_coefficient: Option<f64>,
    #[serde(default)]
    loss_factor: f64,
    mass_per_length: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayerTable {
    stiffness: f64,
    damping: Option<f64>,
    loss_factor: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct SupportTable {
    mass: Option<f64>,
    spacing: Option<f64>,
    supports: Option<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LoadTable {
    position: LoadPosition,
}

#[derive(Serialize)]
struct Row {
    frequency_hz: f64,
    receptance_re: f64,
    receptance_im: f64,
    mobility_abs: f64,
    decay_rate_db_per_m: f64,
}

fn layer(name: &str, t: &LayerTable) -> Result<Elastic, CliError> {
    let (damping, loss_factor) = match (t.damping, t.loss_factor) {
        (Some(_), Some(_)) => {
            return Err(
                format!("[{name}]: give either `damping` or `loss_factor`, not both").into(),
            )
        }
        (d, l) => (d.unwrap_or(0.0), l.unwrap_or(0.0)),
    };
    Ok(Elastic {
        stiffness: t.stiffness,
        damping,
        loss_factor,
    })
}

enum Model {
    Continuous(ContinuousTrack),
    Discrete(DiscreteTrack),
}

fn build(file: &str, t: &TrackFile) -> Result<Model, CliError> {
    let models = [
        "euler-bernoulli-continuous",
        "timoshenko-continuous",
        "timoshenko-discrete",
    ];
    if !models.contains(&t.model.as_str()) {
        return Err(format!(
            "{file}: model = \"{}\" is not known; choose one of: {}",
            t.model,
            models.join(", ")
        )
        .into());
    }
    let timoshenko = t.model != "euler-bernoulli-continuous";
    let need = |v: Option<f64>, key: &str| -> Result<f64, CliError> {
        v.ok_or_else(|| format!("{file}: rail.{key} is required for model {}", t.model).into())
    };
    let r = &t.rail;
    let rail = RailBeam {
        youngs_modulus: r.youngs_modulus,
        shear_modulus: if timoshenko {
            need(r.shear_modulus, "shear_modulus")?
        } else {
            r.shear_modulus.unwrap_or(r.youngs_modulus / 2.6)
        },
        density: r.density,
        area: r.area,
        second_moment: r.second_moment,
        shear_coefficient: if timoshenko {
            need(r.shear_coefficient, "shear_coefficient")?
        } else {
            r.shear_coefficient.unwrap_or(1.0)
        },
        loss_factor: r.loss_factor,
        mass_per_length: r.mass_per_length.unwrap_or(r.density * r.area),
    };
    let pad = layer("pad", &t.pad)?;
    let lower = match (t.layers, t.support.mass, &t.foundation) {
        (1, None, None) => None,
        (1, _, _) => {
            return Err(
                format!("{file}: layers = 1 takes no support.mass and no [foundation]").into(),
            )
        }
        (2, Some(m), Some(f)) => Some((m, layer("foundation", f)?)),
        (2, _, _) => {
            return Err(
                format!("{file}: layers = 2 needs support.mass and a [foundation] table").into(),
            )
        }
        (n, _, _) => {
            return Err(format!("{file}: layers = {n} is not allowed; allowed 1 or 2").into())
        }
    };
    let support = Support { pad, lower };
    if timoshenko && t.model == "timoshenko-discrete" {
        let spacing = t
            .support
            .spacing
            .ok_or_else(|| format!("{file}: support.spacing is required for the discrete model"))?;
        let n = t.support.supports.unwrap_or(101) as usize;
        let pos = t
            .load
            .as_ref()
            .map(|l| l.position)
            .unwrap_or(LoadPosition::MidSpan);
        Ok(Model::Discrete(DiscreteTrack::new(
            rail, support, spacing, n, pos,
        )?))
    } else {
        let theory = if timoshenko {
            BeamTheory::Timoshenko
        } else {
            BeamTheory::EulerBernoulli
        };
        Ok(Model::Continuous(ContinuousTrack::new(
            rail, support, theory,
        )?))
    }
}

pub fn run(a: TrackArgs) -> CliResult {
    let file = a.file.display().to_string();
    let text = std::fs::read_to_string(&a.file).map_err(|e| format!("{file}: {e}"))?;
    let t: TrackFile = toml::from_str(&text)
        .map_err(|e| format!("{file}: {}", e.message().trim().replace('\n', "; ")))?;
    let model = build(&file, &t)?;
    for &f in &a.freq {
        if !(f.is_finite() && f > 0.0 && f <= 1e5) {
            return Err(railnoise_core::CoreError::OutOfRange {
                field: "--freq".into(),
                value: f,
                allowed: "(0, 100000] Hz".into(),
            }
            .into());
        }
    }
    let mut rows = Vec::with_capacity(a.freq.len());
    for &f in &a.freq {
        let (alpha, dr) = match &model {
            Model::Continuous(m) => (m.receptance(f)?, m.decay_rate(f)?),
            Model::Discrete(m) => (m.receptance(f)?, m.decay_rate_en15461(f)?),
        };
        rows.push(Row {
            frequency_hz: f,
            receptance_re: alpha.re,
            receptance_im: alpha.im,
            mobility_abs: 2.0 * std::f64::consts::PI * f * alpha.norm(),
            decay_rate_db_per_m: dr,
        });
    }
    if a.json {
        super::print_json(&serde_json::json!({ "frequencies": rows }))
    } else {
        println!(
            "{:>12} {:>14} {:>14} {:>14} {:>12}",
            "frequency_hz", "receptance_re", "receptance_im", "mobility_abs", "decay_dB/m"
        );
        for r in rows {
            println!(
                "{:>12.2} {:>14.5e} {:>14.5e} {:>14.5e} {:>12.4}",
                r.frequency_hz,
                r.receptance_re,
                r.receptance_im,
                r.mobility_abs,
                r.decay_rate_db_per_m
            );
        }
        Ok(())
    }
}
