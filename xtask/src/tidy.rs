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
        problems.extend(import_circles(&dir, &name));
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

/// Import circles between the modules of one crate: the module graph of `dir/src` (every
/// `.rs` file but the roots `lib.rs`/`main.rs` and `src/bin/`), with an edge from a file's
/// module to the module a path names — `crate::m…` (in `use` trees and in code), `super::m…`
/// and `use super::{..}` — resolved to the longest prefix that is a file's module. A path
/// that resolves to the crate root (an item of `lib.rs`, a re-export) is not an edge, nor
/// is a parent naming its own children by relative path. Each strongly connected component
/// with more than one module is reported with one circle through it and where each of its
/// edges is written.
fn import_circles(dir: &Path, name: &str) -> Vec<String> {
    let src = dir.join("src");
    let mut files = Vec::new();
    let mut stack = vec![src.clone()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let path = e.path();
            if path.is_dir() {
                if path != src.join("bin") {
                    stack.push(path);
                }
            } else if path.extension().and_then(|x| x.to_str()) == Some("rs") {
                files.push(path);
            }
        }
    }
    // module path of each file ("a::b"); the roots are ""
    let module_of = |path: &Path| -> Vec<String> {
        let rel = path.strip_prefix(&src).unwrap_or(path);
        let mut parts: Vec<String> = rel
            .iter()
            .map(|s| s.to_string_lossy().into_owned())
            .collect();
        if let Some(last) = parts.pop() {
            let stem = last.trim_end_matches(".rs").to_string();
            let root = parts.is_empty() && (stem == "lib" || stem == "main");
            if stem != "mod" && !root {
                parts.push(stem);
            }
        }
        parts
    };
    let modules: std::collections::BTreeSet<Vec<String>> = files
        .iter()
        .map(|f| module_of(f))
        .filter(|m| !m.is_empty())
        .collect();
    // edges: from → to → first place written
    let mut edges: std::collections::BTreeMap<
        Vec<String>,
        std::collections::BTreeMap<Vec<String>, String>,
    > = std::collections::BTreeMap::new();
    files.sort();
    for file in &files {
        let from = module_of(file);
        if from.is_empty() {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(file) else {
            continue;
        };
        let shown = file.strip_prefix(dir).unwrap_or(file).display().to_string();
        for (line, scope, path) in module_paths(&text, &from) {
            let resolved = match path.first().map(String::as_str) {
                Some("crate") => path[1..].to_vec(),
                Some("super") => {
                    let mut base = scope.clone();
                    let mut rest = &path[..];
                    while rest.first().map(String::as_str) == Some("super") {
                        if base.pop().is_none() {
                            break;
                        }
                        rest = &rest[1..];
                    }
                    base.extend(rest.iter().cloned());
                    base
                }
                _ => continue,
            };
            // the longest prefix that is a file's module; the root is no edge
            let Some(to) = (1..=resolved.len())
                .rev()
                .map(|k| resolved[..k].to_vec())
                .find(|p| modules.contains(p))
            else {
                continue;
            };
            if to == from {
                continue;
            }
            edges
                .entry(from.clone())
                .or_default()
                .entry(to)
                .or_insert_with(|| format!("{shown}:{line} `{}`", path.join("::")));
        }
    }
    let names: Vec<&Vec<String>> = modules.iter().collect();
    let index = |m: &Vec<String>| names.iter().position(|n| *n == m);
    let adjacency: Vec<Vec<usize>> = names
        .iter()
        .map(|m| {
            edges
                .get(*m)
                .map(|t| t.keys().filter_map(index).collect())
                .unwrap_or_default()
        })
        .collect();
    let mut problems = Vec::new();
    for component in strongly_connected(&adjacency) {
        if component.len() < 2 {
            continue;
        }
        let circle = circle_through(&adjacency, &component);
        let shown: Vec<String> = circle.iter().map(|&i| names[i].join("::")).collect();
        let evidence: Vec<String> = circle
            .windows(2)
            .filter_map(|w| edges.get(names[w[0]])?.get(names[w[1]]).cloned())
            .collect();
        let mut members: Vec<String> = component.iter().map(|&i| names[i].join("::")).collect();
        members.sort();
        problems.push(format!(
            "crates/{name}: import circle {} (modules {{{}}}; {})",
            shown.join(" → "),
            members.join(", "),
            evidence.join(", ")
        ));
    }
    problems.sort();
    problems
}

/// Tarjan's strongly connected components of a directed graph.
fn strongly_connected(adjacency: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        adjacency: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        components: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State<'_>, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for &w in &s.adjacency[v] {
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                component.push(w);
                if w == v {
                    break;
                }
            }
            s.components.push(component);
        }
    }
    let n = adjacency.len();
    let mut s = State {
        adjacency,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        components: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.components
}

