//! Sweeps write each frequency as it finishes and resume from the file.

use std::sync::atomic::{AtomicUsize, Ordering};

use railnoise_helmholtz::sweep::{run_sweep, FrequencyRecord, ResultsFile};
use railnoise_helmholtz::HelmholtzError;

fn record(f: f64) -> FrequencyRecord {
    FrequencyRecord {
        frequency_hz: f,
        pressure: vec![[f, -f]],
        sound_power_w: Some(2.0 * f),
        ndof: 7,
        solve_s: 0.0,
    }
}

#[test]
fn interrupted_sweep_resumes_without_recomputing() {
    let dir = std::env::temp_dir().join(format!("railnoise-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("sweep.jsonl");
    let _ = std::fs::remove_file(&path);
    let freqs = [100.0, 125.0, 160.0, 200.0];
    // First run fails at 160 Hz (an "interrupt"); the others are kept.
    {
        let store = ResultsFile::open(&path).unwrap();
        let r = run_sweep(&freqs, Some(&store), &|_, _| {}, |f| {
            if f == 160.0 {
                Err(HelmholtzError::Solve {
                    frequency_hz: f,
                    message: "stop".into(),
                })
            } else {
                Ok(record(f))
            }
        });
        assert!(
            matches!(r, Err(HelmholtzError::Solve { frequency_hz, .. }) if frequency_hz == 160.0)
        );
    }
    // Simulate a write cut in the middle of a line.
    {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .unwrap();
        write!(f, "{{\"frequency_hz\": 3").unwrap();
    }
    let store = ResultsFile::open(&path).unwrap();
    // The sweep is parallel: how many of the other three finished before the failure stopped
    // it depends on the scheduling (none, on a loaded machine), but the failed one is never
    // kept and the cut line is dropped.
    let before = store.records().len();
    assert!(before <= 3, "{before} records kept");
    assert!(store.records().iter().all(|r| r.frequency_hz != 160.0));
    let calls = AtomicUsize::new(0);
    let last = AtomicUsize::new(0);
    let all = run_sweep(
        &freqs,
        Some(&store),
        &|d, _| {
            last.store(d, Ordering::Relaxed);
        },
        |f| {
            calls.fetch_add(1, Ordering::Relaxed);
            Ok(record(f))
        },
    )
    .unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 4 - before);
    assert_eq!(last.load(Ordering::Relaxed), 4);
    assert_eq!(
        all.iter().map(|r| r.frequency_hz).collect::<Vec<_>>(),
        freqs.to_vec()
    );
    assert_eq!(all[2], record(160.0));
    // The file now holds all four.
    assert_eq!(ResultsFile::open(&path).unwrap().records().len(), 4);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn malformed_line_in_the_middle_is_an_error_with_its_line() {
    let dir = std::env::temp_dir().join(format!("railnoise-sweep-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.jsonl");
    let good = serde_json::to_string(&record(1.0)).unwrap();
    std::fs::write(&path, format!("{good}\nnot json\n{good}\n")).unwrap();
    match ResultsFile::open(&path) {
        Err(HelmholtzError::Parse { message, .. }) => {
            assert!(message.starts_with("line 2"), "{message}")
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("accepted a malformed file"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn per_band_sweep_meshes_each_band_and_matches_the_exact_field() {
    use railnoise_core::{c64, Air, ExactSolution};
    use railnoise_fem::AcousticSource;
    use railnoise_helmholtz::exact::{Harmonic, PulsatingSphere};
    use railnoise_helmholtz::infinite::Envelope;
    use railnoise_helmholtz::model::{
        fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec,
    };
    use railnoise_helmholtz::sources::NormalVelocity;
    use railnoise_helmholtz::{sweep_bands, BandPlan, SweepOutputs};
    use railnoise_mesh::{spherical_shell, CellType, SphereSector};
    use std::sync::Mutex;

    let air = Air::default();
    let sizes = Mutex::new(Vec::new());
    let build = |h: f64| {
        sizes.lock().unwrap().push(h);
        let nq = ((std::f64::consts::FRAC_PI_2 / h).ceil() as usize)
            .max(2)
            .div_ceil(2)
            * 2;
        let nr = ((0.5 / h).ceil() as usize).max(1);
        let mesh = spherical_shell(0.5, 1.0, nq, nr, SphereSector::Octant, CellType::Hex27)?;
        let spec = ModelSpec {
            air,
            absorption_np_per_m: 0.0,
            admittance: vec![],
            infinite: Some(InfiniteBoundary {
                face_set: "outer".into(),
                envelope: Envelope::Spherical { centre: [0.0; 3] },
                order: 1,
            }),
        };
        AcousticModel::new(fe_space_from_mesh(&mesh)?, spec)
    };
    let v = c64::new(1e-3, 0.0);
    let sources = |_: &AcousticModel| -> Result<Vec<Box<dyn AcousticSource>>, HelmholtzError> {
        Ok(vec![Box::new(NormalVelocity {
            face_set: "inner".into(),
            density: air.density,
            velocity: move |_: [f64; 3], _: [f64; 3]| -v,
        })])
    };
    let bands = vec![
        BandPlan {
            upper_hz: 112.0,
            frequencies: vec![90.0, 100.0, 110.0],
        },
        BandPlan {
            upper_hz: 224.0,
            frequencies: vec![180.0, 200.0],
        },
    ];
    let receivers = [[5.0, 1.0, 2.0], [0.6, 0.3, 0.4]];
    let outputs = SweepOutputs {
        receivers: &receivers,
        power_surface: Some(("outer", 1.0)),
    };
    let dir = std::env::temp_dir().join(format!("railnoise-band-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bands.jsonl");
    let _ = std::fs::remove_file(&path);
    let store = ResultsFile::open(&path).unwrap();
    let recs = sweep_bands(
        &bands,
        12.0,
        air.speed_of_sound,
        build,
        sources,
        &outputs,
        Some(&store),
        &|_, _| {},
    )
    .unwrap();
    assert_eq!(recs.len(), 5);
    {
        let s = sizes.lock().unwrap();
        assert_eq!(s.len(), 2);
        assert!(
            (s[0] / s[1] - 2.0).abs() < 1e-12,
            "band meshes sized by the upper edge: {s:?}"
        );
    }
    for r in &recs {
        let m = Harmonic::new(&air, r.frequency_hz, 0.0).unwrap();
        let exact = PulsatingSphere::new([0.0; 3], 0.5, m, v).unwrap();
        for (x, p) in receivers.iter().zip(&r.pressure) {
            let e = exact.value(*x);
            let err = (c64::new(p[0], p[1]) - e).norm() / e.norm();
            assert!(err < 5e-3, "{} Hz at {x:?}: {err}", r.frequency_hz);
        }
        // the octant's outer surface carries an eighth of the power; ∂p/∂n
        // comes from the FE gradient there, one order less accurate than p
        let w = 8.0 * r.sound_power_w.unwrap();
        assert!(
            (w / exact.sound_power() - 1.0).abs() < 4e-2,
            "{} Hz power {w} vs {}",
            r.frequency_hz,
            exact.sound_power()
        );
    }
    // A rerun builds no mesh and solves nothing.
    let store = ResultsFile::open(&path).unwrap();
    let again = sweep_bands(
        &bands,
        12.0,
        air.speed_of_sound,
        build,
        sources,
        &outputs,
        Some(&store),
        &|_, _| {},
    )
    .unwrap();
    assert_eq!(again, recs);
    assert_eq!(sizes.lock().unwrap().len(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}
