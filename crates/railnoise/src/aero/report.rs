//! The aero stage's files (`aero_bands.csv`, `aero_receivers.csv`, `aero.json`), its
//! additions to the FE run's `summary.json` and its section of `report.md`, with the
//! seed's figures beside ours.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{AeroError, AeroReceiver, AeroResults};
use crate::fe_chain::write_atomic;

fn f(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        String::new()
    }
}

fn json_err(file: &Path, e: serde_json::Error) -> AeroError {
    AeroError::Io {
        file: file.display().to_string(),
        source: std::io::Error::other(e),
    }
}

/// The seed's aero figures, as ours compare with them.
#[derive(Debug, Clone, Serialize)]
pub struct SeedComparison {
    /// Bands (nominal Hz) where aero exceeds rolling at most of V1–V9.
    pub aero_dominant_bands_hz: Vec<f64>,
    /// Aero share of the A-weighted energy, min and max over V1–V9.
    pub aero_share_range: [f64; 2],
    /// V1–V9 aero maximum, dB(A), and its height, m.
    pub vline_max_dba: (f64, f64),
    /// V1–V9 aero at 0.2 m, dB(A).
    pub vline_0p2_dba: f64,
    /// V1–V9 aero at 1.2 m, dB(A).
    pub vline_1p2_dba: f64,
    /// V1–V9 aero spread (max − min), dB(A).
    pub vline_spread_dba: f64,
    /// Angle of the aero maximum on the 2.5 m arc, degrees (receiver name).
    pub arc_max: Option<String>,
}

/// Our figures for the seed's comparison table.
pub fn seed_comparison(bands_hz: &[f64], rec: &[AeroReceiver]) -> SeedComparison {
    let v: Vec<&AeroReceiver> = rec.iter().filter(|r| r.set == "vertical-1m").collect();
    let mut dominant = vec![];
    for (k, b) in bands_hz.iter().enumerate() {
        let wins = v
            .iter()
            .filter(|r| {
                let a = r
                    .aero_db
                    .get(k)
                    .copied()
                    .flatten()
                    .unwrap_or(f64::NEG_INFINITY);
                let t = r.total_db.get(k).copied().unwrap_or(f64::NEG_INFINITY);
                // aero > rolling ⇔ aero > total − 3.01 dB
                a > t - 10.0 * 2f64.log10()
            })
            .count();
        if !v.is_empty() && 2 * wins > v.len() {
            dominant.push(*b);
        }
    }
    let share: Vec<f64> = v.iter().map(|r| 1.0 - r.rolling_share).collect();
    let lo = share.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = share.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let max = v
        .iter()
        .map(|r| (r.aero_dba, r.z))
        .fold(
            (f64::NEG_INFINITY, f64::NAN),
            |m, x| if x.0 > m.0 { x } else { m },
        );
    let min = v.iter().map(|r| r.aero_dba).fold(f64::INFINITY, f64::min);
    let at = |z: f64| {
        v.iter()
            .find(|r| (r.z - z).abs() < 1e-6)
            .map_or(f64::NAN, |r| r.aero_dba)
    };
    let arc_max = rec
        .iter()
        .filter(|r| r.set == "arc-2.5m")
        .max_by(|a, b| a.aero_dba.total_cmp(&b.aero_dba))
        .map(|r| r.name.clone());
    SeedComparison {
        aero_dominant_bands_hz: dominant,
        aero_share_range: [lo, hi],
        vline_max_dba: max,
        vline_0p2_dba: at(0.2),
        vline_1p2_dba: at(1.2),
        vline_spread_dba: max.0 - min,
        arc_max,
    }
}

#[derive(Serialize)]
struct AeroJson<'a> {
    results: &'a AeroResults,
    bands_hz: &'a [f64],
    receivers: &'a [AeroReceiver],
    seed_comparison: SeedComparison,
}

