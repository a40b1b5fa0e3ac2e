//! The seed's field validation at 225 km/h (seed §2.2, CR400BF on CRTS III slab track):
//! axle-box vibration (Fig. 5) and near-field noise over 200–4000 Hz (Fig. 6), measured / seed /
//! railnoise side by side, and the rolling sound-power shares of the components (§4.3.2) for
//! the FE-derived and the illustrative wheel modal sets.
//!
//! `cargo xtask validate --only seed` writes `seed_validation.csv`, `seed_component_shares.csv`
//! and the report section. The near-field rows come from both paths: the analytic (TWINS-style)
//! path and the FE chain with the reduced radiation (`railnoise run --model fe --radiation 2.5d`
//! at 225 km/h, 200–4000 Hz: FE receptances, force, FE surface vibration, 2.5D track and
//! axisymmetric wheel radiation). The FE chain's shares come from the same path on the seed
//! scenario at 350 km/h, 100–5000 Hz (the whole `--radiation 2.5d` run, a few minutes), and the
//! aerodynamic rows (seed §4.3) from the full chain's aero stage at 350 km/h summed with it.

use super::{Comparison, Section, Table};
use railnoise::axle_box::{
    axle_box_vibration, AxleBoxOptions, AxleBoxResult, SEED_MEASURED_DB, SEED_PEAK_HZ,
    SEED_SIMULATED_DB,
};
use railnoise::pipeline::{RollingResults, Writer};
use railnoise::stages::run_rolling;
use railnoise::Scenario;
use railnoise_rolling::{TrackIrregularity, WheelModalSet};

/// Seed §2.2: near-field total SPL over 200–4000 Hz, measured and simulated, dB re 20 µPa.
const NEAR_FIELD_MEASURED_DB: f64 = 119.5;
const NEAR_FIELD_SIMULATED_DB: f64 = 115.3;
/// Seed §2.2: the total noise spectrum peaks at these bands, Hz.
const NEAR_FIELD_PEAKS_HZ: [f64; 2] = [800.0, 1600.0];
/// Seed §4.3.2: rail, wheel, slab shares of the rolling sound power, % (mid of the ranges).
const SEED_SHARES: [f64; 3] = [73.5, 25.5, 0.1];

fn axle_box(irregularity: Option<TrackIrregularity>) -> Result<AxleBoxResult, String> {
    let opts = AxleBoxOptions {
        irregularity,
        ..AxleBoxOptions::default()
    };
    axle_box_vibration(
        &Scenario::seed(),
        std::path::Path::new("."),
        &opts,
        |_, _| {},
    )
    .map_err(|e| e.to_string())
}

fn rolling(s: &Scenario) -> Result<RollingResults, String> {
    let mut w = Writer::new(None).map_err(|e| e.to_string())?;
    run_rolling(s, std::path::Path::new("."), &mut w).map_err(|e| e.to_string())
}

/// The FE chain with the reduced radiation on `s` (rolling noise only; no store).
fn fe_reduced(s: &Scenario) -> Result<railnoise::fe_chain::FeResults, String> {
    railnoise::fe_chain::radiation::run_reduced(
        s,
        std::path::Path::new("."),
        None,
        &railnoise::fe_chain::radiation::ReducedOptions::default(),
        &|_| {},
    )
    .map_err(|e| e.to_string())
}

/// The two highest local maxima of a band spectrum, as "f1; f2" (Hz).
fn peaks(bands_hz: &[f64], levels_db: &[f64]) -> String {
    let mut p: Vec<(f64, f64)> = (1..levels_db.len().saturating_sub(1))
        .filter(|&i| levels_db[i] > levels_db[i - 1] && levels_db[i] > levels_db[i + 1])
        .map(|i| (bands_hz[i], levels_db[i]))
        .collect();
    p.sort_by(|a, b| b.1.total_cmp(&a.1));
    p.iter()
        .take(2)
        .map(|p| format!("{}", p.0))
        .collect::<Vec<_>>()
        .join("; ")
}

fn f1(x: f64) -> String {
    format!("{x:.1}")
}

/// Rail, wheel, slab shares (%) of the A-weighted rolling sound power.
fn shares(r: &RollingResults) -> [f64; 3] {
    let e: Vec<f64> = r.sound_power[..3]
        .iter()
        .map(|x| 10f64.powf(x.overall_dba.unwrap_or(f64::NAN) / 10.0))
        .collect();
    let sum: f64 = e.iter().sum();
    [100.0 * e[0] / sum, 100.0 * e[1] / sum, 100.0 * e[2] / sum]
}

