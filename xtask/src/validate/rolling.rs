//! Rolling noise (railnoise-rolling through the `railnoise run` pipeline): pass-by levels
//! beside the TSI NOISE limit, the analytic path beside the CNOSSOS-EU emission mode on the
//! same roughness, the wavelength→frequency rules, and closed-form checks of the contact and
//! track models.

use super::{Comparison, Section, Table};
use railnoise::pipeline::{tsi_limit_dba, RollingResults, Writer};
use railnoise::stages::run_rolling;
use railnoise::Scenario;
use railnoise_core::{BandFraction, Receptance};
use railnoise_rolling::track::pinned_pinned_frequency;
use railnoise_rolling::{BandConversion, DiscreteTrack, Elastic, LoadPosition, Support};

fn run_at(speed_kmh: f64, rule: BandConversion) -> Result<(Scenario, RollingResults), String> {
    let mut s = Scenario::seed();
    s.operation.speed_kmh = speed_kmh;
    s.les.inlet_speed_kmh = speed_kmh;
    // The CNOSSOS range, so both paths cover the same bands.
    s.bands.from_hz = 50.0;
    s.bands.to_hz = 10000.0;
    s.bands.fraction = BandFraction::Third;
    s.rolling.band_conversion = rule;
    let mut w = Writer::new(None).map_err(|e| e.to_string())?;
    let r = run_rolling(&s, std::path::Path::new("."), &mut w).map_err(|e| e.to_string())?;
    Ok((s, r))
}

fn f1(x: f64) -> String {
    format!("{x:.1}")
}

