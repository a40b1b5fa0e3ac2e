//! Snapshots, probes, VTK files, checkpoints and restart.

use railnoise_flow::{
    cases, run, FlowObserver, ProbeWriter, RunOptions, Snapshot, SnapshotBuffers, VtrWriter,
};

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("railnoise-flow-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

struct Count(u64, f64);
impl FlowObserver for Count {
    fn observe(&mut self, s: &Snapshot<'_>) -> Result<(), railnoise_flow::FlowError> {
        assert_eq!(s.velocity.len(), s.grid.cells());
        self.0 += 1;
        self.1 = s.time;
        Ok(())
    }
}

#[test]
fn snapshot_samples_the_cell_centred_field_exactly_for_linear_fields() {
    let mut s = cases::taylor_green_3d(8, 100.0, 0.01).unwrap();
    s.set_velocity(|_| [0.0; 3]).unwrap();
    let mut buf = SnapshotBuffers::default();
    let snap = s.snapshot(&mut buf);
    let (u, p) = snap.sample([0.1, 0.2, 0.3]);
    assert_eq!(u, [0.0; 3]);
    assert_eq!(p, 0.0);
    // A linear field is reproduced by trilinear interpolation.
    let g = snap.grid;
    let vel: Vec<[f64; 3]> = (0..g.cells())
        .map(|q| {
            let (i, j, k) = (q % g.nx + 1, (q / g.nx) % g.ny + 1, q / (g.nx * g.ny) + 1);
            let x = g.cell_centre(i, j, k);
            [x[0] + 2.0 * x[1] - x[2], 0.0, 0.0]
        })
        .collect();
    let pr = vec![0.0; g.cells()];
    let snap = Snapshot {
        velocity: &vel,
        pressure: &pr,
        ..snap
    };
    let x = [0.37, -0.81, 1.2];
    let (u, _) = snap.sample(x);
    approx::assert_abs_diff_eq!(u[0], x[0] + 2.0 * x[1] - x[2], epsilon = 1e-12);
}

#[test]
fn a_run_writes_probes_and_vtr_and_resumes_from_its_checkpoint() {
    let dir = tmpdir("resume");
    let cp = dir.join("state.ckpt");
    let opts = RunOptions {
        steps: 6,
        snapshot_every: 2,
        checkpoint_every: 2,
        checkpoint: Some(cp.clone()),
        checkpoint_key: String::new(),
        interrupt: None,
    };
    // Uninterrupted reference run of 6 steps.
    let mut reference = cases::taylor_green_3d(8, 100.0, 0.05).unwrap();
    for _ in 0..6 {
        reference.step().unwrap();
    }
    // Interrupted run: 4 steps, then a fresh solver resumes to 6.
    let mut a = cases::taylor_green_3d(8, 100.0, 0.05).unwrap();
    let mut probes = ProbeWriter::create(
        &dir.join("probes.csv"),
        vec![("centre".into(), [0.0; 3])],
        true,
    )
    .unwrap();
    let mut vtr = VtrWriter::new(&dir, "tgv", 1).unwrap();
    let mut count = Count(0, 0.0);
    let mut reports = 0;
    let first = RunOptions {
        steps: 4,
        ..opts.clone()
    };
    let resumed = run(
        &mut a,
        &first,
        &mut [&mut probes, &mut vtr, &mut count],
        |_| reports += 1,
    )
    .unwrap();
    assert!(!resumed);
    assert_eq!((reports, count.0), (4, 2));
    let mut b = cases::taylor_green_3d(8, 100.0, 0.05).unwrap();
    let mut probes = ProbeWriter::create(
        &dir.join("probes.csv"),
        vec![("centre".into(), [0.0; 3])],
        true,
    )
    .unwrap();
    let resumed = run(&mut b, &opts, &mut [&mut probes], |_| {}).unwrap();
    assert!(resumed);
    assert_eq!(b.steps(), 6);
    approx::assert_abs_diff_eq!(b.time(), reference.time(), epsilon = 1e-12);
    for c in 0..3 {
        for (x, y) in b.velocity()[c].iter().zip(&reference.velocity()[c]) {
            assert_eq!(
                x, y,
                "restart must reproduce the uninterrupted run bit for bit"
            );
        }
    }
    let csv = std::fs::read_to_string(dir.join("probes.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "step,time,centre_u,centre_v,centre_w,centre_p");
    assert_eq!(lines.len(), 1 + 3, "header + snapshots at steps 2, 4, 6");
    assert!(lines[3].starts_with("6,"));
    let vtr_text = std::fs::read_to_string(dir.join("tgv_0000002.vtr")).unwrap();
    assert!(vtr_text.contains("RectilinearGrid") && vtr_text.contains("Name=\"velocity\""));
    assert!(dir.join("tgv.pvd").exists());
}

#[test]
fn a_raised_interrupt_flag_stops_after_the_step_with_a_checkpoint_and_a_rerun_resumes() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    let dir = tmpdir("interrupt");
    let cp = dir.join("state.ckpt");
    let flag = Arc::new(AtomicBool::new(false));
    let opts = RunOptions {
        steps: 5,
        snapshot_every: 1,
        checkpoint_every: 0,
        checkpoint: Some(cp.clone()),
        checkpoint_key: "k".into(),
        interrupt: Some(flag.clone()),
    };
    let mut count = Count(0, 0.0);
    let mut a = cases::taylor_green_3d(8, 100.0, 0.05).unwrap();
    let mut steps = 0;
    // the flag goes up during step 2 (as a signal would): the run stops after it
    let e = run(&mut a, &opts, &mut [&mut count], |r| {
        steps = r.step;
        if r.step == 2 {
            flag.store(true, Ordering::SeqCst);
        }
    })
    .unwrap_err();
    assert!(
        matches!(e, railnoise_flow::FlowError::Interrupted { step: 2 }),
        "{e:?}"
    );
    assert_eq!((steps, count.0), (2, 2));
    // the checkpoint holds step 2 (checkpoint_every = 0: written only because of the stop)
    flag.store(false, Ordering::SeqCst);
    let mut b = cases::taylor_green_3d(8, 100.0, 0.05).unwrap();
    let mut first = None;
    let resumed = run(&mut b, &opts, &mut [], |r| {
        first.get_or_insert(r.step);
    })
    .unwrap();
    assert!(resumed);
    assert_eq!((first, b.steps()), (Some(3), 5));
}
