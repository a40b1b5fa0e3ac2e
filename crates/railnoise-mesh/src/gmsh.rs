//! Gmsh MSH 4.1 import (ASCII and binary) and ASCII export.
//!
//! Physical groups become named regions (elements of the highest dimension), face sets
//! (one dimension lower) and node sets (points); ids are the physical tags, names come
//! from `$PhysicalNames` (or `physical_<tag>`). Highest-dimension elements outside any
//! physical group form regions `entity_<tag>`; lower-dimension ones outside groups are
//! skipped. Node orderings are converted to this crate's ([`crate::cell`]).

use std::collections::HashMap;
use std::path::Path;

use crate::cell::CellType;
use crate::error::MeshError;
use crate::mesh::{CellBlock, Mesh};

/// Read a `.msh` file (format 4.1, ASCII or binary).
pub fn read_msh(path: &Path) -> Result<Mesh, MeshError> {
    let bytes = std::fs::read(path).map_err(|e| MeshError::io(path, e))?;
    let name = path.display().to_string();
    parse_msh(&bytes, &name)
}

/// Parse the bytes of a `.msh` file; `file` names it in errors.
pub fn parse_msh(bytes: &[u8], file: &str) -> Result<Mesh, MeshError> {
    let mut r = Reader {
        b: bytes,
        pos: 0,
        last: 0,
        file,
        binary: false,
        swap: false,
    };
    let mut physical_names: HashMap<(i32, i32), String> = HashMap::new();
    // entity (dim, tag) → physical tags
    let mut entity_phys: HashMap<(i32, i32), Vec<i32>> = HashMap::new();
    let mut node_index: HashMap<u64, usize> = HashMap::new();
    let mut nodes: Vec<[f64; 3]> = Vec::new();
    // (dim, entity tag, cell type, connectivity as node indices)
    let mut elem_blocks: Vec<(i32, i32, CellType, Vec<usize>, usize)> = Vec::new();
    let mut saw_format = false;
    while let Some(line) = r.next_line_opt() {
        let line = line.trim().to_string();
        if line.is_empty() {
            continue;
        }
        match line.as_str() {
            "$MeshFormat" => {
                let l = r.line()?;
                let t: Vec<&str> = l.split_whitespace().collect();
                if t.len() < 3 || t[0] != "4.1" {
                    return Err(r.err_line(format!(
                        "unsupported MSH format {}; only version 4.1 is read",
                        railnoise_core::fmt::quote_input(l.trim())
                    )));
                }
                r.binary = t[1] == "1";
                if r.binary {
                    if t[2] != "8" {
                        return Err(r.err_line(format!("data size {} unsupported (need 8)", t[2])));
                    }
                    let one = r.bytes(4)?;
                    let v = i32::from_le_bytes([one[0], one[1], one[2], one[3]]);
                    r.swap = v != 1;
                    if r.swap && i32::from_be_bytes([one[0], one[1], one[2], one[3]]) != 1 {
                        return Err(r.err_bin("bad endianness marker".into()));
                    }
                    r.skip_newline();
                }
                r.expect_end("$EndMeshFormat")?;
                saw_format = true;
            }
            "$PhysicalNames" => {
                let n = r.line_usize()?;
                for _ in 0..n {
                    let l = r.line()?;
                    let mut it = l.splitn(3, char::is_whitespace);
                    let dim = parse_i32(it.next(), &r)?;
                    let tag = parse_i32(it.next(), &r)?;
                    let name = it.next().unwrap_or("").trim().trim_matches('"').to_string();
                    physical_names.insert((dim, tag), name);
                }
                r.expect_end("$EndPhysicalNames")?;
            }
            "$Entities" => {
                if !saw_format {
                    return Err(r.err_line("$Entities before $MeshFormat".into()));
                }
                let counts: Vec<u64> = if r.binary {
                    (0..4).map(|_| r.size_t()).collect::<Result<_, _>>()?
                } else {
                    r.line_numbers()?
                };
                if counts.len() < 4 {
                    return Err(r.err_line("expected 4 entity counts".into()));
                }
                let mut tokens = Tokens::new(&mut r);
                for dim in 0..4 {
                    for _ in 0..counts[dim] {
                        let tag = tokens.int()?;
                        let nbox = if dim == 0 { 3 } else { 6 };
                        for _ in 0..nbox {
                            tokens.double()?;
                        }
                        let np = tokens.size()?;
                        let mut phys = Vec::new();
                        for _ in 0..np {
                            phys.push(tokens.int()?);
                        }
                        if dim > 0 {
                            let nb = tokens.size()?;
                            for _ in 0..nb {
                                tokens.int()?;
                            }
                        }
                        entity_phys.insert((dim as i32, tag), phys);
                    }
                }
                tokens.finish()?;
                r.expect_end("$EndEntities")?;
            }
            "$Nodes" => {
                let mut tokens = Tokens::new(&mut r);
                let n_blocks = tokens.size()?;
                let n_nodes = tokens.size()?;
                tokens.size()?;
                tokens.size()?;
                // a header may claim any count: estimate coordinates + tag map first
                railnoise_core::check_memory(
                    &format!("the {n_nodes} nodes of {file}"),
                    n_nodes as f64 * (24.0 + 32.0),
                    "a coarser mesh",
                )?;
                nodes.reserve(n_nodes.min(100_000_000) as usize);
                for _ in 0..n_blocks {
                    let _dim = tokens.int()?;
                    let _tag = tokens.int()?;
                    let parametric = tokens.int()?;
                    let n = tokens.size()?;
                    let mut tags = Vec::with_capacity(n.min(100_000_000) as usize);
                    for _ in 0..n {
                        tags.push(tokens.size()?);
                    }
                    for t in tags {
                        let p = [tokens.double()?, tokens.double()?, tokens.double()?];
                        if parametric != 0 {
                            return Err(tokens.error(
                                "parametric node coordinates are not supported; save without them"
                                    .into(),
                            ));
                        }
                        if node_index.insert(t, nodes.len()).is_some() {
                            return Err(tokens.error(format!("node tag {t} appears twice")));
                        }
                        nodes.push(p);
                    }
                }
                tokens.finish()?;
                r.expect_end("$EndNodes")?;
            }
            "$Elements" => {
                let mut tokens = Tokens::new(&mut r);
                let n_blocks = tokens.size()?;
                tokens.size()?;
                tokens.size()?;
                tokens.size()?;
                for _ in 0..n_blocks {
                    let dim = tokens.int()?;
                    let tag = tokens.int()?;
                    let etype = tokens.int()?;
                    let n = tokens.size()?;
                    let ct = match CellType::from_gmsh_id(etype as u32) {
                        Some(c) => c,
                        None if etype == 15 => {
                            // points: keep for node sets
                            let mut conn = Vec::new();
                            for _ in 0..n {
                                tokens.size()?;
                                let t = tokens.size()?;
                                conn.push(node_of(&tokens, &node_index, dim, tag, t)?);
                            }
                            elem_blocks.push((0, tag, CellType::Line2, conn, 1));
                            continue;
                        }
                        None => {
                            return Err(tokens.error(format!(
                                "unsupported Gmsh element type {etype} (supported: lines, tri3/6, quad4/8/9, tet4/10, hex8/20/27, prism6/15, points)"
                            )))
                        }
                    };
                    let npc = ct.n_nodes();
                    let mut conn = Vec::with_capacity((n.min(50_000_000) as usize) * npc);
                    let perm = ct.from_gmsh_permutation();
                    let mut buf = vec![0usize; npc];
                    for _ in 0..n {
                        tokens.size()?;
                        for b in buf.iter_mut() {
                            let t = tokens.size()?;
                            // Resolved here, where the token's line (or byte offset) is known.
                            *b = node_of(&tokens, &node_index, dim, tag, t)?;
                        }
                        match perm {
                            Some(p) => conn.extend(p.iter().map(|&i| buf[i])),
                            None => conn.extend_from_slice(&buf),
                        }
                    }
                    elem_blocks.push((dim, tag, ct, conn, npc));
                }
                tokens.finish()?;
                r.expect_end("$EndElements")?;
            }
            s if s.starts_with('$') => {
                // skip unknown sections ($Periodic, $NodeData, ...) in ASCII files
                let end = format!("$End{}", &s[1..]);
                if r.binary {
                    return Err(r.err_line(format!(
                        "section {s} cannot be skipped in a binary file; save without it"
                    )));
                }
                loop {
                    match r.next_line_opt() {
                        Some(l) if l.trim() == end => break,
                        Some(_) => {}
                        None => return Err(r.err_line(format!("missing {end}"))),
                    }
                }
            }
            other => {
                return Err(r.err_line(format!(
                    "unexpected line {}",
                    railnoise_core::fmt::quote_input(other)
                )));
            }
        }
    }
    if !saw_format {
        return Err(MeshError::Parse {
            file: file.into(),
            line: 1,
            message: "no $MeshFormat section: not a Gmsh file".into(),
        });
    }
    build(nodes, elem_blocks, &entity_phys, &physical_names)
}

