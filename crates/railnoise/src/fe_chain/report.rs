//! The FE chain's files: `p_<band>.vtu`, `receivers.csv`, `acoustic_bands.csv`,
//! `response.csv`, `results.json`, `summary.json` and `report.md` with the analytic path and
//! the seed's figures beside it.

use std::fmt::Write as _;
use std::path::Path;

use railnoise_core::c64;
use railnoise_helmholtz::model::Solution;
use railnoise_mesh::{Field, VtuWriter};
use serde::Serialize;

use super::domain::AirDomain;
use super::{accuracy, complex, write_atomic, FeChainError, FeResults};
use crate::pipeline::{LabelledSpectrum, RollingResults};

/// `p_<label>.vtu`: the complex pressure of rail, wheel, slab and their sum on the band's
/// (linear) air mesh.
pub fn write_band_vtu(
    dir: &Path,
    label: &str,
    d: &AirDomain,
    sols: &[Solution],
) -> Result<(), FeChainError> {
    let n = d.mesh.n_nodes();
    let field = |k: usize| -> Vec<c64> { sols.get(k).map_or(vec![], |s| s.p[..n].to_vec()) };
    let (r, w, s) = (field(0), field(1), field(2));
    let t: Vec<c64> = (0..n)
        .map(|i| {
            r.get(i).copied().unwrap_or_default()
                + w.get(i).copied().unwrap_or_default()
                + s.get(i).copied().unwrap_or_default()
        })
        .collect();
    let path = dir.join(format!("p_{label}.vtu"));
    let mut vtu = VtuWriter::new(&d.mesh);
    vtu.point_field("p_rail", Field::ComplexScalar(&r))?
        .point_field("p_wheel", Field::ComplexScalar(&w))?
        .point_field("p_slab", Field::ComplexScalar(&s))?
        .point_field("p_total", Field::ComplexScalar(&t))?;
    vtu.write(&path)?;
    Ok(())
}

fn f(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        String::new()
    }
}

/// The `--json` summary of an FE run.
#[derive(Debug, Serialize)]
pub struct FeSummary<'a> {
    /// "fe".
    pub model: &'static str,
    /// Per band.
    pub acoustic_bands: Vec<super::AcousticBand>,
    /// Rolling energy shares.
    pub shares: super::Shares,
    /// Bands whose expected error exceeds the resolved limit.
    pub unresolved_bands_hz: Vec<f64>,
    /// Overall total SPL at each receiver, dB(A).
    pub receivers: Vec<ReceiverOverall<'a>>,
    /// Air radius, m.
    pub radius_m: f64,
    /// Infinite-element order.
    pub ie_order: usize,
    /// Bands computed in this run.
    pub computed_bands: usize,
    /// Seconds.
    pub elapsed_s: f64,
    /// Per band |a_r| and decay rate of the finite, periodic and analytic tracks (runs with
    /// the periodic track; [`super::report_track`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub track_models: Option<Vec<super::report_track::TrackModelRow>>,
    /// Per band the strong coupling's largest level difference from one-way and its
    /// iterations (runs with `acoustic_domain.coupling = "strong"`; [`super::strong`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coupling: Option<super::strong::CouplingSummary>,
}

/// One receiver's overall levels.
#[derive(Debug, Serialize)]
pub struct ReceiverOverall<'a> {
    /// Set.
    pub set: &'a str,
    /// Name.
    pub name: &'a str,
    /// Total, dB(A).
    pub total_dba: Option<f64>,
    /// Rail, dB(A).
    pub rail_dba: Option<f64>,
    /// Wheel, dB(A).
    pub wheel_dba: Option<f64>,
    /// Slab, dB(A).
    pub slab_dba: Option<f64>,
}

/// The summary of `r`.
pub fn summary(r: &FeResults) -> FeSummary<'_> {
    FeSummary {
        model: "fe",
        acoustic_bands: r.acoustic_bands(),
        shares: r.shares,
        unresolved_bands_hz: r
            .bands
            .iter()
            .filter(|b| !b.resolved)
            .map(|b| b.band_hz)
            .collect(),
        receivers: r
            .receivers
            .iter()
            .map(|x| ReceiverOverall {
                set: &x.set,
                name: &x.name,
                total_dba: x.total.overall_dba,
                rail_dba: x.rail.overall_dba,
                wheel_dba: x.wheel.overall_dba,
                slab_dba: x.slab.overall_dba,
            })
            .collect(),
        radius_m: r.radius_m,
        ie_order: r.ie_order,
        computed_bands: r.computed_bands,
        elapsed_s: r.elapsed_s,
        track_models: None,
        coupling: super::strong::summary(r),
    }
}