pub fn sections() -> Result<Vec<Section>, String> {
    let mut out = Vec::new();

    // 1. Pass-by beside the TSI NOISE limit.
    let mut comparisons = Vec::new();
    let mut rows = Vec::new();
    let mut runs = Vec::new();
    for v in [250.0, 300.0, 350.0] {
        let (_, r) = run_at(v, BandConversion::BandOverlap)?;
        let limit = tsi_limit_dba(v);
        let c = r.cnossos.as_ref().ok_or("no CNOSSOS comparison")?;
        comparisons.push(Comparison {
            quantity: format!("L_pAeq,Tp at {v} km/h (analytic, rolling only) vs TSI limit"),
            measured: r.passby_dba,
            reference: limit,
            unit: "dB(A)".into(),
            source: "TSI NOISE (EU) 1304/2014 as amended: EMU 95 dB(A) at 250 km/h, + 50 lg(v/250)"
                .into(),
            tolerance: None,
        });
        rows.push(vec![
            format!("{v}"),
            f1(r.passby_dba),
            f1(c.passby_dba),
            f1(limit),
            format!("{:+.1}", r.passby_dba - limit),
            format!("{:+.1}", c.passby_dba - limit),
            f1(r.passby[0].overall_dba.unwrap_or(f64::NAN)),
            f1(r.passby[1].overall_dba.unwrap_or(f64::NAN)),
            f1(r.passby[2].overall_dba.unwrap_or(f64::NAN)),
        ]);
        runs.push((v, r));
    }
    out.push(Section {
        title: "Rolling noise: ISO 3095 pass-by beside the TSI NOISE limit".into(),
        text: "The seed scenario (CRH3-like 920 mm wheels, CHN60 rail on CRTS II slab track, 32-axle 200 m \
               train, rail roughness at the EN ISO 3095 / TSI reference limit, disc-braked wheels, analytic \
               contact filter) at 250, 300 and 350 km/h; L_pAeq,Tp at 7.5 m, 1.2 m, 1/3 octaves 50 Hz–10 kHz. \
               The limit is the TSI NOISE pass-by limit for EMUs, 95 dB(A) at 250 km/h, normalised to speed \
               with 50 lg(v/250). Reproduce with `cargo xtask validate` or \
               `railnoise run` with `operation.speed_kmh` and `bands` edited.\n\n\
               **Fit for purpose.** The prediction is rolling noise only: the TSI value also contains \
               aerodynamic and traction noise, which at 300–350 km/h are of the same order, so a rolling \
               level near the limit means the train would not meet it with a ISO 3095-limit rail and \
               disc-braked-wheel roughness. The analytic path is a screening tool: its uncertainty against \
               measurement is that of TWINS-type models, several dB(A) (vertical dynamics only, illustrative \
               wheel modes, analytic radiation efficiencies, no ground effect), so the margins below are \
               indicative, not a certification."
            .into(),
        comparisons,
        tables: vec![Table {
            name: "rolling_passby_tsi".into(),
            headers: [
                "speed_kmh", "analytic_dBA", "cnossos_dBA", "tsi_limit_dBA", "analytic_margin_dB",
                "cnossos_margin_dB", "rail_dBA", "wheel_dBA", "slab_dBA",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            rows,
        }],
    });

    // 2. Analytic vs CNOSSOS-EU on the same roughness.
    let mut comparisons = Vec::new();
    let mut tables = Vec::new();
    for (v, r) in &runs {
        let c = r.cnossos.as_ref().ok_or("no CNOSSOS comparison")?;
        comparisons.push(Comparison {
            quantity: format!("pass-by at {v} km/h, analytic on L_R,TOT vs CNOSSOS-EU"),
            measured: c.analytic_passby_dba,
            reference: c.passby_dba,
            unit: "dB(A)".into(),
            source: "CNOSSOS-EU (EU) 2015/996 + 2021/1226, Tables G-3a monoblock/soft, G-3b 920 mm"
                .into(),
            tolerance: Some(3.0),
        });
        for (name, a, b) in [
            ("track", &c.analytic_track, &c.track),
            ("wheel", &c.analytic_wheel, &c.wheel),
        ] {
            comparisons.push(Comparison {
                quantity: format!("{name} sound power per axle at {v} km/h"),
                measured: a.overall_dba.unwrap_or(f64::NAN),
                reference: b.overall_dba.unwrap_or(f64::NAN),
                unit: "dB(A) re 1 pW".into(),
                source: "CNOSSOS-EU emission L_R,TOT + L_H + 10 lg N_a".into(),
                tolerance: None,
            });
        }
        if (*v - 300.0).abs() < 1e-9 {
            let rows = r
                .bands_hz
                .iter()
                .enumerate()
                .map(|(i, f)| {
                    vec![
                        format!("{f}"),
                        f1(c.roughness.levels_db[i]),
                        f1(c.analytic_track.levels_db[i]),
                        f1(c.track.levels_db[i]),
                        format!(
                            "{:+.1}",
                            c.analytic_track.levels_db[i] - c.track.levels_db[i]
                        ),
                        f1(c.analytic_wheel.levels_db[i]),
                        f1(c.wheel.levels_db[i]),
                        format!(
                            "{:+.1}",
                            c.analytic_wheel.levels_db[i] - c.wheel.levels_db[i]
                        ),
                    ]
                })
                .collect();
            tables.push(Table {
                name: "rolling_analytic_vs_cnossos_300kmh".into(),
                headers: [
                    "band_hz",
                    "L_R_TOT_dB",
                    "analytic_track_dB",
                    "cnossos_track_dB",
                    "track_diff_dB",
                    "analytic_wheel_dB",
                    "cnossos_wheel_dB",
                    "wheel_diff_dB",
                ]
                .iter()
                .map(|s| s.to_string())
                .collect(),
                rows,
            });
        }
    }
    out.push(Section {
        title: "Rolling noise: analytic path vs CNOSSOS-EU emission on the same roughness".into(),
        text: "Both paths are driven by the same CNOSSOS total effective roughness L_R,TOT (rail + wheel + \
               A3 contact filter 50 kN/920 mm), so only the transfer functions differ: the analytic path's \
               sound power per axle (two contacts; track = rail + slab) against Tables G-3a (monoblock \
               sleeper, soft pad — the closest CNOSSOS class to a 60 MN/m fastener; CNOSSOS has no slab-track \
               class on grade) and G-3b (920 mm wheel); the pass-by uses the same line-source spreading for \
               both (CNOSSOS power at the centre line, 0.05 m above the rail head, no directivity). Band table \
               at 300 km/h below.\n\n\
               **Fit for purpose.** Overall A-weighted pass-by levels agree within the 3 dB(A) accepted \
               here for screening. Per band the differences are large: below 250 Hz the analytic track is \
               10–20 dB under the table, since CNOSSOS's ballasted-track transfer contains sleeper and ballast \
               radiation that a slab track on a stiff mortar layer does not have; the analytic wheel \
               shows narrow resonant peaks of its (illustrative) modes and misses the lateral excitation \
               that TWINS, from which the tables derive, includes. So the analytic path is fit to rank \
               design changes of the rail and fastening and to give the order of magnitude of the pass-by, \
               not to replace the tables for wheel-dominated spectra or for noise mapping."
            .into(),
        comparisons,
        tables,
    });

    // 3. Wavelength → frequency rules.
    let (_, a) = run_at(300.0, BandConversion::BandOverlap)?;
    let (_, b) = run_at(300.0, BandConversion::EnergyLogInterpolation)?;
    let (_, c) = run_at(300.0, BandConversion::LevelLinearInterpolation)?;
    // On the CNOSSOS total effective roughness (A3 filter), the setting of the README's remark,
    // and on railnoise's effective roughness (analytic filter, steeper at short wavelengths).
    let cn = |x: &RollingResults| {
        x.cnossos
            .as_ref()
            .map(|c| c.roughness.levels_db.clone())
            .unwrap_or_default()
    };
    let max_diff = |p: &[f64], q: &[f64]| {
        p.iter()
            .zip(q)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let max_band = |x: &RollingResults, y: &RollingResults| max_diff(&cn(x), &cn(y));
    let max_band_analytic = |x: &RollingResults, y: &RollingResults| {
        max_diff(&x.roughness.levels_db, &y.roughness.levels_db)
    };
    out.push(Section {
        title: "Rolling noise: the three wavelength→frequency rules".into(),
        text: "At 300 km/h (v/1000 m/s is not a power of 10^{1/10}, so the bands do not align) the effective \
               roughness per frequency band and the pass-by with railnoise's energy-conserving band overlap \
               and with the NoiseModelling (energy, lg f) and phonometry (dB, linear λ) interpolations, on the \
               CNOSSOS total effective roughness (A3 filter). The reference README states the implementations \
               differ by up to about 1 dB per band and 0.2 dB(A) overall. On base-10 1/3-octave grids the \
               band overlap and NoiseModelling's energy interpolation in lg f are the same formula, \
               (1 − t)E_w + tE_{w+1}: the two are coded independently and agree to rounding, which also shows \
               that NoiseModelling's rule conserves energy. With railnoise's analytic contact filter, which \
               falls steeply at short wavelengths, the phonometry rule departs further (informative row).\n\n\
               **Fit for purpose.** Differences of this size are below the model uncertainty; \
               the band-overlap rule is the default because it conserves roughness energy exactly."
            .into(),
        comparisons: vec![
            Comparison {
                quantity: "max band difference, overlap vs NoiseModelling rule".into(),
                measured: max_band(&a, &b),
                reference: 0.0,
                unit: "dB".into(),
                source: "identity (1 − t)E_w + tE_{w+1} on base-10 thirds".into(),
                tolerance: Some(1e-9),
            },
            Comparison {
                quantity: "max band difference, overlap vs phonometry rule".into(),
                measured: max_band(&a, &c),
                reference: 1.0,
                unit: "dB".into(),
                source: "shared/reference/cnossos/README.md".into(),
                tolerance: Some(1.0),
            },
            Comparison {
                quantity: "max band difference, overlap vs phonometry rule, analytic contact filter".into(),
                measured: max_band_analytic(&a, &c),
                reference: 1.0,
                unit: "dB".into(),
                source: "shared/reference/cnossos/README.md".into(),
                tolerance: None,
            },
            Comparison {
                quantity: "pass-by, overlap minus NoiseModelling rule".into(),
                measured: a.passby_dba - b.passby_dba,
                reference: 0.0,
                unit: "dB(A)".into(),
                source: "README: about 0.2 dB(A)".into(),
                tolerance: Some(0.5),
            },
            Comparison {
                quantity: "pass-by, overlap minus phonometry rule".into(),
                measured: a.passby_dba - c.passby_dba,
                reference: 0.0,
                unit: "dB(A)".into(),
                source: "README: about 0.2 dB(A)".into(),
                tolerance: Some(0.5),
            },
        ],
        tables: vec![],
    });

    // 4. Contact and track closed forms, and the seed's own figures for context.
    let s = Scenario::seed();
    let h = railnoise::pipeline::hertz_contact(&s).map_err(|e| e.to_string())?;
    let rail = railnoise::pipeline::rail_beam(&s);
    let fpp = pinned_pinned_frequency(&rail, s.fastener.spacing);
    let light = railnoise_rolling::RailBeam {
        loss_factor: 0.005,
        ..rail
    };
    let mid = DiscreteTrack::new(
        light,
        Support {
            pad: Elastic {
                stiffness: 6e7,
                damping: 1e3,
                loss_factor: 0.0,
            },
            lower: None,
        },
        s.fastener.spacing,
        100,
        LoadPosition::MidSpan,
    )
    .map_err(|e| e.to_string())?;
    let mut best = (0.0, 0.0);
    let mut f = 0.7 * fpp;
    while f < 1.3 * fpp {
        let a = mid.receptance(f).map_err(|e| e.to_string())?.norm();
        if a > best.1 {
            best = (f, a);
        }
        f *= 1.001;
    }
    let seed = runs
        .iter()
        .find(|(v, _)| (*v - 350.0).abs() < 1e-9)
        .map(|(_, r)| r)
        .ok_or("no 350 km/h run")?;
    let find = |set: &str, name: &str| {
        seed.receivers
            .iter()
            .find(|x| x.set == set && x.name == name)
            .and_then(|x| x.total.overall_dba)
            .unwrap_or(f64::NAN)
    };
    out.push(Section {
        title: "Rolling noise: contact and track closed forms; the seed's figures for context".into(),
        text: format!(
            "Hertz contact of the seed's 70 kN load (wheel R 0.46 m, flat tread, rail crown 0.3 m): semi-axes \
             {:.2} mm (rolling) × {:.2} mm, k_H = {:.3e} N/m (a_c = {:.3e} m/N against the seed's fixed \
             1e-9 m/N). The pinned–pinned peak of the discretely supported Timoshenko rail (mid-span \
             receptance, light damping) against the simply supported Timoshenko span. The seed's own FE \
             results at 350 km/h (its Fig. 11 and 12) are listed for context only: its stationary FE model of \
             one wheel on one rail is not the pass-by; no tolerance is set.",
            h.semi_axis_x * 1e3,
            h.semi_axis_y * 1e3,
            h.stiffness,
            h.receptance()
        ),
        comparisons: vec![
            Comparison {
                quantity: "pinned–pinned peak frequency (discrete Timoshenko, N = 100)".into(),
                measured: best.0,
                reference: fpp,
                unit: "Hz".into(),
                source: "simply supported Timoshenko span, first mode".into(),
                tolerance: Some(0.03 * fpp),
            },
            Comparison {
                quantity: "rolling SPL at 1 m, axle height 0.502 m (analytic, one contact)".into(),
                measured: find("vertical-1m", "V5"),
                reference: 128.05,
                unit: "dB(A)".into(),
                source: "seed §4.2, Fig. 11 (FE)".into(),
                tolerance: None,
            },
            Comparison {
                quantity: "rolling SPL at 1 m, 1.2 m height".into(),
                measured: find("vertical-1m", "V9"),
                reference: 110.08,
                unit: "dB(A)".into(),
                source: "seed §4.2, Fig. 11 (FE)".into(),
                tolerance: None,
            },
            Comparison {
                quantity: "total SPL at 7.5 m, rail-top height".into(),
                measured: find("lateral-rail-top", "L5"),
                reference: 81.0,
                unit: "dB(A)".into(),
                source: "seed §4.2, Fig. 12 (FE)".into(),
                tolerance: None,
            },
            Comparison {
                quantity: "rail share of the rolling sound power".into(),
                measured: {
                    let e: Vec<f64> = seed.sound_power[..3]
                        .iter()
                        .map(|x| 10f64.powf(x.overall_dba.unwrap_or(f64::NAN) / 10.0))
                        .collect();
                    100.0 * e[0] / e.iter().sum::<f64>()
                },
                reference: 73.5,
                unit: "%".into(),
                source: "seed §4.3.2 (73–74 %)".into(),
                tolerance: None,
            },
        ],
        tables: vec![],
    });
    // 5. The analytic contact filter beside the CNOSSOS A3 tables (920 mm wheels).
    let mut rows = Vec::new();
    let mut comparisons = Vec::new();
    let mut s = Scenario::seed();
    let cols = [
        (25e3, "25kN-920mm"),
        (50e3, "50kN-920mm"),
        (100e3, "100kN-920mm"),
    ];
    let mut tables = Vec::new();
    let mut hs = Vec::new();
    for (load, name) in cols {
        s.wheel.static_load = load;
        let h = railnoise::pipeline::hertz_contact(&s).map_err(|e| e.to_string())?;
        let a3 = railnoise_rolling::TableRoughness::cnossos_contact_filter(name)
            .map_err(|e| e.to_string())?;
        hs.push((h, a3));
    }
    let (_, first) = &hs[0];
    for &(w, _) in &first.levels {
        let mut row = vec![format!("{:.1}", 1000.0 * 10f64.powf(w as f64 / 10.0))];
        for (h, a3) in &hs {
            let an = railnoise_rolling::contact::correlated_filter_band_db(w, h.semi_axis_x);
            row.push(f1(an));
            row.push(f1(a3.level_held(w).0));
        }
        rows.push(row);
    }
    for ((h, a3), (load, name)) in hs.iter().zip(cols) {
        // Compare where the filter acts but has not yet reached the A3 floor: 10–50 mm.
        let diffs: Vec<f64> = a3
            .levels
            .iter()
            .filter(|(w, _)| (-20..=-13).contains(w))
            .map(|&(w, l)| {
                railnoise_rolling::contact::correlated_filter_band_db(w, h.semi_axis_x) - l
            })
            .collect();
        let rms = (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64).sqrt();
        comparisons.push(Comparison {
            quantity: format!(
                "analytic − A3, rms over 10–50 mm, {} kN (a = {:.2} mm)",
                load / 1e3,
                h.semi_axis_x * 1e3
            ),
            measured: rms,
            reference: 0.0,
            unit: "dB".into(),
            source: format!("CNOSSOS-EU Table G-2, {name}"),
            tolerance: None,
        });
    }
    tables.push(Table {
        name: "rolling_contact_filter".into(),
        headers: [
            "wavelength_mm",
            "analytic_25kN_dB",
            "a3_25kN_dB",
            "analytic_50kN_dB",
            "a3_50kN_dB",
            "analytic_100kN_dB",
            "a3_100kN_dB",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows,
    });
    out.push(Section {
        title: "Rolling noise: analytic contact filter beside the CNOSSOS A3 tables".into(),
        text: "The analytic filter |2J₁(ka)/(ka)|² (roughness fully correlated across the patch, averaged \
               over each wavelength band) with the Hertz semi-axis a along the rail for a 920 mm wheel on a \
               0.3 m rail crown, beside Table G-2. The band averaging smooths the zeros of J₁ but leaves its \
               side lobes (the non-monotonic steps below 10 mm).\n\n**Fit for purpose.** A3 starts to act at \
               about 1.5–2 times longer wavelengths than the correlated filter of the Hertz patch, so at \
               10–50 mm the analytic filter attenuates 3–6 dB less (rms difference below); below about 5 mm \
               it keeps falling while A3 levels off near −25…−30 dB (A3 allows for roughness partly \
               uncorrelated across the contact width). At 300 km/h these wavelengths are the bands above \
               about 1.6 kHz, where the two filters move the effective roughness by several dB: use the A3 \
               tables (`rolling.contact_filter = \"50kN-920mm\"`, …) for CNOSSOS-consistent results and \
               the analytic filter for trends with load and wheel size.".into(),
        comparisons,
        tables,
    });
    Ok(out)
}