/// The node index of Gmsh node tag `t` in an element of entity (`dim`, `tag`); `$Nodes` comes
/// before `$Elements` in MSH 4.1, so an unknown tag is an error at the token that names it.
fn node_of(
    tokens: &Tokens<'_, '_>,
    node_index: &HashMap<u64, usize>,
    dim: i32,
    tag: i32,
    t: u64,
) -> Result<usize, MeshError> {
    node_index.get(&t).copied().ok_or_else(|| {
        let hint = if node_index.is_empty() {
            " (no $Nodes section before $Elements)"
        } else {
            ""
        };
        tokens.error(format!(
            "element of entity ({dim}, {tag}) refers to unknown node tag {t}{hint}"
        ))
    })
}

fn build(
    nodes: Vec<[f64; 3]>,
    blocks: Vec<(i32, i32, CellType, Vec<usize>, usize)>,
    entity_phys: &HashMap<(i32, i32), Vec<i32>>,
    names: &HashMap<(i32, i32), String>,
) -> Result<Mesh, MeshError> {
    let max_dim = blocks.iter().map(|b| b.0).max().unwrap_or(0);
    let mut mesh = Mesh::new();
    mesh.nodes = nodes;
    // group → (dim, blocks)
    let mut groups: Vec<((i32, i32), Vec<CellBlock>)> = Vec::new();
    let mut points: Vec<((i32, i32), Vec<usize>)> = Vec::new();
    for (dim, tag, ct, conn, _) in blocks {
        let idx = conn;
        let phys = entity_phys.get(&(dim, tag)).cloned().unwrap_or_default();
        let keys: Vec<(i32, i32)> = if phys.is_empty() {
            if dim == max_dim {
                vec![(dim, -tag)]
            } else {
                vec![]
            }
        } else if dim == max_dim {
            vec![(dim, phys[0])]
        } else {
            phys.iter().map(|&p| (dim, p)).collect()
        };
        for key in keys {
            if dim == 0 {
                match points.iter_mut().find(|g| g.0 == key) {
                    Some(g) => g.1.extend_from_slice(&idx),
                    None => points.push((key, idx.clone())),
                }
                continue;
            }
            let p = match groups.iter().position(|g| g.0 == key) {
                Some(p) => p,
                None => {
                    groups.push((key, Vec::new()));
                    groups.len() - 1
                }
            };
            {
                let g = &mut groups[p].1;
                match g.iter_mut().find(|b| b.cell_type == ct) {
                    Some(b) => b.connectivity.extend_from_slice(&idx),
                    None => g.push(CellBlock::new(ct, idx.clone())),
                }
            }
        }
    }
    let max_phys = groups.iter().map(|g| g.0 .1).max().unwrap_or(0).max(0) as u32;
    let mut extra = max_phys;
    for ((dim, tag), bl) in groups {
        let (name, id) = if tag < 0 {
            extra += 1;
            (format!("entity_{}", -tag), extra)
        } else {
            (
                names
                    .get(&(dim, tag))
                    .cloned()
                    .unwrap_or_else(|| format!("physical_{tag}")),
                tag as u32,
            )
        };
        if dim == max_dim {
            mesh.add_region(&name, bl)?;
            if let Some(r) = mesh.regions.last_mut() {
                r.id = id;
            }
        } else {
            mesh.add_face_set(&name, bl)?;
            if let Some(f) = mesh.face_sets.last_mut() {
                f.id = id;
            }
        }
    }
    for ((dim, tag), idx) in points {
        let name = names
            .get(&(dim, tag))
            .cloned()
            .unwrap_or_else(|| format!("physical_{tag}"));
        mesh.add_node_set(&name, idx)?;
        if let Some(s) = mesh.node_sets.last_mut() {
            s.id = tag.max(0) as u32;
        }
    }
    mesh.check()?;
    Ok(mesh)
}