/// Write the aero files into `dir`, add `"aero"` (per receiver and band) and
/// `"rolling_share"` (per receiver) to `summary.json` and append the aero section to
/// `report.md` (both written by the FE run before). Returns the files written.
pub fn write_all(
    dir: &Path,
    a: &AeroResults,
    bands_hz: &[f64],
    rec: &[AeroReceiver],
) -> Result<Vec<PathBuf>, AeroError> {
    let mut files = vec![];
    let mut put = |name: &str, text: &str| -> Result<(), AeroError> {
        let p = dir.join(name);
        write_atomic(&p, text)?;
        files.push(p);
        Ok(())
    };
    let mut t = String::from(
        "band_hz,status,acoustics,elements_per_wavelength,image_minus_fe_db_max,bins,blocks,\
         mapped_cells,mapped_points,mapping_s,sources_s,solve_s,image_s\n",
    );
    for b in &a.bands {
        let _ = writeln!(
            t,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            b.band_hz,
            b.status.name(),
            b.acoustics.name(),
            b.elements_per_wavelength.map(f).unwrap_or_default(),
            image_minus_fe_db(b).map(f).unwrap_or_default(),
            b.bins_hz.len(),
            b.blocks,
            b.mapped_cells,
            b.mapped_points,
            f(b.mapping_s),
            f(b.sources_s),
            f(b.solve_s),
            f(b.image_s)
        );
    }
    put("aero_bands.csv", &t)?;
    let mut t = String::from("set,receiver,y_m,z_m");
    for b in bands_hz {
        let _ = write!(t, ",aero_{b}_hz");
    }
    t.push_str(",aero_dBA,rolling_dBA,total_dBA,rolling_share\n");
    for r in rec {
        let _ = write!(t, "{},{},{},{}", r.set, r.name, f(r.y), f(r.z));
        for l in &r.aero_db {
            let _ = write!(t, ",{}", l.map(f).unwrap_or_default());
        }
        let _ = writeln!(
            t,
            ",{},{},{},{}",
            f(r.aero_dba),
            f(r.rolling_dba),
            f(r.total_dba),
            f(r.rolling_share)
        );
    }
    put("aero_receivers.csv", &t)?;
    let plots = plots(dir, bands_hz, rec)?;
    let cmp = seed_comparison(bands_hz, rec);
    let p = dir.join("aero.json");
    let text = serde_json::to_string_pretty(&AeroJson {
        results: a,
        bands_hz,
        receivers: rec,
        seed_comparison: cmp.clone(),
    })
    .map_err(|e| json_err(&p, e))?;
    put("aero.json", &text)?;
    // summary.json: additive keys
    let p = dir.join("summary.json");
    let mut v: serde_json::Value = match std::fs::read_to_string(&p) {
        Ok(t) => serde_json::from_str(&t).map_err(|e| json_err(&p, e))?,
        Err(_) => serde_json::json!({}),
    };
    if let Some(list) = v.get_mut("receivers").and_then(|x| x.as_array_mut()) {
        for (x, r) in list.iter_mut().zip(rec) {
            if let Some(o) = x.as_object_mut() {
                o.insert("aero".into(), serde_json::json!(r.aero_db));
                o.insert("aero_dba".into(), serde_json::json!(r.aero_dba));
                o.insert("total_with_aero_dba".into(), serde_json::json!(r.total_dba));
                o.insert("rolling_share".into(), serde_json::json!(r.rolling_share));
            }
        }
    }
    if let Some(o) = v.as_object_mut() {
        o.insert(
            "aero".into(),
            serde_json::json!({
                "bands_hz": bands_hz,
                "status": a.bands.iter().map(|b| b.status.name()).collect::<Vec<_>>(),
                "acoustics": a.bands.iter().map(|b| b.acoustics.name()).collect::<Vec<_>>(),
                "image_minus_fe_db_max": a.bands.iter().map(image_minus_fe_db).collect::<Vec<_>>(),
                "flagged_bands_hz": a.bands.iter()
                    .filter(|b| b.status != super::BandStatus::Resolved)
                    .map(|b| b.band_hz).collect::<Vec<_>>(),
                "cutoff_hz": a.cutoff_hz,
                "bin_spacing_hz": a.bin_spacing_hz,
                "lowest_resolved_hz": a.lowest_resolved_hz,
                "blocks": a.blocks,
                "les_steps": a.les_steps,
                "les_cells": a.les_cells,
                "cell_steps_per_s": a.cell_steps_per_s,
                "les_s": a.les_s,
                "elapsed_s": a.elapsed_s,
                "seed_comparison": cmp,
            }),
        );
    }
    let text = serde_json::to_string_pretty(&v).map_err(|e| json_err(&p, e))?;
    put("summary.json", &text)?;
    let p = dir.join("report.md");
    let mut m = std::fs::read_to_string(&p).unwrap_or_default();
    m.push_str(&section(a, bands_hz, rec, &cmp));
    for (p, caption) in &plots {
        if let Some(name) = p.file_name().and_then(|n| n.to_str()) {
            let _ = writeln!(m, "\n{caption}:\n\n![{caption}]({name})");
        }
    }
    put("report.md", &m)?;
    files.extend(plots.into_iter().map(|(p, _)| p));
    Ok(files)
}