fn json_text(v: &impl Serialize, file: &Path) -> Result<String, FeChainError> {
    serde_json::to_string_pretty(v).map_err(|e| FeChainError::Io {
        file: file.display().to_string(),
        source: std::io::Error::other(e),
    })
}

fn shares_of(
    rec: &[(&LabelledSpectrum, &LabelledSpectrum, &LabelledSpectrum)],
    bands: &[f64],
) -> [f64; 3] {
    let g: Vec<f64> = bands
        .iter()
        .map(|&b| railnoise_post::Weighting::A.power_gain(b))
        .collect();
    let mut e = [0.0; 3];
    for (r, w, s) in rec {
        for (k, c) in [r, w, s].iter().enumerate() {
            e[k] += c
                .levels_db
                .iter()
                .zip(&g)
                .map(|(l, g)| 10f64.powf(l / 10.0) * g)
                .sum::<f64>();
        }
    }
    let t: f64 = e.iter().sum();
    e.map(|x| if t > 0.0 { x / t } else { 0.0 })
}

/// Write every table of the FE run into `dir`; `analytic`: the analytic path on the same
/// scenario, for the side-by-side report. Returns the files written.
pub fn write_all(
    dir: &Path,
    r: &FeResults,
    analytic: Option<&RollingResults>,
    title: &str,
) -> Result<Vec<std::path::PathBuf>, FeChainError> {
    let mut files = Vec::new();
    let mut put = |name: &str, text: &str| -> Result<(), FeChainError> {
        let p = dir.join(name);
        write_atomic(&p, text)?;
        files.push(p);
        Ok(())
    };
    // receivers.csv: the analytic path's layout
    let mut t = String::from("set,receiver,y_m,z_m,component");
    for b in &r.bands_hz {
        let _ = write!(t, ",{b}_hz");
    }
    t.push_str(",overall_db,overall_dBA\n");
    for x in &r.receivers {
        for c in [&x.rail, &x.wheel, &x.slab, &x.total] {
            let _ = write!(t, "{},{},{},{},{}", x.set, x.name, f(x.y), f(x.z), c.name);
            for l in &c.levels_db {
                let _ = write!(t, ",{}", f(*l));
            }
            let _ = writeln!(
                t,
                ",{},{}",
                f(c.overall_db),
                c.overall_dba.map(f).unwrap_or_default()
            );
        }
    }
    put("receivers.csv", &t)?;
    // acoustic_bands.csv
    let mut t = String::from(
        "band_hz,level,dofs,elements_per_wavelength,elements_per_wavelength_near,expected_rel_error,resolved,\
         build_s,factorise_s,solve_s,structure_s,peak_memory_mb,transfer_ratio_rail,\
         transfer_ratio_wheel,transfer_ratio_slab,volume_velocity_defect_rail,\
         volume_velocity_defect_wheel,volume_velocity_defect_slab\n",
    );
    for b in &r.bands {
        let defect = |k: usize| {
            b.checks
                .volume_velocity_defect
                .map_or(String::new(), |d| format!("{:.2e}", d[k]))
        };
        let _ = writeln!(
            t,
            "{},{},{},{},{},{:.3e},{},{},{},{},{},{:.0},{},{},{},{},{},{}",
            b.band_hz,
            b.level,
            b.dofs,
            f(b.elements_per_wavelength),
            f(b.elements_per_wavelength_near),
            b.expected_rel_error,
            b.resolved,
            f(b.build_s),
            f(b.factorise_s),
            f(b.solve_s),
            f(b.structure_s),
            b.peak_memory_mb,
            f(b.transfer_ratio[0]),
            f(b.transfer_ratio[1]),
            f(b.transfer_ratio[2]),
            defect(0),
            defect(1),
            defect(2),
        );
    }
    put("acoustic_bands.csv", &t)?;
    // response.csv: FE receptances, force and surface velocities
    let mut t = String::from(
        "band_hz,wheel_receptance_m_per_n,rail_receptance_m_per_n,force_db_re_1N,\
         wheel_velocity_db,rail_velocity_db,slab_velocity_db\n",
    );
    let db = |ms: f64| 10.0 * (ms / 1e-18).log10();
    for b in &r.bands {
        let _ = writeln!(
            t,
            "{},{:.4e},{:.4e},{},{},{},{}",
            b.band_hz,
            complex(b.wheel_receptance).norm(),
            complex(b.rail_receptance).norm(),
            f(20.0 * b.force_rms.log10()),
            f(db(b.mean_square_velocity[0])),
            f(db(b.mean_square_velocity[1])),
            f(db(b.mean_square_velocity[2])),
        );
    }
    put("response.csv", &t)?;
    let p = dir.join("results.json");
    put("results.json", &json_text(r, &p)?)?;
    let track = super::report_track::rows(r, analytic);
    let mut plots = Vec::new();
    if let Some(rows) = &track {
        put("track_models.csv", &super::report_track::csv(rows))?;
        let p = dir.join("track_models.svg");
        super::report_track::svg(&p, rows)?;
        plots.push(p);
    }
    let p = dir.join("summary.json");
    let mut sum = summary(r);
    sum.track_models = track.clone();
    put("summary.json", &json_text(&sum, &p)?)?;
    let mut md = report_md(r, analytic, title);
    // the seed's figures as plots, after the headline (before the first table section)
    let figures = super::report_plots::write(dir, r)?;
    if !figures.is_empty() {
        let mut sec = String::from("## Plots\n\n");
        for (p, caption) in &figures {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            sec.push_str(&format!("{caption}:\n\n![{caption}]({name})\n\n"));
        }
        let at = md
            .find("## Vertical line 1 m from the centre line")
            .unwrap_or(md.len());
        md.insert_str(at, &sec);
        plots.extend(figures.into_iter().map(|(p, _)| p));
    }
    if let Some(rows) = &track {
        md.push_str(&super::report_track::markdown(rows));
    }
    if sum.coupling.is_some() {
        put("coupling.csv", &super::strong::csv(r))?;
        md.push_str(&super::strong::markdown(r));
    }
    put("report.md", &md)?;
    files.extend(plots);
    Ok(files)
}