fn parse_i32(t: Option<&str>, r: &Reader<'_>) -> Result<i32, MeshError> {
    t.and_then(|s| s.trim().parse().ok()).ok_or_else(|| {
        r.err_line(format!(
            "expected an integer, got {}",
            railnoise_core::fmt::quote_input(t.unwrap_or(""))
        ))
    })
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
    /// Start of the last line or token read (for error line numbers).
    last: usize,
    file: &'a str,
    binary: bool,
    swap: bool,
}

impl<'a> Reader<'a> {
    fn line_no(&self) -> usize {
        self.b[..self.last.min(self.b.len())]
            .iter()
            .filter(|&&c| c == b'\n')
            .count()
            + 1
    }

    fn err_line(&self, message: String) -> MeshError {
        MeshError::Parse {
            file: self.file.into(),
            line: self.line_no(),
            message,
        }
    }

    fn err_bin(&self, message: String) -> MeshError {
        MeshError::ParseBinary {
            file: self.file.into(),
            offset: self.pos,
            message,
        }
    }

    fn next_line_opt(&mut self) -> Option<String> {
        if self.pos >= self.b.len() {
            return None;
        }
        let start = self.pos;
        self.last = start;
        let end = self.b[start..]
            .iter()
            .position(|&c| c == b'\n')
            .map_or(self.b.len(), |p| start + p);
        self.pos = (end + 1).min(self.b.len());
        Some(String::from_utf8_lossy(&self.b[start..end]).into_owned())
    }