/// The seed's stated aero levels on the V1–V9 line (height m, dB(A)): 0.2 m, axle height
/// (the maximum) and 1.2 m.
const SEED_AERO_VERTICAL_DBA: [(f64, f64); 3] = [(0.2, 105.96), (0.502, 109.74), (1.2, 102.33)];

/// `aero_spectra.svg` (V5: aero, rolling and their sum per band; seed Fig. 6) and
/// `aero_vertical.svg` (V1–V9 in dB(A) with the seed's three stated aero levels; Fig. 11), with
/// their captions.
fn plots(
    dir: &Path,
    bands_hz: &[f64],
    rec: &[AeroReceiver],
) -> Result<Vec<(PathBuf, String)>, AeroError> {
    use crate::plots::{spectra_svg, xy_svg, Curve, XySeries};
    let err = |p: &Path| {
        let file = p.display().to_string();
        move |m: String| AeroError::Io {
            file,
            source: std::io::Error::other(m),
        }
    };
    let mut out = vec![];
    let v: Vec<&AeroReceiver> = rec.iter().filter(|r| r.set == "vertical-1m").collect();
    if let Some(v5) = v.iter().find(|r| (r.z - 0.502).abs() < 1e-6) {
        let aero: Vec<f64> = v5.aero_db.iter().map(|l| l.unwrap_or(f64::NAN)).collect();
        // rolling = total − aero, by energy
        let rolling: Vec<f64> = v5
            .total_db
            .iter()
            .zip(&v5.aero_db)
            .map(|(t, a)| {
                let e = 10f64.powf(t / 10.0) - a.map_or(0.0, |a| 10f64.powf(a / 10.0));
                if e > 0.0 {
                    10.0 * e.log10()
                } else {
                    f64::NAN
                }
            })
            .collect();
        let p = dir.join("aero_spectra.svg");
        spectra_svg(
            &p,
            "V5 (1 m, axle height): rolling, aero and total",
            "SPL, dB re 20 µPa",
            bands_hz,
            &[
                Curve {
                    name: "rolling",
                    levels: &rolling,
                },
                Curve {
                    name: "aero",
                    levels: &aero,
                },
                Curve {
                    name: "total",
                    levels: &v5.total_db,
                },
            ],
        )
        .map_err(err(&p))?;
        out.push((
            p,
            "Near-field spectra at V5: rolling, aero and their energy sum (seed Fig. 6)".into(),
        ));
    }
    if !v.is_empty() {
        let z: Vec<f64> = v.iter().map(|r| r.z).collect();
        let aero: Vec<f64> = v.iter().map(|r| r.aero_dba).collect();
        let rolling: Vec<f64> = v.iter().map(|r| r.rolling_dba).collect();
        let total: Vec<f64> = v.iter().map(|r| r.total_dba).collect();
        let (sz, sl): (Vec<f64>, Vec<f64>) = SEED_AERO_VERTICAL_DBA.iter().copied().unzip();
        let p = dir.join("aero_vertical.svg");
        let line = |name, y| XySeries {
            name,
            x: &z,
            y,
            markers_only: false,
        };
        xy_svg(
            &p,
            "Vertical line 1 m from the centre line: aero and rolling",
            "height above the rail top, m",
            "overall, dB(A)",
            false,
            &[
                line("rolling", &rolling),
                line("aero", &aero),
                line("total", &total),
                XySeries {
                    name: "seed aero (0.2 m, max, 1.2 m)",
                    x: &sz,
                    y: &sl,
                    markers_only: true,
                },
            ],
        )
        .map_err(err(&p))?;
        out.push((
            p,
            "V1–V9: aero, rolling and total dB(A), with the seed's three stated aero levels \
             (Fig. 11)"
                .into(),
        ));
    }
    Ok(out)
}