pub fn sections() -> Result<Vec<Section>, String> {
    // Axle box: the default (German low disturbance) and the two sensitivity cases.
    let low = axle_box(Some(TrackIrregularity::GermanLowDisturbance))?;
    let high = axle_box(Some(TrackIrregularity::GermanHighDisturbance))?;
    let iso = axle_box(None)?;

    // Near field at 225 km/h: the seed scenario at the field speed, receiver V5 (1 m from the
    // centre line, axle height 0.502 m), rolling only, bands 200–4000 Hz.
    let mut s = Scenario::seed();
    s.operation.speed_kmh = 225.0;
    s.les.inlet_speed_kmh = 225.0;
    s.bands.from_hz = 200.0;
    s.bands.to_hz = 4000.0;
    let near = rolling(&s)?;
    let v5 = near
        .receivers
        .iter()
        .find(|r| r.set == "vertical-1m" && r.name == "V5")
        .ok_or("no receiver vertical-1m V5")?;
    let total = &v5.total;
    let peak_text = peaks(&near.bands_hz, &total.levels_db);

    // The same receiver from the FE chain (reduced radiation), same scenario.
    let fe_near = fe_reduced(&s)?;
    let fe_v5 = fe_near
        .receivers
        .iter()
        .find(|r| r.set == "vertical-1m" && r.name == "V5")
        .ok_or("FE chain: no receiver vertical-1m V5")?;
    let fe_total = &fe_v5.total;
    let fe_peak_text = peaks(&fe_near.bands_hz, &fe_total.levels_db);
    let fe_unresolved: Vec<String> = fe_near
        .bands
        .iter()
        .filter(|b| !b.resolved)
        .map(|b| format!("{}", b.band_hz))
        .collect();
    // The FE chain's shares at the seed's 350 km/h, 100–5000 Hz (the seed's §4.3.2 case).
    let fe_seed = fe_reduced(&Scenario::seed())?;

    let peaks_seed = NEAR_FIELD_PEAKS_HZ.map(|f| f.to_string()).join("; ");
    let headers = [
        "quantity",
        "measured",
        "seed_simulated",
        "railnoise",
        "railnoise_iso3095_only",
        "railnoise_high_disturbance",
        "unit",
        "railnoise_path",
    ];
    let rows = vec![
        vec![
            "axle-box acceleration 20–5000 Hz".into(),
            f1(SEED_MEASURED_DB),
            f1(SEED_SIMULATED_DB),
            f1(low.overall_db),
            f1(iso.overall_db),
            f1(high.overall_db),
            "dB re 1e-6 m/s²".into(),
            "analytic (rigid axle)".into(),
        ],
        vec![
            "axle-box acceleration ≥ 100 Hz".into(),
            "—".into(),
            "—".into(),
            f1(low.overall_from_100hz_db),
            f1(iso.overall_from_100hz_db),
            f1(high.overall_from_100hz_db),
            "dB re 1e-6 m/s²".into(),
            "analytic (rigid axle)".into(),
        ],
        vec![
            "axle-box main peak".into(),
            format!("{SEED_PEAK_HZ}"),
            format!("{SEED_PEAK_HZ}"),
            format!("{}", low.low_frequency_peak_hz),
            format!("{}", iso.low_frequency_peak_hz),
            format!("{}", high.low_frequency_peak_hz),
            "Hz".into(),
            "analytic (rigid axle)".into(),
        ],
        vec![
            "near-field SPL 200–4000 Hz (y 1 m; z 0.502 m)".into(),
            f1(NEAR_FIELD_MEASURED_DB),
            f1(NEAR_FIELD_SIMULATED_DB),
            f1(total.overall_db),
            f1(total.overall_db),
            f1(total.overall_db),
            "dB re 20 µPa".into(),
            "ANALYTIC; rolling only".into(),
        ],
        vec![
            "near-field spectrum peaks".into(),
            peaks_seed.clone(),
            peaks_seed.clone(),
            peak_text.clone(),
            peak_text.clone(),
            peak_text.clone(),
            "Hz".into(),
            "ANALYTIC; rolling only".into(),
        ],
        vec![
            "near-field SPL 200–4000 Hz (y 1 m; z 0.502 m)".into(),
            f1(NEAR_FIELD_MEASURED_DB),
            f1(NEAR_FIELD_SIMULATED_DB),
            f1(fe_total.overall_db),
            f1(fe_total.overall_db),
            f1(fe_total.overall_db),
            "dB re 20 µPa".into(),
            "FE chain (FE receptances, 2.5D track + axisymmetric wheel radiation); rolling only"
                .into(),
        ],
        vec![
            "near-field spectrum peaks".into(),
            peaks_seed.clone(),
            peaks_seed.clone(),
            fe_peak_text.clone(),
            fe_peak_text.clone(),
            fe_peak_text.clone(),
            "Hz".into(),
            "FE chain (2.5D + axisymmetric); rolling only".into(),
        ],
    ];

    let comparisons = vec![
        Comparison {
            quantity: "axle-box level 20–5000 Hz, German low disturbance (default) vs measured"
                .into(),
            measured: low.overall_db,
            reference: SEED_MEASURED_DB,
            unit: "dB re 1e-6 m/s²".into(),
            source: "seed §2.2, Fig. 5".into(),
            tolerance: None,
        },
        Comparison {
            quantity: "axle-box level 20–5000 Hz, German low disturbance (default) vs seed".into(),
            measured: low.overall_db,
            reference: SEED_SIMULATED_DB,
            unit: "dB re 1e-6 m/s²".into(),
            source: "seed §2.2, Fig. 5".into(),
            tolerance: None,
        },
        Comparison {
            quantity: "near-field SPL 200–4000 Hz (analytic, rolling only) vs measured".into(),
            measured: total.overall_db,
            reference: NEAR_FIELD_MEASURED_DB,
            unit: "dB re 20 µPa".into(),
            source: "seed §2.2, Fig. 6".into(),
            tolerance: None,
        },
        Comparison {
            quantity: "near-field SPL 200–4000 Hz (analytic, rolling only) vs seed".into(),
            measured: total.overall_db,
            reference: NEAR_FIELD_SIMULATED_DB,
            unit: "dB re 20 µPa".into(),
            source: "seed §2.2, Fig. 6".into(),
            tolerance: None,
        },
        Comparison {
            quantity: "near-field SPL 200–4000 Hz (FE chain, 2.5D, rolling only) vs measured"
                .into(),
            measured: fe_total.overall_db,
            reference: NEAR_FIELD_MEASURED_DB,
            unit: "dB re 20 µPa".into(),
            source: "seed §2.2, Fig. 6".into(),
            tolerance: None,
        },
        Comparison {
            quantity: "near-field SPL 200–4000 Hz (FE chain, 2.5D, rolling only) vs seed".into(),
            measured: fe_total.overall_db,
            reference: NEAR_FIELD_SIMULATED_DB,
            unit: "dB re 20 µPa".into(),
            source: "seed §2.2, Fig. 6".into(),
            tolerance: None,
        },
    ];

    // Component shares of the rolling sound power at the seed's 350 km/h, per wheel modal set.
    let mut share_rows = vec![vec![
        "seed (FE, §4.3.2)".to_string(),
        "73–74".into(),
        "25–26".into(),
        "0.1".into(),
    ]];
    let fe_sh = [
        100.0 * fe_seed.shares.rail,
        100.0 * fe_seed.shares.wheel,
        100.0 * fe_seed.shares.slab,
    ];
    share_rows.push(vec![
        "railnoise FE chain (2.5D track + axisymmetric wheel; energy at the receivers)".to_string(),
        format!("{:.1}", fe_sh[0]),
        format!("{:.1}", fe_sh[1]),
        format!("{:.3}", fe_sh[2]),
    ]);
    let mut share_cmp = Vec::new();
    for (k, name) in ["rail", "wheel", "slab"].iter().enumerate() {
        share_cmp.push(Comparison {
            quantity: format!("{name} share of the rolling energy, 350 km/h, FE chain (2.5D)"),
            measured: fe_sh[k],
            reference: SEED_SHARES[k],
            unit: "%".into(),
            source: "seed §4.3.2".into(),
            tolerance: None,
        });
    }
    for set in WheelModalSet::ALL {
        let mut s = Scenario::seed();
        s.rolling.wheel_modal_set = set;
        s.rolling.wheel_modes.clear();
        let sh = shares(&rolling(&s)?);
        share_rows.push(vec![
            format!("railnoise analytic, wheel `{}`", set.name()),
            format!("{:.1}", sh[0]),
            format!("{:.1}", sh[1]),
            format!("{:.2}", sh[2]),
        ]);
        for (k, name) in ["rail", "wheel", "slab"].iter().enumerate() {
            share_cmp.push(Comparison {
                quantity: format!(
                    "{name} share of the rolling sound power, 350 km/h, wheel `{}`",
                    set.name()
                ),
                measured: sh[k],
                reference: SEED_SHARES[k],
                unit: "%".into(),
                source: "seed §4.3.2".into(),
                tolerance: None,
            });
        }
    }

    let text = format!(
        "The seed's field case (§2.2): CR400BF at 225 km/h on CRTS III slab track, sensors near the \
         axle box. Reproduce with `cargo xtask validate --only seed`; the axle-box rows also with \
         `railnoise axle-box [--irregularity german-low-disturbance|german-high-disturbance|none] --json`.\n\n\
         **Roughness of the axle-box rows.** ISO 3095 limit rail + disc-braked wheel (CNOSSOS-EU), \
         analytic contact filter, plus the long-wave vertical track irregularity on the \
         wavelength bands 5 m … 0.316 m (`railnoise_rolling::irregularity`): the German \
         low-disturbance spectrum by default, as a class for a well-kept high-speed line, chosen \
         before comparing (the Chinese ballastless-track spectrum lies ~5 dB below it at λ ≥ 2 m); \
         high disturbance and ISO-only are sensitivity cases. No spectrum is tuned to the \
         measurement: that the high-disturbance case lands on the measured level is not a reason \
         to choose it. The seed does not state its roughness, nor the band range of its \"total \
         vibration level\" (taken as 20–5000 Hz). The seed's own acceptance is |Δ| < 3 dB against \
         measurement: the default is off by {:+.1} dB, ISO-only by {:+.1} dB.\n\n\
         **Near field.** Rolling noise only (the seed's total adds the aerodynamic part, dominant \
         below 300 Hz in its Fig. 6) at receiver V5, 1 m from the centre line at axle height: one \
         row from the **analytic** path (TWINS-style radiation, hemispherical spreading), one \
         from the **FE chain** with the reduced radiation (`railnoise run --model fe --radiation 2.5d` \
         on the seed scenario at 225 km/h, 200–4000 Hz; the 2.5D track section has no wheel in it and \
         the wheel's meridian no rail, see `railnoise::radiation_2p5d`){}. Above 200 Hz at \
         225 km/h the roughness wavelengths are below 0.31 m, where the irregularity is not added.\n\n\
         **Component shares** (A-weighted sound power of one contact, seed scenario at 350 km/h, \
         100–5000 Hz) for the wheel modal sets: `fe-seed` (the default, from the FE wheel's modes, \
         `crates/railnoise-rolling/data/wheel/fe_seed_wheel_modes.csv`) and `illustrative-920mm` (literature pattern); \
         and the FE chain's shares of the rolling sound energy at the receivers (`shares` of \
         `railnoise run --model fe --radiation 2.5d --json` on the seed scenario, 350 km/h, 100–5000 Hz).",
        low.overall_db - SEED_MEASURED_DB,
        iso.overall_db - SEED_MEASURED_DB,
        if fe_unresolved.is_empty() {
            String::new()
        } else {
            format!(
                "; bands below the resolution target: {} Hz",
                fe_unresolved.join(", ")
            )
        },
    );
    let mut comparisons = comparisons;
    comparisons.extend(share_cmp);
    let aero = aero_section(&fe_seed)?;
    Ok(vec![
        Section {
            title: "Seed validation at 225 km/h: axle box, near field, component shares".into(),
            text,
            comparisons,
            tables: vec![
                Table {
                    name: "seed_validation".into(),
                    headers: headers.iter().map(|s| s.to_string()).collect(),
                    rows,
                },
                Table {
                    name: "seed_component_shares".into(),
                    headers: ["case", "rail_%", "wheel_%", "slab_%"]
                        .iter()
                        .map(|s| s.to_string())
                        .collect(),
                    rows: share_rows,
                },
            ],
        },
        aero,
    ])
}