/// One shortest circle through the first node of `component`, inside it (breadth first):
/// the nodes from that node back to it.
fn circle_through(adjacency: &[Vec<usize>], component: &[usize]) -> Vec<usize> {
    let Some(&start) = component.iter().min() else {
        return Vec::new();
    };
    let mut parent: std::collections::BTreeMap<usize, usize> = std::collections::BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for &w in &adjacency[v] {
            if !component.contains(&w) {
                continue;
            }
            if w == start {
                let mut back = Vec::new();
                let mut at = v;
                while at != start {
                    back.push(at);
                    at = parent.get(&at).copied().unwrap_or(start);
                }
                back.reverse();
                let mut circle = vec![start];
                circle.extend(back);
                circle.push(start);
                return circle;
            }
            if let std::collections::btree_map::Entry::Vacant(e) = parent.entry(w) {
                e.insert(v);
                queue.push_back(w);
            }
        }
    }
    vec![start]
}

/// A token of Rust source, after comments and literals are dropped.
#[derive(Debug, Clone, PartialEq)]
enum Token {
    Ident(String),
    Punct(&'static str),
    Other,
}

/// The tokens of `text` with their 1-based line: identifiers, `::`, `{`, `}`, `,`, `;`, `*`,
/// `$`, `#`; everything else (literals, other punctuation) as `Other`.
fn tokens(text: &str) -> Vec<(usize, Token)> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line) = (0, 1);
    let at = |i: usize| c.get(i).copied().unwrap_or('\0');
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0usize;
            while i < c.len() {
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if c[i] == '\n' {
                        line += 1;
                    }
                    i += 1;
                }
            }
        } else if ch == '"' || ((ch == 'b' || ch == 'c') && at(i + 1) == '"') {
            i += if ch == '"' { 1 } else { 2 };
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    i += 1;
                }
                if at(i) == '\n' {
                    line += 1;
                }
                i += 1;
            }
            i += 1;
            out.push((line, Token::Other));
        } else if (ch == 'r' || ((ch == 'b' || ch == 'c') && at(i + 1) == 'r')) && {
            let j = if ch == 'r' { i + 1 } else { i + 2 };
            let mut k = j;
            while at(k) == '#' {
                k += 1;
            }
            at(k) == '"'
        } {
            // raw string r#"…"#
            let mut j = if ch == 'r' { i + 1 } else { i + 2 };
            let mut hashes = 0;
            while at(j) == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1;
            loop {
                if j >= c.len() {
                    break;
                }
                if c[j] == '"' && (0..hashes).all(|h| at(j + 1 + h) == '#') {
                    j += 1 + hashes;
                    break;
                }
                if c[j] == '\n' {
                    line += 1;
                }
                j += 1;
            }
            i = j;
            out.push((line, Token::Other));
        } else if ch == '\'' {
            // a char literal ('a', '\n', '\u{..}') or a lifetime ('a)
            if at(i + 1) == '\\' {
                i += 3;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if at(i + 2) == '\'' {
                i += 3;
            } else {
                i += 1;
                while at(i).is_alphanumeric() || at(i) == '_' {
                    i += 1;
                }
            }
            out.push((line, Token::Other));
        } else if ch.is_alphabetic() || ch == '_' {
            let mut j = i;
            if ch == 'r' && at(i + 1) == '#' {
                j += 2;
            }
            let start = j;
            while at(j).is_alphanumeric() || at(j) == '_' {
                j += 1;
            }
            out.push((line, Token::Ident(c[start..j].iter().collect())));
            i = j;
        } else if ch.is_ascii_digit() {
            while at(i).is_alphanumeric()
                || at(i) == '_'
                || at(i) == '.' && at(i + 1).is_ascii_digit()
            {
                i += 1;
            }
            out.push((line, Token::Other));
        } else {
            let punct = match ch {
                ':' if at(i + 1) == ':' => Some("::"),
                '{' => Some("{"),
                '}' => Some("}"),
                ',' => Some(","),
                ';' => Some(";"),
                '*' => Some("*"),
                '$' => Some("$"),
                _ => None,
            };
            match punct {
                Some(p) => {
                    i += p.len();
                    out.push((line, Token::Punct(p)));
                }
                None => {
                    i += 1;
                    out.push((line, Token::Other));
                }
            }
        }
    }
    out
}