/// In a band propagated by the FE domain: the image integral's level minus the FE
/// domain's, dB, at the receiver where they differ most (signed); `None` otherwise.
pub fn image_minus_fe_db(b: &super::AeroBand) -> Option<f64> {
    if b.acoustics != super::AeroAcoustics::FeDomain
        || b.image_mean_square.len() != b.mean_square.len()
    {
        return None;
    }
    b.mean_square
        .iter()
        .zip(&b.image_mean_square)
        .filter(|(fe, im)| **fe > 0.0 && **im > 0.0)
        .map(|(fe, im)| 10.0 * (im / fe).log10())
        .max_by(|x, y| x.abs().total_cmp(&y.abs()))
}

/// The aero section of the FE report.
pub fn section(
    a: &AeroResults,
    bands_hz: &[f64],
    rec: &[AeroReceiver],
    c: &SeedComparison,
) -> String {
    let mut m = String::new();
    let _ = writeln!(
        m,
        "\n## Aerodynamic noise (Lighthill), beside the seed (untuned)\n"
    );
    let _ = writeln!(
        m,
        "LES {}×{}×{} cells ({} in all), {} steps (start-up included), a sample every {} steps, \
         {} Hann blocks of {} samples: bin spacing {:.1} Hz; grid cut-off U/(4Δx) = {:.0} Hz; \
         lowest resolved band {}. Bands not resolved are flagged below; bands above the \
         cut-off have no aero level (the energy sum there is rolling noise alone).\n",
        a.les_dims[0],
        a.les_dims[1],
        a.les_dims[2],
        a.les_cells,
        a.les_steps,
        a.sample_every,
        a.blocks,
        a.block_len,
        a.bin_spacing_hz,
        a.cutoff_hz,
        a.lowest_resolved_hz
            .map_or("none".into(), |f| format!("{f} Hz"))
    );
    let _ = writeln!(
        m,
        "Acoustics per band (`aero.acoustics`): `image-integral` is Lighthill's integral over \
         the source region with the images of the slab top and the y = 0 symmetry plane — \
         free along the track, no scattering by the wheel and the rail; the full chain's \
         choice in every band. With `auto`, a band goes through the 3-D FE air where its P2 \
         mesh resolves it (P2 elements per wavelength at the band's upper edge in brackets), \
         else through the integral; in the FE bands \"image − FE\" is the two's largest \
         level difference over the receivers (the FE air's rigid ends at |x| = 0.65 m image a \
         compact source every 1.3 m along the track).\n"
    );
    let _ = writeln!(m, "| quantity | seed | ours |\n|---|---|---|");
    let _ = writeln!(
        m,
        "| aero dominates | below 300 Hz | {} |",
        if c.aero_dominant_bands_hz.is_empty() {
            "in no band".to_string()
        } else {
            format!(
                "{} Hz",
                c.aero_dominant_bands_hz
                    .iter()
                    .map(|b| b.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    );
    let _ = writeln!(
        m,
        "| aero share of the energy (V1–V9) | 13–21 % | {:.2}–{:.2} % |",
        100.0 * c.aero_share_range[0],
        100.0 * c.aero_share_range[1]
    );
    let _ = writeln!(
        m,
        "| V1–V9 aero maximum | 109.74 dB(A) at axle height | {:.2} dB(A) at {} m |",
        c.vline_max_dba.0, c.vline_max_dba.1
    );
    let _ = writeln!(
        m,
        "| aero at 0.2 m | 105.96 dB(A) | {:.2} dB(A) |",
        c.vline_0p2_dba
    );
    let _ = writeln!(
        m,
        "| aero at 1.2 m | 102.33 dB(A) | {:.2} dB(A) |",
        c.vline_1p2_dba
    );
    let _ = writeln!(
        m,
        "| V1–V9 aero spread | 7.4 dB(A) | {:.2} dB(A) |",
        c.vline_spread_dba
    );
    let _ = writeln!(
        m,
        "| aero directivity maximum (2.5 m arc) | 70–90° | {} |",
        c.arc_max.as_deref().unwrap_or("")
    );
    let _ = writeln!(m, "\n### Per band: status and cost\n");
    let _ = writeln!(
        m,
        "| band Hz | status | acoustics (P2/λ) | image − FE dB | bins | blocks | mapping s | sources s | solve s | image s | aero at V5 dB | total at V5 dB |\n|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let v5 = rec
        .iter()
        .find(|r| r.set == "vertical-1m" && (r.z - 0.502).abs() < 1e-6);
    for (k, b) in a.bands.iter().enumerate() {
        let status = if b.status == super::BandStatus::Resolved {
            "resolved".to_string()
        } else {
            format!("**{}**", b.status.name())
        };
        let _ = writeln!(
            m,
            "| {} | {} | {}{} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {} |",
            bands_hz.get(k).copied().unwrap_or(b.band_hz),
            status,
            b.acoustics.name(),
            b.elements_per_wavelength
                .filter(|_| b.acoustics == super::AeroAcoustics::FeDomain)
                .map_or(String::new(), |e| format!(" ({e:.1})")),
            image_minus_fe_db(b).map_or(String::new(), |d| format!("{d:+.1}")),
            b.bins_hz.len(),
            b.blocks,
            b.mapping_s,
            b.sources_s,
            b.solve_s,
            b.image_s,
            v5.and_then(|r| r.aero_db.get(k).copied().flatten())
                .map_or(String::new(), |l| format!("{l:.1}")),
            v5.and_then(|r| r.total_db.get(k))
                .map_or(String::new(), |l| format!("{l:.1}")),
        );
    }
    let _ = writeln!(m, "\n### Per receiver, dB(A)\n");
    let _ = writeln!(
        m,
        "| set | receiver | aero | rolling | total | rolling share |\n|---|---|---|---|---|---|"
    );
    for r in rec {
        let _ = writeln!(
            m,
            "| {} | {} | {:.1} | {:.1} | {:.1} | {:.1} % |",
            r.set,
            r.name,
            r.aero_dba,
            r.rolling_dba,
            r.total_dba,
            100.0 * r.rolling_share
        );
    }
    if a.computed_bands == 0 {
        let _ = writeln!(
            m,
            "\nCost: every aero band came from the store (`OUT/store`): nothing was recomputed \
             in this run ({:.1} s).",
            a.elapsed_s
        );
    } else {
        let _ = writeln!(
            m,
            "\nCost: LES {} steps in this run at {:.3e} cell-steps/s ({:.1} s); {} bands \
             computed; aero stage {:.1} s.",
            a.les_steps_run, a.cell_steps_per_s, a.les_s, a.computed_bands, a.elapsed_s
        );
    }
    m
}
