//! A lid-driven cavity run with a user's own `FlowObserver`, checked against Ghia et al.
//!
//! The square cavity at Re = 100 (lid speed 1, side 1) on 32 × 32 cells is marched by
//! [`railnoise_flow::run`]; every 50 steps the run hands a [`Snapshot`] to the observer below,
//! which samples u on the vertical centre line x = ½ (trilinear interpolation of the
//! cell-centred field, [`Snapshot::sample`]) and records how much the profile changed since
//! the last snapshot. At t = 20 the flow is steady and the profile is compared with Ghia,
//! Ghia & Shin (1982), Table I (shipped as `railnoise_flow::cases::reference::GHIA_U`).
//! The program exits non-zero when the RMS difference exceeds 0.5 % of the lid speed
//! (measured 0.15 %) or the profile is still changing by more than 1e-4 per snapshot.
//!
//! `cargo run -p railnoise-flow --example cavity_observer`

use std::process::ExitCode;

use railnoise_flow::cases::{self, reference};
use railnoise_flow::{run, FlowError, FlowObserver, RunOptions, Snapshot};

/// Samples u(½, y) at `ys` on each snapshot.
struct CentreLine {
    ys: Vec<f64>,
    profile: Vec<[f64; 2]>,
    last_change: f64,
    snapshots: usize,
}

impl FlowObserver for CentreLine {
    fn observe(&mut self, snapshot: &Snapshot<'_>) -> Result<(), FlowError> {
        let profile: Vec<[f64; 2]> = self
            .ys
            .iter()
            .map(|&y| [y, snapshot.sample([0.5, y, 0.0]).0[0]])
            .collect();
        self.last_change = profile
            .iter()
            .zip(&self.profile)
            .map(|(a, b)| (a[1] - b[1]).abs())
            .fold(0.0, f64::max);
        self.profile = profile;
        self.snapshots += 1;
        Ok(())
    }
}

fn main() -> ExitCode {
    match run_example() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run_example() -> Result<bool, Box<dyn std::error::Error>> {
    let (re, n) = (100.0, 32);
    let mut solver = cases::lid_driven_cavity(re, n)?;
    // the first step tells the (fixed) time step
    let dt = solver.step()?.dt;
    let steps = (20.0 / dt).ceil() as u64;
    let h = 1.0 / n as f64;
    // cell-centre heights, so the samples need no extrapolation towards the walls
    let ys: Vec<f64> = (0..n).map(|j| (j as f64 + 0.5) * h).collect();
    let mut observer = CentreLine {
        profile: ys.iter().map(|&y| [y, 0.0]).collect(),
        ys,
        last_change: f64::INFINITY,
        snapshots: 0,
    };
    let opts = RunOptions {
        steps,
        snapshot_every: 50,
        ..RunOptions::default()
    };
    run(&mut solver, &opts, &mut [&mut observer], |_| {})?;

    // the walls close the profile: u = 0 at the bottom, the lid speed at the top
    let mut profile = vec![[0.0, 0.0]];
    profile.extend_from_slice(&observer.profile);
    profile.push([1.0, 1.0]);
    let ghia = reference::ghia(reference::GHIA_U, re).ok_or("no Ghia column for Re 100")?;
    let rms = cases::rms_against(&profile, &ghia);
    println!("{:>8} {:>10} {:>10}", "y", "u", "Ghia");
    for g in &ghia {
        println!(
            "{:>8.4} {:>10.5} {:>10.5}",
            g[0],
            cases::interpolate(&profile, g[0]),
            g[1]
        );
    }
    println!(
        "cavity Re {re}, {n}×{n} cells, t = {:.1} ({steps} steps, {} snapshots): RMS difference from Ghia {rms:.4} (lid speed 1), last change per snapshot {:.1e}",
        solver.time(),
        observer.snapshots,
        observer.last_change
    );
    Ok(rms < 0.005 && observer.last_change < 1e-4)
}