fn report_md(r: &FeResults, a: Option<&RollingResults>, title: &str) -> String {
    let mut m = String::new();
    let _ = writeln!(
        m,
        "# {}: FE rolling-noise chain\n",
        railnoise_core::fmt::escape_markdown(title)
    );
    let unresolved: Vec<String> = r
        .bands
        .iter()
        .filter(|b| !b.resolved)
        .map(|b| format!("{}", b.band_hz))
        .collect();
    if r.radiation == "2.5d" {
        m.push_str(&super::radiation::report_section(r));
    } else {
        let _ = writeln!(
            m,
            "Air: quarter cylinder of radius {} m about the track centre line (the seed: 4.25 m), \
             two fastener spans long with rigid ends, infinite elements of order {} on the arc, P2 \
             tetrahedra; half model (y = 0 symmetric). Band levels are the levels at each band's \
             centre frequency.\n",
            r.radius_m, r.ie_order
        );
    }
    if unresolved.is_empty() {
        let _ = writeln!(
            m,
            "Every band is resolved (expected error ≤ {}).\n",
            accuracy::RESOLVED_ERROR
        );
    } else {
        let _ = writeln!(
            m,
            "**Not resolved on this machine's budget** (expected error above {}, i.e. more than \
             about 1 dB; fewer than about 3 P2 elements per wavelength): {} Hz. Their levels are \
             computed and included, but they are not accurate; see the table below.{}\n",
            accuracy::RESOLVED_ERROR,
            unresolved.join(", "),
            if r.radiation == "2.5d" {
                ""
            } else {
                " For these bands run `railnoise run --model fe --radiation 2.5d`: the rail and \
                 slab by 2.5D and the wheel by axisymmetric radiation, 8 P2 elements per \
                 wavelength in every band to 5 kHz in about 2 minutes on two cores (without the \
                 wheel–rail acoustic interaction only the 3-D air has)."
            }
        );
    }
    // headline
    let _ = writeln!(m, "## Headline, beside the seed (untuned)\n");
    let _ = writeln!(
        m,
        "| quantity | seed | FE chain | analytic path |\n|---|---|---|---|"
    );
    let an_shares = a.map(|a| {
        let rec: Vec<_> = a
            .receivers
            .iter()
            .map(|x| (&x.rail, &x.wheel, &x.slab))
            .collect();
        shares_of(&rec, &a.bands_hz)
    });
    for (k, (name, seed)) in [("rail", "73–74 %"), ("wheel", "25–26 %"), ("slab", "0.1 %")]
        .iter()
        .enumerate()
    {
        let ours = [r.shares.rail, r.shares.wheel, r.shares.slab][k];
        let _ = writeln!(
            m,
            "| {name} share of rolling energy | {seed} | {:.1} % | {} |",
            100.0 * ours,
            an_shares.map_or(String::new(), |s| format!("{:.1} %", 100.0 * s[k]))
        );
    }
    let vline: Vec<&super::FeReceiver> = r
        .receivers
        .iter()
        .filter(|x| x.set == "vertical-1m")
        .collect();
    if let (Some(max), Some(min)) = (
        vline.iter().max_by(|p, q| {
            p.total
                .overall_dba
                .partial_cmp(&q.total.overall_dba)
                .unwrap_or(std::cmp::Ordering::Equal)
        }),
        vline.iter().min_by(|p, q| {
            p.total
                .overall_dba
                .partial_cmp(&q.total.overall_dba)
                .unwrap_or(std::cmp::Ordering::Equal)
        }),
    ) {
        let _ = writeln!(
            m,
            "| V1–V9 maximum | 128.05 dB(A) at 0.502 m | {:.2} dB(A) at {} m | |",
            max.total.overall_dba.unwrap_or(f64::NAN),
            max.z
        );
        let _ = writeln!(
            m,
            "| V1–V9 minimum | 114.25 dB(A) at 0.2 m | {:.2} dB(A) at {} m | |",
            min.total.overall_dba.unwrap_or(f64::NAN),
            min.z
        );
    }
    let _ = writeln!(m);
    // V1–V9 side by side
    let _ = writeln!(
        m,
        "## Vertical line 1 m from the centre line, overall dB(A)\n"
    );
    let _ = writeln!(m, "| height m | FE total | FE rail | FE wheel | FE slab | analytic total |\n|---|---|---|---|---|---|");
    for x in &vline {
        let an = a.and_then(|a| {
            a.receivers
                .iter()
                .find(|y| y.set == x.set && y.name == x.name)
        });
        let _ = writeln!(
            m,
            "| {} | {:.1} | {:.1} | {:.1} | {:.1} | {} |",
            x.z,
            x.total.overall_dba.unwrap_or(f64::NAN),
            x.rail.overall_dba.unwrap_or(f64::NAN),
            x.wheel.overall_dba.unwrap_or(f64::NAN),
            x.slab.overall_dba.unwrap_or(f64::NAN),
            an.and_then(|y| y.total.overall_dba)
                .map_or(String::new(), |v| format!("{v:.1}"))
        );
    }
    m.push_str(&lateral_section(r, a));
    // directivity
    let arc: Vec<&super::FeReceiver> = r.receivers.iter().filter(|x| x.set == "arc-2.5m").collect();
    if !arc.is_empty() {
        let cols: Vec<usize> = [1000.0, 2000.0, 4000.0, 5000.0]
            .iter()
            .filter_map(|f| r.bands_hz.iter().position(|b| b == f))
            .collect();
        let _ = writeln!(m, "\n## Directivity on the 2.5 m arc (total, dB)\n");
        let mut h = String::from("| receiver |");
        let mut sep = String::from("|---|");
        for &c in &cols {
            let _ = write!(h, " {} Hz |", r.bands_hz[c]);
            sep.push_str("---|");
        }
        let _ = writeln!(m, "{h}\n{sep}");
        for x in &arc {
            let mut row = format!("| {} |", railnoise_core::fmt::escape_markdown(&x.name));
            for &c in &cols {
                let _ = write!(row, " {:.1} |", x.total.levels_db[c]);
            }
            let _ = writeln!(m, "{row}");
        }
        m.push_str(&directivity_beside_seed(r, &arc, &cols));
    }
    m.push_str(&kirchhoff_section(r));
    // force and velocities side by side
    let _ = writeln!(
        m,
        "\n## Force and vibration: FE chain beside the analytic path\n"
    );
    let _ = writeln!(
        m,
        "| band Hz | force FE dB re 1 N | force analytic | wheel v FE dB re 1e-9 m/s | wheel v analytic | rail v FE | rail v analytic | slab v FE | slab v analytic |\n|---|---|---|---|---|---|---|---|---|"
    );
    let db = |ms: f64| 10.0 * (ms / 1e-18).log10();
    for (i, b) in r.bands.iter().enumerate() {
        let an = |k: usize| {
            a.and_then(|a| a.response.get(k))
                .and_then(|s| s.levels_db.get(i))
                .map_or(String::new(), |v| format!("{v:.1}"))
        };
        let _ = writeln!(
            m,
            "| {} | {:.1} | {} | {:.1} | {} | {:.1} | {} | {:.1} | {} |",
            b.band_hz,
            20.0 * b.force_rms.log10(),
            an(0),
            db(b.mean_square_velocity[0]),
            an(1),
            db(b.mean_square_velocity[1]),
            an(2),
            db(b.mean_square_velocity[2]),
            an(3),
        );
    }
    let _ = writeln!(
        m,
        "\nFE velocities are surface-averaged normal velocities of the whole radiating surface \
         (wheel; rail and slab over the length of the finite model, `slab_track.spans` spans, \
         for either track model); the analytic ones are the analytic model's own (see its \
         manual)."
    );
    // per band accuracy and cost
    let _ = writeln!(m, "\n## Per band: mesh, expected accuracy, cost\n");
    let _ = writeln!(
        m,
        "| band Hz | level | DOFs | el./λ (largest) | el./λ (near) | expected error | resolved | factorise s | solve s | peak MB | transfer ratio rail/wheel/slab |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for b in &r.bands {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {:.2} | {:.2} | {:.2e} | {} | {:.2} | {:.2} | {:.0} | {:.2}/{:.2}/{:.2} |",
            b.band_hz,
            b.level,
            b.dofs,
            b.elements_per_wavelength,
            b.elements_per_wavelength_near,
            b.expected_rel_error,
            if b.resolved { "yes" } else { "**no**" },
            b.factorise_s,
            b.solve_s,
            b.peak_memory_mb,
            b.transfer_ratio[0],
            b.transfer_ratio[1],
            b.transfer_ratio[2],
        );
    }
    let _ = writeln!(
        m,
        "\nExpected error: the measured P2 + infinite-element error on the pulsating sphere at \
         the same elements per wavelength (a lower bound: the chain's air is many more \
         wavelengths across). Transfer ratio: ∮|v_n|² dS on the air's surface over the structure's \
         own on the same stretch of track (1 = faithful transfer); the volume velocity ∫v_n dS of \
         each face set is conserved by the transfer to round-off of ∫|v_n| dS \
         (`volume_velocity_defect_*` in `acoustic_bands.csv`)."
    );
    m
}