/// Seed §4.3 / Fig. 6, 11, 17: the aerodynamic noise of the full chain at 350 km/h (LES →
/// Lighthill → the image integral, `Scenario::with_full_chain`), summed with the FE rolling
/// noise `fe` (the 2.5D run of the same scenario), beside the seed's figures.
fn aero_section(fe: &railnoise::fe_chain::FeResults) -> Result<Section, String> {
    use railnoise::aero::{
        combine, report, rolling_mean_squares, run_aero, AeroOptions, FeDomains,
    };
    let s = Scenario::seed().with_full_chain();
    let e = |e: railnoise::aero::AeroError| e.to_string();
    let mut domains =
        FeDomains::new(&s, &railnoise::fe_chain::FeOptions::default(), None).map_err(e)?;
    let a = run_aero(&s, &mut domains, None, &AeroOptions::default(), &|_| {}).map_err(e)?;
    let receivers = s.named_receivers();
    let rolling = rolling_mean_squares(fe, receivers.len());
    let rec = combine(&fe.bands_hz, &receivers, &rolling, &a);
    let c = report::seed_comparison(&fe.bands_hz, &rec);
    let share = [100.0 * c.aero_share_range[0], 100.0 * c.aero_share_range[1]];
    let rows = vec![
        vec![
            "aero share of the A-weighted energy, V1–V9".to_string(),
            "13–21".into(),
            format!("{:.1}–{:.1}", share[0], share[1]),
            "%".into(),
        ],
        vec![
            "V1–V9 aero maximum".into(),
            "109.74 at axle height".into(),
            format!("{:.2} at {} m", c.vline_max_dba.0, c.vline_max_dba.1),
            "dB(A)".into(),
        ],
        vec![
            "aero at 0.2 m".into(),
            "105.96".into(),
            format!("{:.2}", c.vline_0p2_dba),
            "dB(A)".into(),
        ],
        vec![
            "aero at 1.2 m".into(),
            "102.33".into(),
            format!("{:.2}", c.vline_1p2_dba),
            "dB(A)".into(),
        ],
        vec![
            "V1–V9 aero spread".into(),
            "7.4".into(),
            format!("{:.2}", c.vline_spread_dba),
            "dB(A)".into(),
        ],
        vec![
            "aero dominates rolling (most of V1–V9)".into(),
            "below 300 Hz".into(),
            c.aero_dominant_bands_hz
                .iter()
                .map(|b| b.to_string())
                .collect::<Vec<_>>()
                .join("; "),
            "Hz".into(),
        ],
        vec![
            "aero directivity maximum, 2.5 m arc".into(),
            "70–90°".into(),
            c.arc_max.clone().unwrap_or_default(),
            "receiver".into(),
        ],
    ];
    let cmp = |q: &str, m: f64, r: f64| Comparison {
        quantity: q.into(),
        measured: m,
        reference: r,
        unit: "dB(A)".into(),
        source: "seed §4.3".into(),
        tolerance: None,
    };
    Ok(Section {
        title: "Seed aerodynamic noise at 350 km/h: the full chain".into(),
        text: format!(
            "The full chain's aero stage (`railnoise run` on the built-in scenario: LES of the \
             wheel–rail box at 350 km/h, {} steps on {} cells, the free stream taken out of T_ij, \
             {} Welch blocks; Lighthill's integral with the slab-top and y = 0 images), summed by \
             energy with the FE rolling noise of the 2.5D run above. Untuned. Bands above the \
             LES cut-off ({:.0} Hz) have no aero level; 100–160 Hz hold one or two bins \
             (flagged `below_record`). Why the FE air is not used for the aero bands, and what is \
             left of the gap near the wheel: `railnoise::aero`'s manual. Reproduce with `cargo \
             xtask validate --only seed` or `railnoise run` (its `report.md`).",
            a.les_steps, a.les_cells, a.blocks, a.cutoff_hz
        ),
        comparisons: vec![
            cmp("V1–V9 aero maximum", c.vline_max_dba.0, 109.74),
            cmp("aero at 0.2 m", c.vline_0p2_dba, 105.96),
            cmp("aero at 1.2 m", c.vline_1p2_dba, 102.33),
            cmp("V1–V9 aero spread", c.vline_spread_dba, 7.4),
        ],
        tables: vec![Table {
            name: "seed_aero".into(),
            headers: ["quantity", "seed", "railnoise", "unit"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            rows,
        }],
    })
}
