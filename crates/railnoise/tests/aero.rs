//! The aero stage (`railnoise::aero`): a tiny wheel–rail LES (10 cm cells, 276 steps)
//! through the accumulator into a small damped box `BandSolver`: band statuses from the
//! cut-off and the record, the energy sum and the shares, the exact ρ² scaling of the
//! Lighthill tensor, the source-region check, and kill/resume giving identical levels.

#[allow(dead_code)]
mod common;

use railnoise::aero::{combine, run_aero, AeroError, AeroOptions, BandDomains, BandStatus};
use railnoise::band_solver::{BandRhs, BandSolver, ReceiverPressures};
use railnoise::fe_chain::FeChainError;
use railnoise::pipeline::PipelineError;
use railnoise::Scenario;
use railnoise_core::{c64, Air, BandFraction, Receiver};
use railnoise_fem::{FeSpace, Par, SparseLu};
use railnoise_helmholtz::model::{fe_space_from_mesh, AcousticModel, ModelSpec};
use railnoise_mesh::generate::{box_mesh, Axis};
use railnoise_mesh::CellType;

/// A rigid box of air with volume absorption (a closed, damped domain: a valid band solver
/// for the chain's bookkeeping, not a radiation problem).
struct BoxDomain {
    model: AcousticModel,
    solver: SparseLu<c64>,
    receivers: Vec<Receiver>,
}

fn fe(e: impl Into<FeChainError>) -> PipelineError {
    PipelineError::from(Box::new(e.into()))
}

impl BoxDomain {
    fn new(x: [f64; 2], y: [f64; 2], z: [f64; 2]) -> BoxDomain {
        let ax = |a: [f64; 2], n| Axis::uniform(a[0], a[1], n).unwrap();
        let mesh = box_mesh(&ax(x, 4), &ax(y, 3), &ax(z, 4), CellType::Hex27, "air").unwrap();
        let space = fe_space_from_mesh(&mesh).unwrap();
        let spec = ModelSpec {
            air: Air::default(),
            absorption_np_per_m: 0.5,
            admittance: vec![],
            infinite: None,
        };
        let model = AcousticModel::new(space, spec).unwrap();
        let solver = model.analysed_solver(Par::Seq).unwrap();
        let receivers = vec![
            Receiver {
                name: "R1".into(),
                x: 0.0,
                y: 1.15,
                z: 0.5,
            },
            Receiver {
                name: "R2".into(),
                x: 0.5,
                y: 0.35,
                z: 0.0,
            },
            Receiver {
                name: "R3".into(),
                x: -0.3,
                y: 1.15,
                z: 1.0,
            },
        ];
        BoxDomain {
            model,
            solver,
            receivers,
        }
    }
}

impl BandSolver for BoxDomain {
    fn receivers(&self) -> &[Receiver] {
        &self.receivers
    }