pub use super::report_plots::SEED_LATERAL_DBA;

fn lateral_section(r: &FeResults, a: Option<&RollingResults>) -> String {
    let mut m = String::new();
    let _ = writeln!(m, "\n## Lateral line at rail-top height, overall dB(A)\n");
    let _ = writeln!(
        m,
        "| distance m | seed (Fig. 12) | FE total | analytic total |\n|---|---|---|---|"
    );
    let lat: Vec<&super::FeReceiver> = r
        .receivers
        .iter()
        .filter(|x| x.set == "lateral-rail-top")
        .collect();
    let an_level = |x: &super::FeReceiver| {
        a.and_then(|a| {
            a.receivers
                .iter()
                .find(|y| y.set == x.set && y.name == x.name)
        })
        .and_then(|y| y.total.overall_dba)
    };
    for x in &lat {
        let seed = SEED_LATERAL_DBA
            .iter()
            .find(|(d, _)| (d - x.y).abs() < 1e-9)
            .map_or(String::new(), |(_, l)| format!("{l:.0}"));
        let _ = writeln!(
            m,
            "| {} | {seed} | {:.1} | {} |",
            x.y,
            x.total.overall_dba.unwrap_or(f64::NAN),
            an_level(x).map_or(String::new(), |v| format!("{v:.1}"))
        );
    }
    // the decay between the seed's two stated distances, per doubling of distance
    let at = |d: f64| lat.iter().find(|x| (x.y - d).abs() < 1e-9);
    let [(d1, l1), (d2, l2)] = SEED_LATERAL_DBA;
    if let (Some(p1), Some(p2)) = (at(d1), at(d2)) {
        let doublings = (d2 / d1).log2();
        let per = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => format!(
                "{:.1} dB ({:.1} dB per doubling)",
                a - b,
                (a - b) / doublings
            ),
            _ => String::new(),
        };
        let _ = writeln!(
            m,
            "\nDecay from {d1} m to {d2} m: the seed {} ; FE {} ; analytic {}. Untuned. The \
             FE air has rigid ends two spans apart (the source imaged every 1.3 m along the \
             track, a line-like source): far from the track it spreads cylindrically \
             (3 dB per doubling), where a point-like source gives 6.",
            per(Some(l1), Some(l2)),
            per(p1.total.overall_dba, p2.total.overall_dba),
            per(an_level(p1), an_level(p2)),
        );
    }
    m
}

