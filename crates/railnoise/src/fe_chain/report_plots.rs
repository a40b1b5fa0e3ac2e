//! The FE report's plots, the seed's figures drawn from the chain's receivers:
//! - `spectra.svg`: the near-field spectra at V5 (1 m, axle height) per component (seed Fig. 6,
//!   rolling part);
//! - `vertical.svg`: overall dB(A) on V1–V9 (Fig. 11), with the two values the seed states;
//! - `lateral.svg`: the decay along the rail-top line to 30 m (Fig. 12), with the seed's values;
//! - `components.svg`: each component's share of the band energy over all receivers
//!   (Fig. 13–16);
//! - `directivity.svg`: overall dB(A) on the 2.5 m arc per component, as a polar plot (Fig. 17);
//! - `directivity_bands.svg`: the total's band level on the arc at 1, 2, 4 and 5 kHz (the
//!   bands the seed's Fig. 17 draws; those of them the run has).
//!
//! A plot whose receiver set the scenario lacks is left out (and so is its line in the report).

use std::path::{Path, PathBuf};

use super::{FeChainError, FeReceiver, FeResults};
use crate::pipeline::LabelledSpectrum;
use crate::plots::{polar_svg, shares_svg, spectra_svg, xy_svg, Curve, PolarCurve, XySeries};

/// Seed §4.3.1 (Fig. 11): the V1–V9 maximum, 128.05 dB(A) at axle height 0.502 m, and the
/// minimum, 114.25 dB(A) at 0.2 m; the only two values the text gives.
pub const SEED_VERTICAL_DBA: [(f64, f64); 2] = [(0.502, 128.05), (0.2, 114.25)];

/// The seed's lateral decay (§4.3, Fig. 12, A-weighted overall SPL at rail-top height): 81
/// dB(A) at 7.5 m, about 69 dB(A) at 30 m; "approximately exponential" decay within 7.5 m,
/// "nearly linear" beyond.
pub const SEED_LATERAL_DBA: [(f64, f64); 2] = [(7.5, 81.0), (30.0, 69.0)];

/// Seed §4.4 (Fig. 16–17): the bands whose directivity on the 2.5 m arc the seed draws, Hz.
pub const DIRECTIVITY_BANDS_HZ: [f64; 4] = [1000.0, 2000.0, 4000.0, 5000.0];

fn plot_error(path: &Path, message: String) -> FeChainError {
    FeChainError::Io {
        file: path.display().to_string(),
        source: std::io::Error::other(message),
    }
}