    fn line(&mut self) -> Result<String, MeshError> {
        self.next_line_opt()
            .ok_or_else(|| self.err_line("unexpected end of file".into()))
    }

    fn line_numbers(&mut self) -> Result<Vec<u64>, MeshError> {
        let l = self.line()?;
        l.split_whitespace()
            .map(|t| {
                t.parse::<u64>().map_err(|_| {
                    self.err_line(format!(
                        "expected a count, got {}",
                        railnoise_core::fmt::quote_input(t)
                    ))
                })
            })
            .collect()
    }

    fn line_usize(&mut self) -> Result<usize, MeshError> {
        let v = self.line_numbers()?;
        v.first()
            .map(|&x| x as usize)
            .ok_or_else(|| self.err_line("expected a count".into()))
    }

    fn skip_newline(&mut self) {
        if self.b.get(self.pos) == Some(&b'\n') {
            self.pos += 1;
        }
    }

    fn expect_end(&mut self, end: &str) -> Result<(), MeshError> {
        loop {
            let l = self.line()?;
            let t = l.trim();
            if t.is_empty() {
                continue;
            }
            if t == end {
                return Ok(());
            }
            return Err(self.err_line(format!(
                "expected {end}, found {}",
                railnoise_core::fmt::quote_input(t)
            )));
        }
    }