/// The seed's statements on the 2.5 m arc (§4.4, Fig. 16–17), per band.
fn seed_directivity(band_hz: f64) -> &'static str {
    if band_hz <= 1000.0 {
        "nearly uniform (\"fluctuates around the cylindrical surface\"; the rail's level changes little)"
    } else if band_hz < 5000.0 {
        "lobes at 15–20° (20–30° in the abstract) and 70–90°; rail 15–20°, 70–80°, 85–90°; wheel and slab 20° and 75°"
    } else {
        "rail mainly vertical (90°); total 20–30° and 70–90°"
    }
}

/// Angles (deg) of the local maxima of `levels` over `angles` (ends count against their one
/// neighbour).
fn lobes(angles: &[f64], levels: &[f64]) -> Vec<f64> {
    let n = levels.len();
    (0..n)
        .filter(|&i| {
            let l = levels[i];
            let left = i == 0 || l > levels[i - 1];
            let right = i + 1 == n || l > levels[i + 1];
            n > 1 && left && right
        })
        .map(|i| angles[i])
        .collect()
}

fn directivity_beside_seed(r: &FeResults, arc: &[&super::FeReceiver], cols: &[usize]) -> String {
    let mut m = String::new();
    let _ = writeln!(
        m,
        "\n### Directivity beside the seed (untuned)\n\nAngles from the horizontal (+y) on the \
         arc about the rail-top centre line, 90° straight up. Lobes: local maxima of our level \
         over the arc; spread: highest minus lowest level.\n\n\
         | band Hz | the seed | FE total: lobes ° | FE total: spread dB | FE rail: lobes ° |\n|---|---|---|---|---|"
    );
    let angles: Vec<f64> = arc
        .iter()
        .map(|x| x.z.atan2(x.y).to_degrees().round())
        .collect();
    for &c in cols {
        let col = |f: &dyn Fn(&super::FeReceiver) -> f64| -> Vec<f64> {
            arc.iter().map(|x| f(x)).collect()
        };
        let tot = col(&|x| x.total.levels_db.get(c).copied().unwrap_or(f64::NAN));
        let rail = col(&|x| x.rail.levels_db.get(c).copied().unwrap_or(f64::NAN));
        let fmt = |v: Vec<f64>| {
            v.iter()
                .map(|a| format!("{a:.0}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (hi, lo) = tot
            .iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(h, l), &v| {
                (h.max(v), l.min(v))
            });
        let _ = writeln!(
            m,
            "| {} | {} | {} | {:.1} | {} |",
            r.bands_hz[c],
            seed_directivity(r.bands_hz[c]),
            fmt(lobes(&angles, &tot)),
            hi - lo,
            fmt(lobes(&angles, &rail)),
        );
    }
    m
}

fn kirchhoff_section(r: &FeResults) -> String {
    let mut m = String::new();
    let chosen: Vec<usize> = r
        .bands
        .iter()
        .find(|b| !b.checks.kirchhoff.is_empty())
        .map(|b| b.checks.kirchhoff.iter().map(|k| k.receiver).collect())
        .unwrap_or_default();
    if chosen.is_empty() {
        return m;
    }
    let skipped: Vec<String> = r
        .bands
        .iter()
        .filter(|b| b.checks.kirchhoff.is_empty())
        .map(|b| b.band_hz.to_string())
        .collect();
    let db = |p: super::Phasor| 20.0 * (complex(p).norm() / 2e-5).log10();
    let _ = writeln!(
        m,
        "\n## Beyond the arc: infinite elements against Kirchhoff–Helmholtz (eq. 7)\n\n\
         Total (rail + wheel + slab) band level, dB re 20 µPa, unweighted, from the \
         Astley–Leis infinite elements and from the Kirchhoff–Helmholtz integral over the arc \
         with the Green function of the rigid-ended duct (ground and symmetry plane \
         included). The infinite elements expand every axial mode in the free wavenumber k; \
         mode m travels radially with k_m < k, so far from the arc the two part. First three \
         receivers:\n"
    );
    let show: Vec<usize> = chosen.iter().copied().take(3).collect();
    let mut h = String::from("| band Hz |");
    let mut sep = String::from("|---|");
    for &i in &show {
        let name = r
            .receivers
            .get(i)
            .map_or(String::new(), |x| format!("{} {}", x.set, x.name));
        let name = railnoise_core::fmt::escape_markdown(&name);
        let _ = write!(h, " {name}: IE | KH | KH − IE |");
        sep.push_str("---|---|---|");
    }
    let _ = write!(
        h,
        " largest abs(KH − IE) of {} receivers | KH s |",
        chosen.len()
    );
    sep.push_str("---|---|");
    let _ = writeln!(m, "{h}\n{sep}");
    for b in &r.bands {
        if b.checks.kirchhoff.is_empty() {
            continue;
        }
        let mut row = format!("| {} |", b.band_hz);
        for &i in &show {
            match b.checks.kirchhoff.iter().find(|k| k.receiver == i) {
                Some(k) => {
                    let (ie, kh) = (db(k.infinite_elements), db(k.kirchhoff));
                    let _ = write!(row, " {ie:.1} | {kh:.1} | {:+.2} |", kh - ie);
                }
                None => row.push_str(" | | |"),
            }
        }
        let worst = b
            .checks
            .kirchhoff
            .iter()
            .map(|k| {
                let d = db(k.kirchhoff) - db(k.infinite_elements);
                (d, k.receiver)
            })
            .max_by(|p, q| p.0.abs().total_cmp(&q.0.abs()));
        if let Some((d, i)) = worst {
            let name = r.receivers.get(i).map_or("", |x| x.name.as_str());
            let _ = write!(
                row,
                " {d:+.2} dB at {} |",
                railnoise_core::fmt::escape_markdown(name)
            );
        }
        let _ = write!(row, " {:.1} |", b.checks.kirchhoff_s);
        let _ = writeln!(m, "{row}");
    }
    if !skipped.is_empty() {
        let _ = writeln!(
            m,
            "\nNot evaluated (arc samples × modes × receivers above the chain's budget \
             `KIRCHHOFF_MAX_WORK`): {} Hz.",
            skipped.join(", ")
        );
    }
    m
}

#[cfg(test)]
mod tests {
    use super::{lobes, seed_directivity};

    #[test]
    fn lobes_are_the_local_maxima_of_the_arc_levels() {
        let angles = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0];
        assert_eq!(
            lobes(&angles, &[60.0, 62.0, 61.0, 63.0, 64.0, 63.5]),
            vec![10.0, 40.0]
        );
        // an end above its neighbour is a lobe; a flat stretch is none
        assert_eq!(lobes(&angles[..3], &[70.0, 65.0, 66.0]), vec![0.0, 20.0]);
        assert!(lobes(&angles[..3], &[1.0, 1.0, 1.0]).is_empty());
        assert!(lobes(&angles[..1], &[1.0]).is_empty());
    }

    #[test]
    fn the_seed_directivity_text_follows_its_bands() {
        assert!(seed_directivity(1000.0).contains("uniform"));
        assert!(seed_directivity(2000.0).contains("70–90°"));
        assert!(seed_directivity(5000.0).contains("vertical"));
    }
}