/// Each rolling component's share (%) of the band energy summed over every receiver, as
/// `shares[component][band]` for rail, wheel, slab (the order `shares_svg` draws).
pub fn component_shares(r: &FeResults) -> Vec<Vec<f64>> {
    let n = r.bands_hz.len();
    // e[c][i]: component c's energy in band i, summed over the receivers
    let e: Vec<Vec<f64>> = (0..3)
        .map(|c| {
            (0..n)
                .map(|i| {
                    r.receivers
                        .iter()
                        .filter_map(|x| components(x)[c].1.levels_db.get(i))
                        .map(|l| 10f64.powf(l / 10.0))
                        .sum::<f64>()
                })
                .collect()
        })
        .collect();
    (0..3)
        .map(|c| {
            (0..n)
                .map(|i| {
                    let t = e[0][i] + e[1][i] + e[2][i];
                    if t > 0.0 {
                        100.0 * e[c][i] / t
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect()
}

/// One polar plot of `levels[c]` at `angles` (degrees), named `names[c]`.
fn polar(
    path: &Path,
    title: &str,
    names: &[&str],
    angles: &[f64],
    levels: &[Vec<f64>],
) -> Result<(), FeChainError> {
    let curves: Vec<PolarCurve<'_>> = names
        .iter()
        .zip(levels)
        .map(|(n, l)| PolarCurve {
            name: n,
            angles_deg: angles,
            levels: l,
        })
        .collect();
    polar_svg(path, title, &curves).map_err(|m| plot_error(path, m))
}

fn overall(c: &LabelledSpectrum) -> f64 {
    c.overall_dba.unwrap_or(f64::NAN)
}

/// The four components of `x` with their legend names, in the colour order of every plot.
fn components(x: &FeReceiver) -> [(&'static str, &LabelledSpectrum); 4] {
    [
        ("rail", &x.rail),
        ("wheel", &x.wheel),
        ("slab", &x.slab),
        ("total", &x.total),
    ]
}

/// Write the plots into `dir`; returns each file with its caption, in report order.
pub fn write(dir: &Path, r: &FeResults) -> Result<Vec<(PathBuf, String)>, FeChainError> {
    let mut out = Vec::new();
    let set =
        |name: &str| -> Vec<&FeReceiver> { r.receivers.iter().filter(|x| x.set == name).collect() };
    let vline = set("vertical-1m");
    if let Some(v5) = vline.iter().find(|x| x.name == "V5") {
        let p = dir.join("spectra.svg");
        let curves: Vec<Curve<'_>> = components(v5)
            .iter()
            .map(|(n, c)| Curve {
                name: n,
                levels: &c.levels_db,
            })
            .collect();
        spectra_svg(
            &p,
            &format!("Rolling noise at V5 (y {} m, z {} m)", v5.y, v5.z),
            "L_p, dB re 20 µPa",
            &r.bands_hz,
            &curves,
        )
        .map_err(|m| plot_error(&p, m))?;
        out.push((
            p,
            "Near-field spectra at V5 per component (seed Fig. 6, rolling part)".into(),
        ));
    }
    if !vline.is_empty() {
        let p = dir.join("vertical.svg");
        let z: Vec<f64> = vline.iter().map(|x| x.z).collect();
        let levels: Vec<Vec<f64>> = (0..4)
            .map(|k| vline.iter().map(|x| overall(components(x)[k].1)).collect())
            .collect();
        let (sz, sl): (Vec<f64>, Vec<f64>) = SEED_VERTICAL_DBA.iter().copied().unzip();
        let mut series: Vec<XySeries<'_>> = ["rail", "wheel", "slab", "total"]
            .iter()
            .zip(&levels)
            .map(|(n, l)| XySeries {
                name: n,
                x: &z,
                y: l,
                markers_only: false,
            })
            .collect();
        series.push(XySeries {
            name: "seed (max, min)",
            x: &sz,
            y: &sl,
            markers_only: true,
        });
        xy_svg(
            &p,
            "Vertical line 1 m from the centre line",
            "height above the rail top, m",
            "overall, dB(A)",
            false,
            &series,
        )
        .map_err(|m| plot_error(&p, m))?;
        out.push((
            p,
            "V1–V9, overall dB(A), with the seed's two stated values (Fig. 11)".into(),
        ));
    }
    let lateral = set("lateral-rail-top");
    if !lateral.is_empty() {
        let p = dir.join("lateral.svg");
        let y: Vec<f64> = lateral.iter().map(|x| x.y).collect();
        let total: Vec<f64> = lateral.iter().map(|x| overall(&x.total)).collect();
        let (sy, sl): (Vec<f64>, Vec<f64>) = SEED_LATERAL_DBA.iter().copied().unzip();
        xy_svg(
            &p,
            "Lateral line at rail-top height",
            "distance from the centre line, m",
            "total, dB(A)",
            true,
            &[
                XySeries {
                    name: "FE chain",
                    x: &y,
                    y: &total,
                    markers_only: false,
                },
                XySeries {
                    name: "seed",
                    x: &sy,
                    y: &sl,
                    markers_only: true,
                },
            ],
        )
        .map_err(|m| plot_error(&p, m))?;
        out.push((
            p,
            "Lateral decay to 30 m, with the seed's values (Fig. 12)".into(),
        ));
    }
    if !r.receivers.is_empty() {
        let shares = component_shares(r);
        let labels: Vec<String> = r
            .bands_hz
            .iter()
            .map(|f| crate::plots::hz_label(*f))
            .collect();
        let p = dir.join("components.svg");
        shares_svg(
            &p,
            "Component split of the rolling noise at the receivers",
            &labels,
            &["rail", "wheel", "slab"],
            &shares,
        )
        .map_err(|m| plot_error(&p, m))?;
        out.push((
            p,
            "Component contributions per band (seed Fig. 13–16)".into(),
        ));
    }
    let arc = set("arc-2.5m");
    if arc.len() > 1 {
        let p = dir.join("directivity.svg");
        // the arc is about the track centre line at the rail top: θ from the ground
        let angles: Vec<f64> = arc.iter().map(|x| x.z.atan2(x.y).to_degrees()).collect();
        let levels: Vec<Vec<f64>> = (0..4)
            .map(|k| arc.iter().map(|x| overall(components(x)[k].1)).collect())
            .collect();
        polar(
            &p,
            "Directivity on the 2.5 m arc, overall dB(A)",
            &["rail", "wheel", "slab", "total"],
            &angles,
            &levels,
        )?;
        out.push((p, "Directivity on the 2.5 m arc (seed Fig. 17)".into()));
        // the seed's Fig. 17 bands: the total's band level on the arc, one curve per band
        let bands: Vec<(f64, usize)> = DIRECTIVITY_BANDS_HZ
            .iter()
            .filter_map(|f| r.bands_hz.iter().position(|b| b == f).map(|i| (*f, i)))
            .collect();
        if !bands.is_empty() {
            let p = dir.join("directivity_bands.svg");
            let names: Vec<String> = bands
                .iter()
                .map(|(f, _)| format!("{} Hz", crate::plots::hz_label(*f)))
                .collect();
            let levels: Vec<Vec<f64>> = bands
                .iter()
                .map(|&(_, i)| {
                    arc.iter()
                        .map(|x| x.total.levels_db.get(i).copied().unwrap_or(f64::NAN))
                        .collect()
                })
                .collect();
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            polar(
                &p,
                "Directivity on the 2.5 m arc per band, total, dB",
                &names,
                &angles,
                &levels,
            )?;
            out.push((
                p,
                "Directivity on the 2.5 m arc at the seed's bands, 1, 2, 4 and 5 kHz (Fig. 17)"
                    .into(),
            ));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectrum(name: &str, levels: &[f64]) -> LabelledSpectrum {
        LabelledSpectrum {
            name: name.into(),
            levels_db: levels.to_vec(),
            overall_db: 10.0
                * levels
                    .iter()
                    .map(|l| 10f64.powf(l / 10.0))
                    .sum::<f64>()
                    .log10(),
            overall_dba: Some(levels.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
        }
    }

    fn receiver(set: &str, name: &str, y: f64, z: f64, base: f64) -> FeReceiver {
        FeReceiver {
            set: set.into(),
            name: name.into(),
            y,
            z,
            rail: spectrum("rail", &[base, base + 3.0, base + 1.0, base]),
            wheel: spectrum("wheel", &[base - 10.0, base, base + 2.0, base]),
            slab: spectrum("slab", &[base - 30.0; 4]),
            total: spectrum("total", &[base + 0.5, base + 4.8, base + 4.6, base + 3.0]),
        }
    }

    fn results(receivers: Vec<FeReceiver>) -> FeResults {
        FeResults {
            // four bands, not three: a band × component mix-up must not pass unnoticed
            bands_hz: vec![1000.0, 1250.0, 1600.0, 2000.0],
            bands: Vec::new(),
            receivers,
            shares: super::super::Shares {
                rail: 0.7,
                wheel: 0.3,
                slab: 0.0,
            },
            radius_m: 1.3,
            ie_order: 6,
            computed_bands: 4,
            elapsed_s: 0.0,
            radiation: "3d".into(),
            reduced: Vec::new(),
        }
    }

    #[test]
    fn every_figure_is_drawn_from_its_receiver_set_and_absent_sets_draw_none() {
        let dir = std::env::temp_dir().join(format!("railnoise-fe-plots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut rec = Vec::new();
        for (i, z) in [0.2, 0.502, 0.8].iter().enumerate() {
            rec.push(receiver(
                "vertical-1m",
                &format!("V{}", 4 + i),
                1.0,
                *z,
                90.0,
            ));
        }
        for y in [2.5, 7.5, 30.0] {
            rec.push(receiver(
                "lateral-rail-top",
                &format!("L{y}"),
                y,
                0.0,
                90.0 - y,
            ));
        }
        for a in [0.0f64, 45.0, 90.0] {
            let (s, c) = a.to_radians().sin_cos();
            rec.push(receiver(
                "arc-2.5m",
                &format!("A{a}"),
                2.5 * c,
                2.5 * s,
                80.0,
            ));
        }
        let figures = write(&dir, &results(rec)).unwrap();
        let names: Vec<String> = figures
            .iter()
            .map(|(p, _)| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "spectra.svg",
                "vertical.svg",
                "lateral.svg",
                "components.svg",
                "directivity.svg",
                "directivity_bands.svg"
            ]
        );
        // the per-band directivity draws the run's bands among 1, 2, 4, 5 kHz: 1k and 2k here
        let d = std::fs::read_to_string(dir.join("directivity_bands.svg")).unwrap();
        assert!(d.contains("1k Hz") && d.contains("2k Hz") && !d.contains("4k Hz"));
        for (p, caption) in &figures {
            let svg = std::fs::read_to_string(p).unwrap();
            assert!(
                svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
                "{caption}"
            );
        }
        // V5's spectra carry all four components in the legend
        let s = std::fs::read_to_string(dir.join("spectra.svg")).unwrap();
        for n in ["rail", "wheel", "slab", "total", "V5"] {
            assert!(s.contains(n), "{n} not in spectra.svg");
        }
        // the lateral plot carries the seed's markers beside the chain
        let l = std::fs::read_to_string(dir.join("lateral.svg")).unwrap();
        assert!(l.contains("seed") && l.contains("FE chain"));
        // only the vertical line: its two plots, plus the split, and nothing else
        // the split per band, per component: at one receiver band 0 is rail : wheel : slab
        // = 1 : 0.1 : 0.001 (levels base, base − 10, base − 30), band 3 rail = wheel
        let one = results(vec![receiver("vertical-1m", "V1", 1.0, 0.0, 90.0)]);
        let sh = component_shares(&one);
        assert_eq!((sh.len(), sh[0].len()), (3, 4));
        let t = 1.0 + 0.1 + 0.001;
        assert!((sh[0][0] - 100.0 / t).abs() < 1e-9, "{sh:?}");
        assert!((sh[1][0] - 10.0 / t).abs() < 1e-9, "{sh:?}");
        assert!((sh[2][0] - 0.1 / t).abs() < 1e-9, "{sh:?}");
        assert!((sh[0][3] - sh[1][3]).abs() < 1e-9, "{sh:?}");
        for i in 0..4 {
            let sum: f64 = (0..3).map(|c| sh[c][i]).sum();
            assert!((sum - 100.0).abs() < 1e-9, "band {i}: {sum}");
        }
        let only = vec![receiver("vertical-1m", "V1", 1.0, 0.0, 90.0)];
        let figures = write(&dir, &results(only)).unwrap();
        assert_eq!(figures.len(), 2, "{figures:?}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