    fn bytes(&mut self, n: usize) -> Result<&'a [u8], MeshError> {
        if self.pos + n > self.b.len() {
            return Err(self.err_bin(format!("truncated: needed {n} more bytes")));
        }
        let s = &self.b[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn size_t(&mut self) -> Result<u64, MeshError> {
        let s = self.bytes(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(s);
        Ok(if self.swap {
            u64::from_be_bytes(a)
        } else {
            u64::from_le_bytes(a)
        })
    }

    fn int(&mut self) -> Result<i32, MeshError> {
        let s = self.bytes(4)?;
        let mut a = [0u8; 4];
        a.copy_from_slice(s);
        Ok(if self.swap {
            i32::from_be_bytes(a)
        } else {
            i32::from_le_bytes(a)
        })
    }

    fn double(&mut self) -> Result<f64, MeshError> {
        let s = self.bytes(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(s);
        Ok(if self.swap {
            f64::from_be_bytes(a)
        } else {
            f64::from_le_bytes(a)
        })
    }
}

/// Reads numbers from an ASCII section (whitespace-separated, across lines) or a binary
/// one (fixed-width little/big-endian values).
struct Tokens<'r, 'a> {
    r: &'r mut Reader<'a>,
}

impl<'r, 'a> Tokens<'r, 'a> {
    fn new(r: &'r mut Reader<'a>) -> Self {
        Tokens { r }
    }

    fn error(&self, message: String) -> MeshError {
        if self.r.binary {
            self.r.err_bin(message)
        } else {
            self.r.err_line(message)
        }
    }

    fn token(&mut self) -> Result<&'a str, MeshError> {
        let b = self.r.b;
        while self.r.pos < b.len() && b[self.r.pos].is_ascii_whitespace() {
            self.r.pos += 1;
        }
        let start = self.r.pos;
        self.r.last = start;
        while self.r.pos < b.len() && !b[self.r.pos].is_ascii_whitespace() {
            self.r.pos += 1;
        }
        if start == self.r.pos {
            return Err(self.r.err_line("unexpected end of file".into()));
        }
        let t = std::str::from_utf8(&b[start..self.r.pos])
            .map_err(|_| self.r.err_line("non-UTF-8 text in an ASCII section".into()))?;
        if t.starts_with('$') {
            self.r.pos = start;
            return Err(self.r.err_line(format!(
                "section ended early at {}",
                railnoise_core::fmt::quote_input(t)
            )));
        }
        Ok(t)
    }

    fn size(&mut self) -> Result<u64, MeshError> {
        if self.r.binary {
            return self.r.size_t();
        }
        let t = self.token()?;
        t.parse::<u64>().map_err(|_| {
            self.r.err_line(format!(
                "expected a non-negative integer, got {}",
                railnoise_core::fmt::quote_input(t)
            ))
        })
    }

    fn int(&mut self) -> Result<i32, MeshError> {
        if self.r.binary {
            return self.r.int();
        }
        let t = self.token()?;
        t.parse::<i32>().map_err(|_| {
            self.r.err_line(format!(
                "expected an integer, got {}",
                railnoise_core::fmt::quote_input(t)
            ))
        })
    }

    fn double(&mut self) -> Result<f64, MeshError> {
        if self.r.binary {
            return self.r.double();
        }
        let t = self.token()?;
        t.parse::<f64>().map_err(|_| {
            self.r.err_line(format!(
                "expected a number, got {}",
                railnoise_core::fmt::quote_input(t)
            ))
        })
    }

    /// End of the section's data: move to the start of the next line.
    fn finish(self) -> Result<(), MeshError> {
        let b = self.r.b;
        while self.r.pos < b.len() && b[self.r.pos] != b'\n' {
            if !b[self.r.pos].is_ascii_whitespace() && !self.r.binary {
                return Err(self
                    .r
                    .err_line("unexpected data at the end of a section".into()));
            }
            self.r.pos += 1;
        }
        self.r.skip_newline();
        Ok(())
    }
}

/// Write a mesh as an ASCII MSH 4.1 file: one entity per region, face set and node set,
/// each its own physical group (ids and names kept), node ordering converted to Gmsh's.
pub fn write_msh(mesh: &Mesh, path: &Path) -> Result<(), MeshError> {
    let text = msh_string(mesh)?;
    std::fs::write(path, text).map_err(|e| MeshError::io(path, e))
}

/// The ASCII MSH 4.1 text of [`write_msh`].
pub fn msh_string(mesh: &Mesh) -> Result<String, MeshError> {
    use std::fmt::Write;
    mesh.check()?;
    let dim = mesh.dim() as i32;
    let mut s = String::new();
    let w = |s: &mut String, t: std::fmt::Arguments<'_>| {
        let _ = s.write_fmt(t);
    };
    w(
        &mut s,
        format_args!("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"),
    );
    let n_groups = mesh.regions.len() + mesh.face_sets.len() + mesh.node_sets.len();
    w(&mut s, format_args!("$PhysicalNames\n{n_groups}\n"));
    for r in &mesh.regions {
        w(&mut s, format_args!("{dim} {} \"{}\"\n", r.id, r.name));
    }
    for f in &mesh.face_sets {
        w(
            &mut s,
            format_args!("{} {} \"{}\"\n", dim - 1, f.id, f.name),
        );
    }
    for n in &mesh.node_sets {
        w(&mut s, format_args!("0 {} \"{}\"\n", n.id, n.name));
    }
    w(&mut s, format_args!("$EndPhysicalNames\n"));
    // entities: tag = running number per dimension
    let mut counts = [0usize; 4];
    counts[0] = mesh.node_sets.len();
    counts[dim.max(1) as usize - 1] += mesh.face_sets.len();
    counts[dim.max(0) as usize] += mesh.regions.len();
    w(
        &mut s,
        format_args!(
            "$Entities\n{} {} {} {}\n",
            counts[0], counts[1], counts[2], counts[3]
        ),
    );
    let (lo, hi) = mesh.bounding_box();
    for (i, n) in mesh.node_sets.iter().enumerate() {
        let p = n.nodes.first().map_or([0.0; 3], |&k| mesh.nodes[k]);
        w(
            &mut s,
            format_args!("{} {} {} {} 1 {}\n", i + 1, p[0], p[1], p[2], n.id),
        );
    }
    let bbox = format!(
        "{} {} {} {} {} {}",
        lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
    );
    let mut entities: Vec<(i32, usize, u32, &Vec<CellBlock>)> = Vec::new();
    for (i, f) in mesh.face_sets.iter().enumerate() {
        entities.push((dim - 1, i + 1, f.id, &f.blocks));
    }
    for (i, r) in mesh.regions.iter().enumerate() {
        entities.push((dim, i + 1, r.id, &r.blocks));
    }
    entities.sort_by_key(|e| e.0);
    for (_, tag, id, _) in &entities {
        w(&mut s, format_args!("{tag} {bbox} 1 {id} 0\n"));
    }
    w(&mut s, format_args!("$EndEntities\n"));
    let n = mesh.n_nodes();
    w(&mut s, format_args!("$Nodes\n1 {n} 1 {n}\n{dim} 1 0 {n}\n"));
    for i in 1..=n {
        w(&mut s, format_args!("{i}\n"));
    }
    for p in &mesh.nodes {
        w(&mut s, format_args!("{} {} {}\n", p[0], p[1], p[2]));
    }
    w(&mut s, format_args!("$EndNodes\n"));
    let mut n_blocks = mesh.node_sets.len();
    let mut n_elems: usize = mesh.node_sets.iter().map(|n| n.nodes.len()).sum();
    for (_, _, _, bl) in &entities {
        n_blocks += bl.len();
        n_elems += bl.iter().map(CellBlock::len).sum::<usize>();
    }
    w(
        &mut s,
        format_args!("$Elements\n{n_blocks} {n_elems} 1 {n_elems}\n"),
    );
    let mut tag = 0usize;
    for (i, ns) in mesh.node_sets.iter().enumerate() {
        w(&mut s, format_args!("0 {} 15 {}\n", i + 1, ns.nodes.len()));
        for &k in &ns.nodes {
            tag += 1;
            w(&mut s, format_args!("{tag} {}\n", k + 1));
        }
    }
    for (d, etag, _, bl) in &entities {
        for b in bl.iter() {
            let ct = b.cell_type;
            w(
                &mut s,
                format_args!("{d} {etag} {} {}\n", ct.gmsh_id(), b.len()),
            );
            // inverse of the import permutation: gmsh node p[i] is our node i
            let perm = ct.from_gmsh_permutation();
            let mut g = vec![0usize; ct.n_nodes()];
            for c in b.cells() {
                tag += 1;
                match perm {
                    Some(p) => {
                        for (i, &pi) in p.iter().enumerate() {
                            g[pi] = c[i];
                        }
                    }
                    None => g.copy_from_slice(c),
                }
                w(&mut s, format_args!("{tag}"));
                for k in &g {
                    w(&mut s, format_args!(" {}", k + 1));
                }
                w(&mut s, format_args!("\n"));
            }
        }
    }
    w(&mut s, format_args!("$EndElements\n"));
    Ok(s)
}
