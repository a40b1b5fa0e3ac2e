//! Helpers shared by the CLI test binaries (`#[allow(dead_code)] mod common;`: each uses
//! some of them).

use std::process::Command;

/// The `railnoise` binary under test.
pub fn railnoise() -> Command {
    Command::new(env!("CARGO_BIN_EXE_railnoise"))
}

/// Run `railnoise args…`, assert success, parse stdout as JSON.
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = railnoise().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A fresh folder under the system temp dir for one test (this process's id and `name`),
/// removed when dropped.
pub struct TempDir(pub std::path::PathBuf);

impl TempDir {
    /// Create (emptied) `railnoise-test-<pid>-<name>`.
    pub fn new(name: &str) -> TempDir {
        let p = std::env::temp_dir().join(format!("railnoise-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("temp dir");
        TempDir(p)
    }

    /// The folder.
    pub fn path(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The FE chain on its coarsest, fastest options: the coarse air fixture (level 0), coarse FE
/// wheel and rail.
pub const FE_ARGS: [&str; 9] = [
    "run",
    "--model",
    "fe",
    "--level",
    "0",
    "--wheel-h",
    "0.08",
    "--rail-h",
    "0.2",
];

/// `run` of the FE chain with the reduced (2.5D + axisymmetric) radiation.
pub const REDUCED_RUN: [&str; 5] = ["run", "--model", "fe", "--radiation", "2.5d"];

/// The seed scenario from 100 Hz to `to_hz` with infinite elements of order 2, written to
/// `dir/small.toml`.
pub fn small_fe_scenario(dir: &std::path::Path, to_hz: f64) -> std::path::PathBuf {
    let mut s = railnoise::Scenario::seed();
    s.bands.from_hz = 100.0;
    s.bands.to_hz = to_hz;
    s.acoustic_domain.infinite_element_order = 2;
    let p = dir.join("small.toml");
    std::fs::write(&p, toml::to_string(&s).unwrap()).unwrap();
    p
}

/// `run [FE_ARGS] scenario [extra] --out out --dry-run --json`: the planned FE bands, in band
/// order.
pub fn fe_plan(
    scenario: &std::path::Path,
    out: &std::path::Path,
    extra: &[&str],
) -> Vec<serde_json::Value> {
    let o = railnoise()
        .args(FE_ARGS)
        .arg(scenario)
        .args(extra)
        .arg("--out")
        .arg(out)
        .args(["--dry-run", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    j["stages"].as_array().unwrap().clone()
}

/// The band keys of [`fe_plan`].
pub fn fe_plan_keys(
    scenario: &std::path::Path,
    out: &std::path::Path,
    extra: &[&str],
) -> Vec<String> {
    fe_plan(scenario, out, extra)
        .iter()
        .map(|b| b["key"].as_str().unwrap().to_string())
        .collect()
}
