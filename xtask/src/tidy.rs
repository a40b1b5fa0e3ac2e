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
    let table = std::fs::read_to_string(root.join("docs/architecture.md"))
        .map(|text| dependency_table(&text))
        .map_err(|e| format!("docs/architecture.md: {e}"))?;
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
        problems.extend(dependencies_against_table(&name, &value, &table));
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

/// What a crate's row of the crate table in `docs/architecture.md` allows it to depend on.
#[derive(Debug, PartialEq)]
enum Allowed {
    /// "all": any workspace crate (the front ends).
    All,
    /// Exactly these workspace crates (full package names).
    Only(std::collections::BTreeSet<String>),
}

/// The crate table of `docs/architecture.md` (`| crate | owns | depends on |`): per crate
/// (package name), the workspace crates its "depends on" cell names. The cell lists short
/// names (`core, mesh`) separated by commas; a parenthesis explains one, text after `;`
/// names outside crates, `—` is none and `all` is every crate.
fn dependency_table(text: &str) -> std::collections::BTreeMap<String, Allowed> {
    let mut table = std::collections::BTreeMap::new();
    let mut in_table = false;
    for line in text.lines() {
        let cells: Vec<&str> = line
            .trim()
            .trim_matches('|')
            .split('|')
            .map(str::trim)
            .collect();
        if cells.len() == 3 && cells[0] == "crate" && cells[2] == "depends on" {
            in_table = true;
            continue;
        }
        if !in_table {
            continue;
        }
        if !line.trim_start().starts_with('|') {
            break;
        }
        if cells.len() != 3 || cells[0].starts_with("---") {
            continue;
        }
        let name = cells[0].trim_matches('`').to_string();
        let own = cells[2].split(';').next().unwrap_or_default();
        // drop the explanations in parentheses
        let mut plain = String::new();
        let mut depth = 0usize;
        for c in own.chars() {
            match c {
                '(' => depth += 1,
                ')' => depth = depth.saturating_sub(1),
                _ if depth == 0 => plain.push(c),
                _ => {}
            }
        }
        let plain = plain.trim();
        let allowed = if plain == "all" {
            Allowed::All
        } else {
            Allowed::Only(
                plain
                    .split(',')
                    .map(str::trim)
                    .filter(|d| !d.is_empty() && *d != "—")
                    .map(|d| format!("railnoise-{d}"))
                    .collect(),
            )
        };
        table.insert(name, allowed);
    }
    table
}

/// The workspace crates `manifest` depends on (its `[dependencies]`, not dev-dependencies)
/// against its row of the crate table: every one named there, and every one named used.
fn dependencies_against_table(
    name: &str,
    manifest: &toml::Table,
    table: &std::collections::BTreeMap<String, Allowed>,
) -> Vec<String> {
    let used: std::collections::BTreeSet<String> = manifest
        .get("dependencies")
        .and_then(|d| d.as_table())
        .map(|d| {
            d.keys()
                .filter(|k| k.starts_with("railnoise"))
                .cloned()
                .collect()
        })
        .unwrap_or_default();
    match table.get(name) {
        None => vec![format!(
            "crates/{name}: no row in the crate table of docs/architecture.md"
        )],
        Some(Allowed::All) => Vec::new(),
        Some(Allowed::Only(listed)) => {
            let mut problems = Vec::new();
            for d in used.difference(listed) {
                problems.push(format!(
                    "crates/{name}: depends on `{d}`, which its row in docs/architecture.md does not list"
                ));
            }
            for d in listed.difference(&used) {
                problems.push(format!(
                    "crates/{name}: docs/architecture.md lists `{d}`, which Cargo.toml does not depend on"
                ));
            }
            problems
        }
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
    fn the_dependency_table_is_read_and_compared() {
        let text = "intro\n\n| crate | owns | depends on |\n|---|---|---|\n\
                    | `railnoise-core` | words | — |\n\
                    | `railnoise-lighthill` | x, y | core, flow (snapshot types), fem; roxmltree |\n\
                    | `railnoise` | all of it | all |\n\nafter | a | b |\n";
        let table = super::dependency_table(text);
        assert_eq!(table.len(), 3, "{table:?}");
        let manifest: toml::Table = "[dependencies]\nrailnoise-core.workspace = true\n\
                                     railnoise-mesh.workspace = true\nroxmltree.workspace = true\n"
            .parse()
            .unwrap();
        let p = super::dependencies_against_table("railnoise-lighthill", &manifest, &table);
        assert_eq!(p.len(), 3, "{p:?}");
        assert!(p[0].contains("`railnoise-mesh`"), "{p:?}");
        assert!(
            p[1].contains("`railnoise-fem`") && p[2].contains("`railnoise-flow`"),
            "{p:?}"
        );
        assert!(super::dependencies_against_table("railnoise", &manifest, &table).is_empty());
        let none = super::dependencies_against_table("railnoise-core", &manifest, &table);
        assert_eq!(none.len(), 2, "{none:?}");
        assert_eq!(
            super::dependencies_against_table("railnoise-new", &manifest, &table).len(),
            1
        );
    }

    #[test]
    fn workspace_is_tidy() {
        if let Err(e) = super::run(&super::workspace_root()) {
            panic!("{e}");
        }
    }
}
