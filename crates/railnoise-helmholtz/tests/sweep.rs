//! Sweeps store each frequency as it finishes (the artifact store, keyed by the model) and
//! resume from it; two models never share a result.

use std::sync::atomic::{AtomicUsize, Ordering};

use railnoise_helmholtz::sweep::{run_sweep, FrequencyRecord, ResultsStore};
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

fn model(name: &str) -> serde_json::Value {
    serde_json::json!({ "model": name, "mesh": [1, 2, 3], "air": 343.0 })
}

fn arts(dir: &std::path::Path, ext: &str) -> usize {
    std::fs::read_dir(dir.join(railnoise_helmholtz::sweep::FREQUENCY_STAGE))
        .map(|d| {
            d.flatten()
                .filter(|e| e.path().to_string_lossy().ends_with(ext))
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn interrupted_sweep_resumes_without_recomputing() {
    let dir = std::env::temp_dir().join(format!("railnoise-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let freqs = [100.0, 125.0, 160.0, 200.0];
    // First run fails at 160 Hz (an "interrupt"); the others are kept.
    {
        let store = ResultsStore::open(&dir, &model("a")).unwrap();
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
    let store = ResultsStore::open(&dir, &model("a")).unwrap();
    // The sweep is parallel: how many of the other three finished before the failure stopped
    // it depends on the scheduling (none, on a loaded machine), but the failed one is never
    // kept.
    let before = arts(&dir, ".art");
    assert!(before <= 3, "{before} records kept");
    assert!(!store.has(160.0).unwrap());
    let calls = AtomicUsize::new(0);
    let last = AtomicUsize::new(0);
    let count = |f: f64| {
        calls.fetch_add(1, Ordering::Relaxed);
        Ok(record(f))
    };
    let all = run_sweep(
        &freqs,
        Some(&store),
        &|d, _| {
            last.store(d, Ordering::Relaxed);
        },
        count,
    )
    .unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 4 - before);
    assert_eq!(last.load(Ordering::Relaxed), 4);
    assert_eq!(
        all.iter().map(|r| r.frequency_hz).collect::<Vec<_>>(),
        freqs.to_vec()
    );
    assert_eq!(all[2], record(160.0));
    // The store now holds all four: a rerun is a cache hit with the same records.
    assert_eq!(arts(&dir, ".art"), 4);
    calls.store(0, Ordering::Relaxed);
    let again = run_sweep(&freqs, Some(&store), &|_, _| {}, count).unwrap();
    assert_eq!((calls.load(Ordering::Relaxed), &again), (0, &all));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn two_models_never_share_a_result_and_a_corrupted_record_is_recomputed() {
    let dir = std::env::temp_dir().join(format!("railnoise-sweep-models-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let freqs = [100.0, 125.0];
    let a = ResultsStore::open(&dir, &model("a")).unwrap();
    let b = ResultsStore::open(&dir, &model("b")).unwrap();
    assert_ne!(a.model_key(), b.model_key());
    assert_ne!(a.key(100.0).unwrap(), b.key(100.0).unwrap());
    let calls = AtomicUsize::new(0);
    let solve = |scale: f64| {
        let calls = &calls;
        move |f: f64| {
            calls.fetch_add(1, Ordering::Relaxed);
            let mut r = record(f);
            r.pressure[0][0] *= scale;
            Ok(r)
        }
    };
    let ra = run_sweep(&freqs, Some(&a), &|_, _| {}, solve(1.0)).unwrap();
    // model b finds none of a's records: it computes its own
    let rb = run_sweep(&freqs, Some(&b), &|_, _| {}, solve(2.0)).unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 4);
    assert_eq!(rb[0].pressure[0][0], 2.0 * ra[0].pressure[0][0]);
    // ... and each reads back its own
    assert_eq!(
        run_sweep(&freqs, Some(&a), &|_, _| {}, solve(9.0)).unwrap(),
        ra
    );
    assert_eq!(
        run_sweep(&freqs, Some(&b), &|_, _| {}, solve(9.0)).unwrap(),
        rb
    );
    assert_eq!(calls.load(Ordering::Relaxed), 4);
    // a variant (another band's mesh) is another model too
    let a2 = a.variant(&0.05).unwrap();
    assert_ne!(a2.key(100.0).unwrap(), a.key(100.0).unwrap());
    assert!(!a2.has(100.0).unwrap());
    // a flipped byte in a's 125 Hz record: detected, moved aside, recomputed
    let p = a.store().path_of(&a.key(125.0).unwrap());
    let mut bytes = std::fs::read(&p).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x01;
    std::fs::write(&p, &bytes).unwrap();
    let fixed = run_sweep(&freqs, Some(&a), &|_, _| {}, solve(1.0)).unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 5);
    assert_eq!(fixed, ra);
    assert_eq!(arts(&dir, ".art.corrupt"), 1);
    drop((a, b, a2));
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
    let _ = std::fs::remove_dir_all(&dir);
    let sphere = "pulsating sphere r = 0.5 m in an octant shell to 1 m, spherical IE order 1";
    let store = ResultsStore::open(&dir, &sphere).unwrap();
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
    drop(store);
    let store = ResultsStore::open(&dir, &sphere).unwrap();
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
    // other receivers make other results: both bands are meshed and solved again
    let moved = [[5.0, 1.0, 2.5], [0.6, 0.3, 0.4]];
    let moved_outputs = SweepOutputs {
        receivers: &moved,
        power_surface: Some(("outer", 1.0)),
    };
    let other = sweep_bands(
        &bands,
        12.0,
        air.speed_of_sound,
        build,
        sources,
        &moved_outputs,
        Some(&store),
        &|_, _| {},
    )
    .unwrap();
    assert_eq!(sizes.lock().unwrap().len(), 4);
    // the unmoved receiver: the same field, recomputed
    let (p, q) = (other[0].pressure[1], recs[0].pressure[1]);
    assert!(
        (p[0] - q[0]).hypot(p[1] - q[1]) <= 1e-9 * q[0].hypot(q[1]),
        "{p:?} vs {q:?}"
    );
    drop(store);
    std::fs::remove_dir_all(&dir).unwrap();
}