    fn solve_band(
        &mut self,
        band_hz: f64,
        rhs: &[BandRhs<'_>],
    ) -> Result<Vec<ReceiverPressures>, PipelineError> {
        let sols = self
            .model
            .solve_many(band_hz, rhs, &mut self.solver)
            .map_err(fe)?;
        let mut out = vec![];
        for sol in &sols.solutions {
            let p = self
                .receivers
                .iter()
                .map(|x| self.model.evaluate(sol, [x.x, x.y, x.z]).map_err(fe))
                .collect::<Result<Vec<_>, _>>()?;
            out.push(p);
        }
        Ok(out)
    }

    fn fe_space(&self) -> &FeSpace {
        self.model.space()
    }
}

struct One(BoxDomain, &'static str);

impl BandDomains for One {
    fn domain(&mut self, _band: usize) -> Result<&mut dyn BandSolver, AeroError> {
        Ok(&mut self.0)
    }
    fn key(&self, _band: usize) -> String {
        self.1.into()
    }
    fn receiver_positions(&self) -> Vec<[f64; 3]> {
        self.0.receivers.iter().map(|r| r.position()).collect()
    }
}

fn domains() -> One {
    One(
        BoxDomain::new([-0.8, 0.8], [0.3, 1.2], [-0.3, 1.1]),
        "test box",
    )
}

/// 10 cm LES cells (cut-off U/(4Δx) = 243 Hz), Δt = 0.25 ms, 20 start-up steps, 256 recorded
/// (3 blocks of 128 samples: bins every 31.25 Hz), octave bands 63–500 Hz.
fn tiny() -> Scenario {
    let mut s = Scenario::seed();
    s.les.grid.spacing = 0.1;
    s.les.grid.half_width = 0.3;
    s.les.grid.height = 0.95;
    s.les.dt = 2.5e-4;
    s.les.startup_steps = 20;
    s.les.grid.checkpoint_every = 100;
    s.aero.enabled = true;
    s.aero.recorded_steps = 256;
    s.aero.sample_every = 1;
    s.aero.block_len = 128;
    s.aero.coarsen = 1;
    s.bands.from_hz = 63.0;
    s.bands.to_hz = 500.0;
    s.bands.fraction = BandFraction::Octave;
    s
}

fn quiet(_: railnoise::aero::AeroProgress<'_>) {}

fn mean_squares(r: &railnoise::aero::AeroResults) -> Vec<Vec<f64>> {
    r.bands.iter().map(|b| b.mean_square.clone()).collect()
}

#[test]
fn tiny_les_gives_flagged_bands_an_energy_sum_and_shares_and_scales_with_density_squared() {
    let s = tiny();
    let r = run_aero(&s, &mut domains(), None, &AeroOptions::default(), &quiet).unwrap();
    // derived: f_max = (350/3.6)/(4·0.1) = 243.06 Hz, Δf = 1/(128·2.5e-4) = 31.25 Hz
    assert!(
        (r.cutoff_hz - 350.0 / 3.6 / 0.4).abs() < 1e-9,
        "{}",
        r.cutoff_hz
    );
    assert!((r.bin_spacing_hz - 31.25).abs() < 1e-12);
    assert_eq!(r.blocks, 3);
    let status: Vec<BandStatus> = r.bands.iter().map(|b| b.status).collect();
    assert_eq!(
        status,
        [
            BandStatus::BelowRecord,       // 63: 44–88 Hz, narrower than 2Δf, bin 2
            BandStatus::Resolved,          // 125: 88–177 Hz, bins 3–5
            BandStatus::PartlyAboveCutoff, // 250: 177–354 Hz, bins 6–7 below 243 Hz
            BandStatus::AboveCutoff,       // 500: no bin
        ]
    );
    let bins: Vec<usize> = r.bands.iter().map(|b| b.bins_hz.len()).collect();
    assert_eq!(bins, [1, 3, 2, 0]);
    for b in &r.bands[..3] {
        assert!(
            b.mean_square.iter().all(|m| m.is_finite() && *m > 0.0),
            "{b:?}"
        );
    }
    assert!(r.bands[3].mean_square.is_empty());
    // energy sum with a rolling spectrum, and the shares
    let bands_hz = [63.0, 125.0, 250.0, 500.0];
    let rec: Vec<(String, Receiver)> = domains()
        .0
        .receivers
        .iter()
        .map(|x| ("box".to_string(), x.clone()))
        .collect();
    let rolling = vec![vec![1e-4, 2e-4, 3e-4, 4e-4]; rec.len()];
    let c = combine(&bands_hz, &rec, &rolling, &r);
    for (j, x) in c.iter().enumerate() {
        assert!(x.aero_db[3].is_none());
        for k in 0..4 {
            let a = r.bands[k].mean_square.get(j).copied().unwrap_or(0.0);
            let want = 10.0 * ((a + rolling[j][k]) / 4e-10).log10();
            assert!((x.total_db[k] - want).abs() < 1e-9);
        }
        let ea = 10f64.powf(x.aero_dba / 10.0);
        let er = 10f64.powf(x.rolling_dba / 10.0);
        assert!((x.rolling_share - er / (ea + er)).abs() < 1e-12);
        assert!((10.0 * (ea + er).log10() - x.total_dba).abs() < 1e-9);
        assert!(x.rolling_share > 0.0 && x.rolling_share < 1.0);
    }
    // T_ij = ρ0 u_i u_j: twice the density at the same kinematic viscosity gives the same
    // LES and four times the aero mean square
    let mut s2 = s.clone();
    s2.air.density *= 2.0;
    s2.air.dynamic_viscosity *= 2.0;
    let r2 = run_aero(&s2, &mut domains(), None, &AeroOptions::default(), &quiet).unwrap();
    for (a, b) in mean_squares(&r).iter().zip(&mean_squares(&r2)) {
        for (x, y) in a.iter().zip(b) {
            if *x > 0.0 {
                assert!((y / x - 4.0).abs() < 1e-9, "{y} / {x}");
            }
        }
    }
}

/// The box domain reported as too coarse for every band.
struct Coarse(One);

impl BandDomains for Coarse {
    fn domain(&mut self, band: usize) -> Result<&mut dyn BandSolver, AeroError> {
        self.0.domain(band)
    }
    fn key(&self, band: usize) -> String {
        format!("coarse {}", self.0.key(band))
    }
    fn receiver_positions(&self) -> Vec<[f64; 3]> {
        self.0.receiver_positions()
    }
    fn elements_per_wavelength(&self, _band: usize) -> Option<f64> {
        Some(1.0)
    }
}

#[test]
fn bands_the_domain_does_not_resolve_go_through_the_image_integral() {
    use railnoise::aero::AeroAcoustics;
    let s = tiny();
    let fe = run_aero(&s, &mut domains(), None, &AeroOptions::default(), &quiet).unwrap();
    let im = run_aero(
        &s,
        &mut Coarse(domains()),
        None,
        &AeroOptions::default(),
        &quiet,
    )
    .unwrap();
    for (a, b) in fe.bands.iter().zip(&im.bands) {
        if a.bins_hz.is_empty() {
            assert_eq!(a.acoustics, AeroAcoustics::None);
            assert_eq!(b.acoustics, AeroAcoustics::None);
            assert!(b.mean_square.is_empty());
            continue;
        }
        assert_eq!(a.acoustics, AeroAcoustics::FeDomain, "{a:?}");
        assert_eq!(b.acoustics, AeroAcoustics::ImageIntegral, "{b:?}");
        assert_eq!(b.elements_per_wavelength, Some(1.0));
        // the image integral does not depend on the domain: the same numbers in both runs,
        // and they are the coarse run's levels
        assert_eq!(a.image_mean_square, b.image_mean_square);
        assert_eq!(b.mean_square, b.image_mean_square);
        assert_eq!(b.image_mean_square.len(), 3);
        assert!(
            b.mean_square.iter().all(|m| m.is_finite() && *m > 0.0),
            "{b:?}"
        );
        // no FE work in the coarse run
        assert_eq!(b.mapped_cells, 0);
        assert_eq!(b.solve_s, 0.0);
    }
    // aero.acoustics = "image-integral": every band by the integral, whatever the domain
    let mut s2 = s.clone();
    s2.aero.acoustics = railnoise::scenario::AeroAcousticsChoice::ImageIntegral;
    let all = run_aero(&s2, &mut domains(), None, &AeroOptions::default(), &quiet).unwrap();
    for (a, b) in all.bands.iter().zip(&im.bands) {
        assert_eq!(a.acoustics, b.acoustics);
        assert_eq!(a.mean_square, b.mean_square);
    }
}

#[test]
fn source_region_outside_the_acoustic_domain_is_an_error() {
    let mut s = tiny();
    // the region's last LES centre is then x = 0.85 m; the domain ends at 0.8 m
    s.aero.region_x = [-0.6, 0.9];
    let e = run_aero(&s, &mut domains(), None, &AeroOptions::default(), &quiet).unwrap_err();
    match &e {
        AeroError::SourceOutsideDomain { hi, .. } => {
            assert!((hi[0] - 0.85).abs() < 1e-9, "{e}")
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("aero.region_x"), "{e}");
}

#[test]
fn killed_aero_stage_resumes_to_identical_levels() {
    let s = tiny();
    let base = std::env::temp_dir().join(format!("railnoise-aero-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let (a, b) = (base.join("a"), base.join("b"));
    let whole = run_aero(
        &s,
        &mut domains(),
        Some(&a),
        &AeroOptions::default(),
        &quiet,
    )
    .unwrap();
    assert_eq!(whole.les_steps_run, 276);
    // killed in the LES (after the checkpoint at 100 and a final one at 150) …
    let stop = AeroOptions {
        stop_after_steps: Some(150),
        ..Default::default()
    };
    let e = run_aero(&s, &mut domains(), Some(&b), &stop, &quiet).unwrap_err();
    assert!(matches!(e, AeroError::Stopped { .. }), "{e:?}");
    // … and in the acoustics, after one band
    let stop = AeroOptions {
        stop_after_bands: Some(1),
        ..Default::default()
    };
    let e = run_aero(&s, &mut domains(), Some(&b), &stop, &quiet).unwrap_err();
    assert!(matches!(e, AeroError::Stopped { .. }), "{e:?}");
    let resumed = run_aero(
        &s,
        &mut domains(),
        Some(&b),
        &AeroOptions::default(),
        &quiet,
    )
    .unwrap();
    // the LES finished in the second run; the third restores the accumulator at step 276
    assert_eq!(resumed.les_steps_run, 0);
    assert_eq!(resumed.computed_bands, 3, "one band came from disk");
    assert_eq!(mean_squares(&whole), mean_squares(&resumed));
    // every band on disk: no LES at all
    let again = run_aero(
        &s,
        &mut domains(),
        Some(&b),
        &AeroOptions::default(),
        &quiet,
    )
    .unwrap();
    assert_eq!((again.les_steps_run, again.computed_bands), (0, 0));
    assert_eq!(mean_squares(&whole), mean_squares(&again));
    // the bands and states are in the run's artifact store, keyed by SHA-256
    let store = b.join("store");
    let arts = |stage: &str, ext: &str| -> Vec<std::path::PathBuf> {
        let mut v: Vec<_> = std::fs::read_dir(store.join(stage))
            .map(|d| d.flatten().map(|e| e.path()).collect())
            .unwrap_or_default();
        v.retain(|p| p.to_string_lossy().ends_with(ext));
        v.sort();
        v
    };
    assert_eq!(arts("aero_band", ".art").len(), 4);
    let states = arts("aero_accumulator", ".art");
    assert!(
        (1..=2).contains(&states.len()),
        "the last two states at most: {states:?}"
    );
    let keys: Vec<String> = again.bands.iter().map(|b| b.key.clone()).collect();
    assert!(keys.iter().all(|k| k.len() == 64), "{keys:?}");
    // a title does not change a result: every band is a cache hit
    let mut titled = s.clone();
    titled.title = "another title".into();
    let t = run_aero(
        &titled,
        &mut domains(),
        Some(&b),
        &AeroOptions::default(),
        &quiet,
    )
    .unwrap();
    assert_eq!((t.les_steps_run, t.computed_bands), (0, 0));
    // a corrupted band is detected, moved aside and recomputed (the LES state is restored)
    let band0 = store.join("aero_band").join(format!("{}.art", keys[0]));
    let mut bytes = std::fs::read(&band0).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x01;
    std::fs::write(&band0, &bytes).unwrap();
    let fixed = run_aero(
        &s,
        &mut domains(),
        Some(&b),
        &AeroOptions::default(),
        &quiet,
    )
    .unwrap();
    assert_eq!((fixed.les_steps_run, fixed.computed_bands), (0, 1));
    assert!(band0.with_extension("art.corrupt").exists());
    assert_eq!(mean_squares(&whole), mean_squares(&fixed));
    // another acoustic domain recomputes every band, and nothing of the LES; with the
    // accumulator state corrupted as well, the LES starts again from step 0
    for st in &states {
        let mut bytes = std::fs::read(st).unwrap();
        bytes[0] ^= 0x20;
        std::fs::write(st, &bytes).unwrap();
    }
    let moved = run_aero(
        &s,
        &mut One(
            BoxDomain::new([-0.8, 0.8], [0.3, 1.2], [-0.3, 1.1]),
            "test box, remeshed",
        ),
        Some(&b),
        &AeroOptions::default(),
        &quiet,
    )
    .unwrap();
    assert_eq!((moved.les_steps_run, moved.computed_bands), (276, 4));
    assert!(moved.bands.iter().zip(&keys).all(|(m, k)| m.key != *k));
    assert!(!arts("aero_accumulator", ".art.corrupt").is_empty());
    assert_eq!(mean_squares(&whole), mean_squares(&moved));
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn aero_with_the_analytic_model_is_an_error() {
    let out = common::railnoise()
        .args(["run", "--aero", "--model", "analytic", "--out"])
        .arg(std::env::temp_dir().join("railnoise-aero-analytic"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--model fe"), "{err}");
}

/// `railnoise run --model fe --aero --json` end to end on the FE air (level 0, IE order 2,
/// 100–200 Hz, the tiny LES): the summary's aero keys, and a rerun that loads every band.
/// Several minutes of CPU in the dev profile (the FE wheel and track): run with
/// RAILNOISE_SLOW_TESTS=1.
#[test]
fn run_fe_aero_json_has_aero_levels_and_rolling_shares() {
    if std::env::var("RAILNOISE_SLOW_TESTS").is_err() {
        eprintln!("skipped: set RAILNOISE_SLOW_TESTS=1");
        return;
    }
    let dir = std::env::temp_dir().join(format!("railnoise-aero-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut s = tiny();
    s.bands.from_hz = 100.0;
    s.bands.to_hz = 200.0;
    s.bands.fraction = BandFraction::Third;
    s.acoustic_domain.infinite_element_order = 2;
    let p = dir.join("s.toml");
    std::fs::write(&p, toml::to_string(&s).unwrap()).unwrap();
    let args = |out: &std::path::Path| {
        let mut v: Vec<String> = [
            "run",
            "--model",
            "fe",
            "--aero",
            "--level",
            "0",
            "--wheel-h",
            "0.08",
            "--rail-h",
            "0.2",
            "--no-vtu",
            "--json",
        ]
        .iter()
        .map(|x| x.to_string())
        .collect();
        v.push(p.display().to_string());
        v.push("--out".into());
        v.push(out.display().to_string());
        v
    };
    let out = dir.join("out");
    let a = args(&out);
    let j = common::json(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let n_bands = j["acoustic_bands"].as_array().unwrap().len();
    assert_eq!(j["aero"]["status"].as_array().unwrap().len(), n_bands);
    for r in j["receivers"].as_array().unwrap() {
        assert_eq!(r["aero"].as_array().unwrap().len(), n_bands);
        let share = r["rolling_share"].as_f64().unwrap();
        assert!(share > 0.0 && share <= 1.0, "{r}");
    }
    let again = common::json(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(again["receivers"], j["receivers"]);
    // the dry run finds every rolling and aero band in the store
    let mut dry = a.clone();
    dry.push("--dry-run".into());
    let plan = common::json(&dry.iter().map(String::as_str).collect::<Vec<_>>());
    let stages = plan["stages"].as_array().unwrap();
    assert_eq!(stages.len(), 2 * n_bands);
    assert!(stages.iter().all(|b| b["cached"] == true), "{plan}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `run --model fe --aero --dry-run --json` lists the aero bands beside the rolling ones,
/// `{"name","key","cached","band_hz"}`, without computing anything; a changed aero input
/// changes the aero keys and none of the rolling ones.
#[test]
fn dry_run_lists_the_aero_bands_with_their_keys() {
    let dir = std::env::temp_dir().join(format!("railnoise-aero-dry-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let plan = |s: &Scenario, name: &str| -> Vec<serde_json::Value> {
        let p = dir.join(format!("{name}.toml"));
        std::fs::write(&p, toml::to_string(s).unwrap()).unwrap();
        let (p, out) = (
            p.display().to_string(),
            dir.join("out").display().to_string(),
        );
        let j = common::json(&[
            "run",
            "--model",
            "fe",
            "--aero",
            "--level",
            "0",
            "--dry-run",
            "--json",
            &p,
            "--out",
            &out,
        ]);
        j["stages"].as_array().unwrap().clone()
    };
    let mut s = tiny();
    s.bands.from_hz = 100.0;
    s.bands.to_hz = 200.0;
    s.bands.fraction = BandFraction::Third;
    s.acoustic_domain.infinite_element_order = 2;
    let stages = plan(&s, "a");
    let named = |v: &[serde_json::Value], n: &str| -> Vec<serde_json::Value> {
        v.iter().filter(|b| b["name"] == n).cloned().collect()
    };
    let (rolling, aero) = (named(&stages, "acoustic_band"), named(&stages, "aero_band"));
    assert_eq!((rolling.len(), aero.len(), stages.len()), (4, 4, 8));
    for (r, a) in rolling.iter().zip(&aero) {
        assert_eq!(r["band_hz"], a["band_hz"]);
        assert_eq!(a["cached"], false);
        let k = a["key"].as_str().unwrap();
        assert!(
            k.len() == 64 && k.bytes().all(|c| c.is_ascii_hexdigit()),
            "{k}"
        );
        assert_ne!(a["key"], r["key"]);
    }
    assert!(
        !dir.join("out/store/aero_band").exists(),
        "a dry run computes nothing"
    );
    // a finer Tukey taper changes every aero key and no rolling key
    let mut t = s.clone();
    t.aero.taper *= 0.5;
    let other = plan(&t, "b");
    assert_eq!(named(&other, "acoustic_band"), rolling);
    for (a, b) in aero.iter().zip(&named(&other, "aero_band")) {
        assert_ne!(a["key"], b["key"]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
