//! Structure (railnoise-structure, through `railnoise::axle_box`): the seed's axle-box
//! vibration at 225 km/h beside its measured and simulated levels and its 40 Hz peak, with the
//! analytic and the FE receptances; solid-beam eigenfrequencies beside Timoshenko theory.

use super::{Comparison, Section, Table};
use railnoise::axle_box::{
    axle_box_vibration, AxleBoxModel, AxleBoxOptions, AxleBoxResult, SEED_MEASURED_DB,
    SEED_PEAK_HZ, SEED_SIMULATED_DB,
};
use railnoise::Scenario;
use railnoise_structure::beam::verify_beam;
use railnoise_structure::BeamSupport;

fn axle_box(model: AxleBoxModel) -> Result<AxleBoxResult, String> {
    let opts = AxleBoxOptions {
        model,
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

pub fn sections() -> Result<Vec<Section>, String> {
    let analytic = axle_box(AxleBoxModel::Analytic)?;
    let fe = axle_box(AxleBoxModel::FiniteElement {
        wheel_h: None,
        rail_h: None,
        per_band: 3,
    })?;
    let mut comparisons = Vec::new();
    for r in [&analytic, &fe] {
        let what = if r.model == "fe" {
            format!(
                "FE wheel + FE slab track, {} + {} DOFs",
                r.dofs[0], r.dofs[1]
            )
        } else {
            "analytic track, rigid unsprung mass".to_string()
        };
        comparisons.push(Comparison {
            quantity: format!(
                "axle-box vibration level 20 Hz–5 kHz, 225 km/h ({what}) vs measured"
            ),
            measured: r.overall_db,
            reference: SEED_MEASURED_DB,
            unit: "dB re 1e-6 m/s²".into(),
            source: "seed §2.3, Fig. 5: CR400BF on CRTS III, measured".into(),
            tolerance: None,
        });
        comparisons.push(Comparison {
            quantity: format!(
                "axle-box vibration level, 225 km/h ({what}) vs the seed's simulation"
            ),
            measured: r.overall_db,
            reference: SEED_SIMULATED_DB,
            unit: "dB re 1e-6 m/s²".into(),
            source: "seed §2.3, Fig. 5: simulated".into(),
            tolerance: None,
        });
        comparisons.push(Comparison {
            quantity: format!("axle-box spectrum: main peak below 200 Hz ({what})"),
            measured: r.low_frequency_peak_hz,
            reference: SEED_PEAK_HZ,
            unit: "Hz (1/3-octave centre)".into(),
            source: "seed §2.3: resonance peak at 40 Hz".into(),
            // one 1/3-octave band either side
            tolerance: Some(0.26 * SEED_PEAK_HZ),
        });
    }
    let rows = analytic
        .bands
        .iter()
        .zip(&fe.bands)
        .map(|(a, f)| {
            vec![
                format!("{}", a.nominal_hz),
                format!("{:.1}", a.roughness_db),
                format!("{:.1}", a.force_db),
                format!("{:.1}", a.acceleration_db),
                format!("{:.1}", f.force_db),
                format!("{:.1}", f.acceleration_db),
            ]
        })
        .collect();
    let axle_section = Section {
        title: "Structure: axle-box vibration at 225 km/h (seed §2.3)".into(),
        text: format!(
            "The seed scenario's combined roughness (CNOSSOS rail `iso3095-limit` + wheel \
             `disc-braked`, plus the German low-disturbance track irregularity on 5 m … 0.316 m, \
             contact filter, f = v/λ at 225 km/h) drives p = R/(a_w + a_r + a_c); \
             the axle box follows the axle, A = −ω² H_axle p, averaged over 3 frequencies per \
             1/3-octave band for the FE model. Levels are dB re 1e-6 m/s², summed over 20 Hz–5 kHz \
             (the seed does not state its range). The sensitivity cases (ISO-only, high \
             disturbance) are in `--only seed`. The seed's measured spectrum is \
             that of a CR400BF on CRTS III track with its own (unpublished) roughness, so the \
             overall level is informative only; the 40 Hz peak is the P2 resonance of the unsprung \
             mass on the track stiffness, which both models reproduce (tolerance one band either \
             side). Overall: analytic {:.1} dB, FE {:.1} dB, against 152.7 dB measured and 149.8 dB \
             simulated. The analytic model's rigid axle sees A = p/M at every frequency; the FE \
             wheel's bore moves with the web's modes, so above ~300 Hz its axle box vibrates more.",
            analytic.overall_db, fe.overall_db
        ),
        comparisons,
        tables: vec![Table {
            name: "structure_axle_box_225".into(),
            headers: [
                "band_hz",
                "roughness_db",
                "analytic_force_db_re_1N",
                "analytic_accel_db",
                "fe_force_db_re_1N",
                "fe_accel_db",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            rows,
        }],
    };

    // Solid hex20 beam against Timoshenko theory (the 1 % criterion).
    let mut comparisons = Vec::new();
    let mut rows = Vec::new();
    for (support, name) in [
        (BeamSupport::FreeFree, "free–free"),
        (BeamSupport::Cantilever, "cantilever"),
        (BeamSupport::PinnedPinned, "pinned–pinned"),
    ] {
        let v = verify_beam(support, 3, 40).map_err(|e| e.to_string())?;
        for (i, m) in v.modes.iter().enumerate() {
            comparisons.push(Comparison {
                quantity: format!(
                    "{name} beam bending mode {} (hex20, {} DOFs)",
                    i + 1,
                    v.dofs
                ),
                measured: m.fe_hz,
                reference: m.theory_hz,
                unit: "Hz".into(),
                source: "Timoshenko frequency equation, Cowper κ for a rectangle".into(),
                tolerance: Some(0.01 * m.theory_hz),
            });
            rows.push(vec![
                name.to_string(),
                format!("{}", i + 1),
                format!("{:.3}", m.fe_hz),
                format!("{:.3}", m.theory_hz),
                format!("{:+.3}", 100.0 * (m.fe_hz / m.theory_hz - 1.0)),
            ]);
        }
    }
    let beam_section = Section {
        title: "Structure: solid beam against Timoshenko theory".into(),
        text: "1 m × 25 mm × 20 mm steel beam, 40 × 2 × 2 hex20 cells, shift-invert Lanczos; \
               the lowest bending modes in the 20 mm direction against the exact Timoshenko \
               frequency equation (tolerance 1 %)."
            .into(),
        comparisons,
        tables: vec![Table {
            name: "structure_beam_timoshenko".into(),
            headers: ["support", "mode", "fe_hz", "theory_hz", "error_percent"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            rows,
        }],
    };
    Ok(vec![axle_section, beam_section])
}