/// The `crate::…` and `super::…` paths of one file of module `file_module`: (line, the
/// module the path is written in — the file's or an inline `mod x { }` inside it —, the
/// path's segments). `use` trees are expanded (`use crate::{a, b::c}` gives `crate::a`
/// and `crate::b::c`); `$crate` paths (macro bodies) are skipped.
fn module_paths(text: &str, file_module: &[String]) -> Vec<(usize, Vec<String>, Vec<String>)> {
    let t = tokens(text);
    let ident = |k: usize| match t.get(k) {
        Some((_, Token::Ident(s))) => Some(s.as_str()),
        _ => None,
    };
    let punct = |k: usize, p: &str| matches!(t.get(k), Some((_, Token::Punct(q))) if *q == p);
    let mut out = Vec::new();
    // inline modules: (name, brace depth at which it closes)
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let scope = |inline: &[(String, usize)]| {
        let mut s = file_module.to_vec();
        s.extend(inline.iter().map(|(n, _)| n.clone()));
        s
    };
    let mut k = 0;
    while k < t.len() {
        let line = t[k].0;
        if punct(k, "{") {
            depth += 1;
        } else if punct(k, "}") {
            if inline.last().is_some_and(|(_, d)| *d == depth) {
                inline.pop();
            }
            depth = depth.saturating_sub(1);
        } else if ident(k) == Some("mod") && ident(k + 1).is_some() && punct(k + 2, "{") {
            inline.push((ident(k + 1).unwrap_or_default().to_string(), depth + 1));
            depth += 1;
            k += 3;
            continue;
        } else if ident(k) == Some("use") {
            // parse the use tree up to `;`
            let mut end = k + 1;
            while end < t.len() && !punct(end, ";") {
                end += 1;
            }
            let mut paths = Vec::new();
            let tree = &t[k + 1..end];
            if !tree.iter().any(|(_, x)| *x == Token::Punct("$")) {
                use_tree(tree, &[], &mut paths);
            }
            let here = scope(&inline);
            for p in paths {
                if matches!(p.first().map(String::as_str), Some("crate" | "super")) {
                    out.push((line, here.clone(), p));
                }
            }
            k = end + 1;
            continue;
        } else if matches!(ident(k), Some("crate" | "super"))
            && punct(k + 1, "::")
            && !(k > 0 && punct(k - 1, "$"))
            && !(k > 0 && punct(k - 1, "::"))
        {
            let mut path = vec![ident(k).unwrap_or_default().to_string()];
            let mut j = k + 1;
            while punct(j, "::") {
                match ident(j + 1) {
                    Some(s) => path.push(s.to_string()),
                    None => break,
                }
                j += 2;
            }
            out.push((line, scope(&inline), path));
            k = j;
            continue;
        }
        k += 1;
    }
    out
}

/// Expand a `use` tree (the tokens between `use` and `;`) into full paths.
fn use_tree(t: &[(usize, Token)], prefix: &[String], out: &mut Vec<Vec<String>>) {
    let mut k = 0;
    let mut path = prefix.to_vec();
    while k < t.len() {
        match &t[k].1 {
            Token::Ident(s) if s == "as" => {
                // `a as b`: the path is a
                k += 2;
                continue;
            }
            Token::Ident(s) => path.push(s.clone()),
            Token::Punct("::") => {}
            Token::Punct("{") => {
                // split the group at top-level commas
                let mut depth = 0usize;
                let mut start = k + 1;
                let mut j = k + 1;
                while j < t.len() {
                    match t[j].1 {
                        Token::Punct("{") => depth += 1,
                        Token::Punct("}") if depth == 0 => break,
                        Token::Punct("}") => depth -= 1,
                        Token::Punct(",") if depth == 0 => {
                            use_tree(&t[start..j], &path, out);
                            start = j + 1;
                        }
                        _ => {}
                    }
                    j += 1;
                }
                use_tree(&t[start..j.min(t.len())], &path, out);
                return;
            }
            Token::Punct("*") => break,
            _ => {}
        }
        k += 1;
    }
    if path.len() > prefix.len() {
        out.push(path);
    }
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
    fn import_circles_are_found_and_re_exports_are_not_edges() {
        let root = std::env::temp_dir().join(format!("railnoise-circles-{}", std::process::id()));
        let src = root.join("c/src");
        std::fs::create_dir_all(src.join("n")).unwrap();
        let files = [
            // re-exports through the root are no edges
            ("lib.rs", "mod a; mod b; mod e; mod n;\npub use a::A;\n"),
            // a → b by a use tree, b → a by a `super::` path in code: one circle
            (
                "a.rs",
                "use crate::{b::{self, B}, Root};\npub struct A;\n\
                 // crate::e::E in a comment is no edge\nconst S: &str = \"crate::e::E\";\n",
            ),
            (
                "b.rs",
                "pub struct B;\nfn f() -> super::a::A { crate::A }\n",
            ),
            // e → a only, and its test module's `use super::*` is e itself
            (
                "e.rs",
                "use crate::a::A;\n#[cfg(test)]\nmod tests {\n    use super::*;\n}\n",
            ),
            // n (mod.rs) → n::m by a crate path, n::m → n by `use super::{..}`: a second circle
            (
                "n/mod.rs",
                "mod m;\nfn g() { crate::n::m::h() }\npub struct N;\n",
            ),
            ("n/m.rs", "use super::{N};\npub fn h() {}\n"),
        ];
        for (file, text) in files {
            std::fs::write(src.join(file), text).unwrap();
        }
        let p = super::import_circles(&root.join("c"), "c");
        let _ = std::fs::remove_dir_all(&root);
        assert_eq!(p.len(), 2, "{p:?}");
        assert!(p[0].contains("import circle a → b → a"), "{p:?}");
        assert!(p[0].contains("src/a.rs:1 `crate::b::self`"), "{p:?}");
        assert!(p[0].contains("src/b.rs:2 `super::a::A`"), "{p:?}");
        assert!(p[1].contains("import circle n → n::m → n"), "{p:?}");
        assert!(!p.iter().any(|x| x.contains(" e")), "{p:?}");
    }

    #[test]
    fn workspace_is_tidy() {
        if let Err(e) = super::run(&super::workspace_root()) {
            panic!("{e}");
        }
    }
}
