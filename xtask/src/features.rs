//! `cargo xtask feature-check`: every publishable crate type-checks on its own with
//! `--no-default-features` and with each of its features alone (what `cargo hack
//! --each-feature` does, without installing it).
//!
//! The crates and their features come from `cargo metadata`; each combination is one
//! `cargo check -p CRATE --all-targets`, so a crate that leans on a dependency feature only
//! another workspace member turns on (feature unification) fails here. `cargo check`, not
//! build: metadata only, no code generation.

use std::path::Path;
use std::process::Command;

/// Features that link system libraries, skipped unless `RAILNOISE_FEATURE_CHECK_SYSTEM=1`.
pub const SYSTEM_FEATURES: [&str; 2] = ["mumps", "mpi"];

/// One `cargo check` invocation: crate and `--features` (empty: none).
#[derive(Debug, Clone, PartialEq)]
pub struct Combination {
    /// Package name.
    pub package: String,
    /// The one feature turned on, or `None` for `--no-default-features` alone.
    pub feature: Option<String>,
}

/// The combinations of every package with `publish` not `false`, from `cargo metadata`'s
/// JSON: `--no-default-features`, then each feature except `default` alone.
pub fn combinations(metadata: &serde_json::Value) -> Result<Vec<Combination>, String> {
    let packages = metadata["packages"]
        .as_array()
        .ok_or("cargo metadata: no `packages` array")?;
    let members: Vec<&str> = metadata["workspace_members"]
        .as_array()
        .ok_or("cargo metadata: no `workspace_members` array")?
        .iter()
        .filter_map(|m| m.as_str())
        .collect();
    let mut out = Vec::new();
    for p in packages {
        let id = p["id"].as_str().unwrap_or_default();
        // `publish = false` is an empty registry list
        let unpublished = p["publish"].as_array().is_some_and(|r| r.is_empty());
        if !members.contains(&id) || unpublished {
            continue;
        }
        let name = p["name"]
            .as_str()
            .ok_or("cargo metadata: package without a name")?;
        out.push(Combination {
            package: name.to_string(),
            feature: None,
        });
        let mut features: Vec<&String> = p["features"]
            .as_object()
            .map(|f| f.keys().filter(|k| *k != "default").collect())
            .unwrap_or_default();
        features.sort();
        for f in features {
            out.push(Combination {
                package: name.to_string(),
                feature: Some(f.clone()),
            });
        }
    }
    Ok(out)
}

/// Run every combination; the error lists the ones that failed.
pub fn run(root: &Path) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let meta = Command::new(&cargo)
        .current_dir(root)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .output()
        .map_err(|e| format!("cargo metadata: {e}"))?;
    if !meta.status.success() {
        return Err(format!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&meta.stderr)
        ));
    }
    let value: serde_json::Value =
        serde_json::from_slice(&meta.stdout).map_err(|e| format!("cargo metadata: {e}"))?;
    // `mumps` and `mpi` link system libraries (Debian libmumps-dev, libopenmpi-dev,
    // libclang-dev) that a fresh machine lacks; `.ci/features.sh` installs and tests them.
    // They are checked here only when asked.
    let with_system = std::env::var_os("RAILNOISE_FEATURE_CHECK_SYSTEM").is_some_and(|v| v == "1");
    let combos: Vec<Combination> = combinations(&value)?
        .into_iter()
        .filter(|c| {
            let system = c
                .feature
                .as_deref()
                .is_some_and(|f| SYSTEM_FEATURES.contains(&f));
            if system && !with_system {
                eprintln!(
                    "feature-check: {} --features {}: skipped (needs system libraries; \
                     RAILNOISE_FEATURE_CHECK_SYSTEM=1 checks it)",
                    c.package,
                    c.feature.as_deref().unwrap_or_default()
                );
            }
            with_system || !system
        })
        .collect();
    let mut failed = Vec::new();
    for c in &combos {
        let mut cmd = Command::new(&cargo);
        cmd.current_dir(root).args([
            "check",
            "--locked",
            "--all-targets",
            "-p",
            &c.package,
            "--no-default-features",
        ]);
        if let Some(f) = &c.feature {
            cmd.args(["--features", f]);
        }
        let label = format!(
            "{} --no-default-features{}",
            c.package,
            c.feature
                .as_ref()
                .map(|f| format!(" --features {f}"))
                .unwrap_or_default()
        );
        eprintln!("feature-check: {label}");
        let status = cmd.status().map_err(|e| format!("cargo check: {e}"))?;
        if !status.success() {
            failed.push(label);
        }
    }
    if failed.is_empty() {
        eprintln!("feature-check: {} combinations pass", combos.len());
        Ok(())
    } else {
        Err(format!("cargo check failed for: {}", failed.join("; ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_skip_unpublished_crates_and_the_default_feature() {
        let meta = serde_json::json!({
            "workspace_members": ["a 0.1.0", "b 0.1.0", "x 0.1.0"],
            "packages": [
                {"id": "a 0.1.0", "name": "a", "publish": null,
                 "features": {"default": ["m"], "m": [], "k": []}},
                {"id": "b 0.1.0", "name": "b", "publish": null, "features": {}},
                {"id": "x 0.1.0", "name": "x", "publish": [], "features": {"m": []}},
                {"id": "dep 1.0.0", "name": "dep", "publish": null, "features": {"z": []}}
            ]
        });
        let c: Vec<(String, Option<String>)> = combinations(&meta)
            .unwrap()
            .into_iter()
            .map(|c| (c.package, c.feature))
            .collect();
        assert_eq!(
            c,
            [
                ("a".to_string(), None),
                ("a".to_string(), Some("k".to_string())),
                ("a".to_string(), Some("m".to_string())),
                ("b".to_string(), None),
            ]
        );
    }
}
