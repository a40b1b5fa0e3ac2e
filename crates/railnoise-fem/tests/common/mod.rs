//! Test helpers (re-exported from the crate's verification module).
#![allow(dead_code)]

pub use railnoise_fem::verification::Family;

pub fn unit_cube(n: usize, family: Family, components: usize) -> railnoise_fem::FeSpace {
    railnoise_fem::verification::unit_cube(n, family, components).unwrap()
}

/// Run this test binary's test `name` (an `#[ignore]`d worker) under `mpirun -np
/// <ranks>` (Open MPI, as root, oversubscribed) and return its output; `None` (with a
/// note) when `mpirun` is not installed. A failing run panics with its output.
pub fn mpirun_self(name: &str, ranks: usize) -> Option<String> {
    use std::process::Command;
    if Command::new("mpirun").arg("--version").output().is_err() {
        eprintln!("note: mpirun not found; the {ranks}-rank case {name} is skipped");
        return None;
    }
    let exe = std::env::current_exe().expect("the test binary's path");
    let mut cmd = Command::new("mpirun");
    // this process may be an MPI singleton already: its Open MPI/PMIx variables would
    // make mpirun's children join it instead of starting fresh
    for (k, _) in std::env::vars_os() {
        let k = k.to_string_lossy().into_owned();
        if k.starts_with("OMPI_") || k.starts_with("PMIX_") || k.starts_with("OPAL_") {
            cmd.env_remove(k);
        }
    }
    let out = cmd
        .args(["--allow-run-as-root", "--oversubscribe", "-np"])
        .arg(ranks.to_string())
        .arg(&exe)
        .args([
            name,
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        // containers often forbid the cross-memory attach of Open MPI's shared-memory transport
        .env("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
        .env("RAILNOISE_MPI_WORKER", "1")
        .output()
        .expect("mpirun starts");
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.status.success(),
        "mpirun -np {ranks} {name} failed:\n{text}"
    );
    assert!(
        text.contains("1 passed"),
        "the worker {name} did not run:\n{text}"
    );
    Some(text)
}
