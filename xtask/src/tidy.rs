//! Layout rules that can be checked mechanically.

use std::path::{Path, PathBuf};

/// Crates that may depend on front-end crates (CLI, progress bars, plotting).
const FRONT_ENDS: &[&str] = &["railnoise", "xtask"];
/// Dependencies a library crate must not have.
const FRONT_END_DEPS: &[&str] = &["clap", "indicatif", "plotters", "tracing-subscriber"];

/// The workspace root (parent of `xtask/`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

/// Run every check; the error lists every violation.
pub fn run(root: &Path) -> Result<(), String> {
    let mut problems = Vec::new();
    let crates = root.join("crates");
    let mut dirs: Vec<_> = std::fs::read_dir(&crates)
        .map_err(|e| format!("{}: {e}", crates.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("Cargo.toml").exists())
        .collect();
    dirs.sort();
    for dir in dirs {
        let name = dir
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default()
            .to_string();
        let manifest =
            std::fs::read_to_string(dir.join("Cargo.toml")).map_err(|e| e.to_string())?;
        let value: toml::Table = manifest
            .parse()
            .map_err(|e| format!("{name}/Cargo.toml: {e}"))?;
        let pkg_name = value
            .get("package")
            .and_then(|p| p.get("name"))
            .and_then(|n| n.as_str())
            .unwrap_or_default();
        if pkg_name != name {
            problems.push(format!(
                "crates/{name}: package name `{pkg_name}` differs from its folder"
            ));
        }
        if value
            .get("lints")
            .and_then(|l| l.get("workspace"))
            .and_then(|w| w.as_bool())
            != Some(true)
        {
            problems.push(format!("crates/{name}: missing `[lints] workspace = true`"));
        }
        for root_file in ["src/lib.rs", "src/main.rs"] {
            let path = dir.join(root_file);
            if let Ok(src) = std::fs::read_to_string(&path) {
                if !src.trim_start().starts_with("//!") {
                    problems.push(format!(
                        "crates/{name}/{root_file}: does not begin with `//!` crate docs"
                    ));
                }
                if root_file == "src/lib.rs" && !src.contains("Current limitations") {
                    problems.push(format!(
                        "crates/{name}/{root_file}: no \"Current limitations\" section"
                    ));
                }
            }
        }
        if !FRONT_ENDS.contains(&name.as_str()) {
            if let Some(deps) = value.get("dependencies").and_then(|d| d.as_table()) {
                for bad in FRONT_END_DEPS {
                    if deps.contains_key(*bad) {
                        problems.push(format!(
                            "crates/{name}: library crate depends on front-end crate `{bad}`"
                        ));
                    }
                }
            }
        }
        // A published crate ships only its own folder: embedded files must lie inside it.
        problems.extend(embeds_outside(&dir, &name));
        if !dir.join("README.md").is_file() {
            problems.push(format!("crates/{name}: no README.md (crates.io page)"));
        }
        // Version numbers belong in [workspace.dependencies].
        for section in ["dependencies", "dev-dependencies"] {
            if let Some(deps) = value.get(section).and_then(|d| d.as_table()) {
                for (dep, spec) in deps {
                    let inherits = spec.get("workspace").and_then(|w| w.as_bool()) == Some(true);
                    if !inherits {
                        problems.push(format!(
                            "crates/{name}: [{section}] `{dep}` does not use `workspace = true`"
                        ));
                    }
                }
            }
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} tidy problem(s):\n  {}",
            problems.len(),
            problems.join("\n  ")
        ))
    }
}

/// `include_str!`/`include_bytes!` paths in `dir/src` that resolve outside `dir` (or to no
/// file): `cargo package` would ship a crate that does not build.
fn embeds_outside(dir: &Path, name: &str) -> Vec<String> {
    let mut problems = Vec::new();
    let Ok(crate_dir) = dir.canonicalize() else {
        return problems;
    };
    let mut stack = vec![dir.join("src")];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let path = e.path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().and_then(|x| x.to_str()) != Some("rs") {
                continue;
            }
            let Ok(src) = std::fs::read_to_string(&path) else {
                continue;
            };
            for mac in ["include_str!(\"", "include_bytes!(\""] {
                for (at, _) in src.match_indices(mac) {
                    let rest = &src[at + mac.len()..];
                    let Some(end) = rest.find('"') else { continue };
                    let target = path.parent().unwrap_or(dir).join(&rest[..end]);
                    let inside = target
                        .canonicalize()
                        .is_ok_and(|t| t.starts_with(&crate_dir));
                    if !inside {
                        let shown = path.strip_prefix(dir).unwrap_or(&path);
                        problems.push(format!(
                            "crates/{name}/{}: embeds `{}`, outside the crate (move it to crates/{name}/data/)",
                            shown.display(),
                            &rest[..end]
                        ));
                    }
                }
            }
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    #[test]
    fn an_embed_outside_the_crate_is_named() {
        let root = std::env::temp_dir().join(format!("railnoise-tidy-{}", std::process::id()));
        let src = root.join("c/src");
        std::fs::create_dir_all(&src).unwrap();
        std::fs::write(root.join("outside.csv"), "x").unwrap();
        std::fs::create_dir_all(root.join("c/data")).unwrap();
        std::fs::write(root.join("c/data/inside.csv"), "x").unwrap();
        std::fs::write(
            src.join("lib.rs"),
            "const A: &str = include_str!(\"../data/inside.csv\");\n\
             const B: &str = include_str!(\"../../outside.csv\");\n",
        )
        .unwrap();
        let p = super::embeds_outside(&root.join("c"), "c");
        let _ = std::fs::remove_dir_all(&root);
        assert_eq!(p.len(), 1, "{p:?}");
        assert!(p[0].contains("../../outside.csv"), "{p:?}");
    }

    #[test]
    fn workspace_is_tidy() {
        if let Err(e) = super::run(&super::workspace_root()) {
            panic!("{e}");
        }
    }
}
