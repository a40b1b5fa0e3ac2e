//! A VTK series: a `.pvd` collection (or ParaView's JSON `.series`, of `.vtu` or `.vtm`
//! multiblock files, as OpenFOAM v1912's `foamToVTK` writes) of `.vtu` files (VTK XML unstructured grids) with a
//! velocity array `U` as cell or point data; ASCII, inline base64 (`binary`) or appended
//! (raw or base64) data, uncompressed. One file in memory at a time.

use std::path::{Path, PathBuf};

use crate::error::LighthillError;
use crate::external::{check_constant_step, VelocitySeries};

/// Where the velocity array lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Association {
    /// Cell data if the file has it, else point data.
    Auto,
    /// Point data (samples at the mesh points).
    Point,
    /// Cell data (samples at the cells' vertex averages).
    Cell,
}

/// A `.pvd` series of `.vtu` files read as a velocity series.
#[derive(Debug, Clone)]
pub struct VtuSeries {
    files: Vec<(f64, PathBuf)>,
    positions: Vec<[f64; 3]>,
    field: String,
    cells: bool,
}

fn io(path: &Path, e: std::io::Error) -> LighthillError {
    LighthillError::Io {
        path: path.display().to_string(),
        source: e,
    }
}

fn xml_err(path: &Path, e: roxmltree::Error) -> LighthillError {
    LighthillError::Parse {
        path: path.display().to_string(),
        line: e.pos().row as usize,
        expected: "well-formed XML".into(),
        found: e.to_string(),
    }
}

fn parse_err(
    path: &Path,
    node: Option<roxmltree::Node<'_, '_>>,
    expected: &str,
    found: &str,
) -> LighthillError {
    let line = node.map_or(0, |n| {
        n.document().text_pos_at(n.range().start).row as usize
    });
    LighthillError::Parse {
        path: path.display().to_string(),
        line,
        expected: expected.into(),
        found: found.into(),
    }
}

impl VtuSeries {
    /// Open the collection `pvd` and read the sample positions from its first file; the
    /// velocity array is `field` (OpenFOAM's `foamToVTK` writes `U`). The time steps must
    /// be equally spaced.
    pub fn open(
        pvd: &Path,
        field: &str,
        association: Association,
    ) -> Result<VtuSeries, LighthillError> {
        let text = std::fs::read_to_string(pvd).map_err(|e| io(pvd, e))?;
        let base = pvd.parent().unwrap_or(Path::new("."));
        let mut files = vec![];
        let json = pvd.extension().is_some_and(|e| e == "series");
        if json {
            // ParaView's JSON series (OpenFOAM v1912's foamToVTK writes `case.vtm.series`)
            let v: serde_json::Value =
                serde_json::from_str(&text).map_err(|e| LighthillError::Parse {
                    path: pvd.display().to_string(),
                    line: e.line(),
                    expected: "a JSON file series {\"files\": [{\"name\", \"time\"}]}".into(),
                    found: e.to_string(),
                })?;
            let list = v["files"]
                .as_array()
                .ok_or_else(|| parse_err(pvd, None, "a `files` array", "none"))?;
            for f in list {
                let (Some(name), Some(t)) = (f["name"].as_str(), f["time"].as_f64()) else {
                    return Err(parse_err(
                        pvd,
                        None,
                        "entries {\"name\": .., \"time\": ..}",
                        &f.to_string(),
                    ));
                };
                files.push((t, resolve_multiblock(&base.join(name))?));
            }
        }
        let doc = roxmltree::Document::parse(if json { "<none/>" } else { &text })
            .map_err(|e| xml_err(pvd, e))?;
        for d in doc.descendants().filter(|n| n.has_tag_name("DataSet")) {
            let t = d
                .attribute("timestep")
                .and_then(|s| s.trim().parse::<f64>().ok())
                .filter(|t| t.is_finite())
                .ok_or_else(|| {
                    parse_err(
                        pvd,
                        Some(d),
                        "a numeric `timestep` attribute",
                        "none or not a number",
                    )
                })?;
            let f = d
                .attribute("file")
                .ok_or_else(|| parse_err(pvd, Some(d), "a `file` attribute", "none"))?;
            if d.attribute("part").is_some_and(|p| p.trim() != "0") {
                return Err(LighthillError::Unsupported {
                    path: pvd.display().to_string(),
                    what: "multi-part (parallel) collections".into(),
                    hint: "reconstruct the case (`reconstructPar`) before `foamToVTK`".into(),
                });
            }
            files.push((t, resolve_multiblock(&base.join(f))?));
        }
        if files.is_empty() {
            return Err(parse_err(
                pvd,
                Some(doc.root_element()),
                "`<DataSet timestep=.. file=..>` entries",
                "none",
            ));
        }
        files.sort_by(|a, b| a.0.total_cmp(&b.0));
        let t: Vec<f64> = files.iter().map(|f| f.0).collect();
        let names: Vec<String> = files.iter().map(|f| f.1.display().to_string()).collect();
        check_constant_step(&t, &names)?;
        let first = Vtu::read(&files[0].1)?;
        let cells = match association {
            Association::Point => false,
            Association::Cell => true,
            Association::Auto => first.has_array("CellData", field),
        };
        let positions = if cells {
            first.cell_centres()?
        } else {
            first.points()?
        };
        Ok(VtuSeries {
            files,
            positions,
            field: field.into(),
            cells,
        })
    }

    /// True when the velocity is cell data.
    pub fn cell_data(&self) -> bool {
        self.cells
    }
}

impl VelocitySeries for VtuSeries {
    fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    fn times(&self) -> Vec<f64> {
        self.files.iter().map(|f| f.0).collect()
    }

    fn label(&self, step: usize) -> String {
        self.files
            .get(step)
            .map(|f| f.1.display().to_string())
            .unwrap_or_default()
    }

    fn read(&self, step: usize, out: &mut Vec<[f64; 3]>) -> Result<(), LighthillError> {
        let (_, path) = self
            .files
            .get(step)
            .ok_or_else(|| LighthillError::OutOfRange {
                field: "time step".into(),
                value: step as f64,
                allowed: format!("0..{}", self.files.len()),
            })?;
        let v = Vtu::read(path)?;
        let section = if self.cells { "CellData" } else { "PointData" };
        let a = v.array(section, &self.field)?;
        if a.len() != 3 * self.positions.len() {
            return Err(parse_err(
                path,
                None,
                &format!(
                    "{} 3-vectors `{}` (as in the first file)",
                    self.positions.len(),
                    self.field
                ),
                &format!("{} values", a.len()),
            ));
        }
        out.clear();
        out.extend(a.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        Ok(())
    }
}

/// A `.vtm` multiblock file's `internal` data set (foamToVTK's volume mesh; else its first
/// `.vtu`); any other file is itself.
fn resolve_multiblock(path: &Path) -> Result<PathBuf, LighthillError> {
    if path.extension().is_none_or(|e| e != "vtm") {
        return Ok(path.to_path_buf());
    }
    let text = std::fs::read_to_string(path).map_err(|e| io(path, e))?;
    let doc = roxmltree::Document::parse(&text).map_err(|e| xml_err(path, e))?;
    let sets: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .filter(|n| n.attribute("file").is_some_and(|f| f.ends_with(".vtu")))
        .collect();
    let pick = sets
        .iter()
        .find(|n| n.attribute("name") == Some("internal"))
        .or(sets.first())
        .and_then(|n| n.attribute("file"))
        .ok_or_else(|| {
            parse_err(
                path,
                Some(doc.root_element()),
                "a DataSet with a .vtu file",
                "none",
            )
        })?;
    Ok(path.parent().unwrap_or(Path::new(".")).join(pick))
}

/// One `.vtu` file: its XML head and, when present, the appended data block.
struct Vtu {
    path: PathBuf,
    head: String,
    appended: Vec<u8>,
    appended_base64: bool,
}

impl Vtu {
    fn read(path: &Path) -> Result<Vtu, LighthillError> {
        let bytes = std::fs::read(path).map_err(|e| io(path, e))?;
        // appended raw data is not XML text: cut it off and close the document
        let (head, appended, appended_base64) = match find(&bytes, b"<AppendedData") {
            Some(p) => {
                let tag_end = find(&bytes[p..], b">")
                    .map(|q| p + q + 1)
                    .unwrap_or(bytes.len());
                let tag = String::from_utf8_lossy(&bytes[p..tag_end]).into_owned();
                let b64 = !tag.contains("\"raw\"");
                let start = find(&bytes[tag_end..], b"_")
                    .map(|q| tag_end + q + 1)
                    .ok_or_else(|| {
                        parse_err(path, None, "`_` starting the appended data", "none")
                    })?;
                let mut h = String::from_utf8_lossy(&bytes[..p]).into_owned();
                h.push_str("</VTKFile>");
                (h, bytes[start..].to_vec(), b64)
            }
            None => (
                String::from_utf8(bytes).map_err(|_| {
                    parse_err(
                        path,
                        None,
                        "UTF-8 XML text",
                        "non-text bytes outside <AppendedData>",
                    )
                })?,
                vec![],
                false,
            ),
        };
        Ok(Vtu {
            path: path.to_path_buf(),
            head,
            appended,
            appended_base64,
        })
    }

    fn doc(&self) -> Result<roxmltree::Document<'_>, LighthillError> {
        let d = roxmltree::Document::parse(&self.head).map_err(|e| xml_err(&self.path, e))?;
        let root = d.root_element();
        if root.attribute("type") != Some("UnstructuredGrid") {
            return Err(parse_err(
                &self.path,
                Some(root),
                "a VTKFile of type UnstructuredGrid (.vtu)",
                &format!("type {:?}", root.attribute("type").unwrap_or("none")),
            ));
        }
        if let Some(c) = root.attribute("compressor") {
            return Err(LighthillError::Unsupported {
                path: self.path.display().to_string(),
                what: format!("compressed VTK data ({c})"),
                hint:
                    "write the VTU files uncompressed (ASCII, or raw/base64 without a compressor)"
                        .into(),
            });
        }
        let pieces = root
            .descendants()
            .filter(|n| n.has_tag_name("Piece"))
            .count();
        if pieces != 1 {
            return Err(parse_err(
                &self.path,
                Some(root),
                "exactly one <Piece>",
                &format!("{pieces}"),
            ));
        }
        Ok(d)
    }

    fn has_array(&self, section: &str, name: &str) -> bool {
        self.doc().is_ok_and(|d| {
            d.descendants()
                .filter(|n| n.has_tag_name(section))
                .flat_map(|s| s.children())
                .any(|a| a.has_tag_name("DataArray") && a.attribute("Name") == Some(name))
        })
    }

    fn piece_size(&self, d: &roxmltree::Document<'_>, what: &str) -> Result<usize, LighthillError> {
        let p = d.descendants().find(|n| n.has_tag_name("Piece"));
        p.and_then(|p| p.attribute(what))
            .and_then(|s| s.trim().parse().ok())
            .ok_or_else(|| {
                parse_err(
                    &self.path,
                    p,
                    &format!("a `{what}` attribute on <Piece>"),
                    "none",
                )
            })
    }

    /// The values of the DataArray `name` in `section` (PointData, CellData, Points, Cells).
    fn array(&self, section: &str, name: &str) -> Result<Vec<f64>, LighthillError> {
        let d = self.doc()?;
        let root = d.root_element();
        let little = root.attribute("byte_order") != Some("BigEndian");
        let header64 = root.attribute("header_type") == Some("UInt64");
        let sec = d
            .descendants()
            .find(|n| n.has_tag_name(section))
            .ok_or_else(|| {
                parse_err(
                    &self.path,
                    Some(root),
                    &format!("a <{section}> section"),
                    "none",
                )
            })?;
        let arr = sec
            .children()
            .filter(|a| a.has_tag_name("DataArray"))
            .find(|a| name.is_empty() || a.attribute("Name") == Some(name))
            .ok_or_else(|| {
                parse_err(
                    &self.path,
                    Some(sec),
                    &format!("a DataArray `{name}` in <{section}>"),
                    "none",
                )
            })?;
        let ty = arr.attribute("type").unwrap_or("Float32");
        let size = scalar_size(ty)
            .ok_or_else(|| parse_err(&self.path, Some(arr), "a numeric DataArray type", ty))?;
        match arr.attribute("format").unwrap_or("ascii") {
            "ascii" => arr
                .text()
                .unwrap_or("")
                .split_ascii_whitespace()
                .map(|w| {
                    w.parse::<f64>().map_err(|_| {
                        parse_err(
                            &self.path,
                            Some(arr),
                            "a number",
                            &w.chars().take(30).collect::<String>(),
                        )
                    })
                })
                .collect(),
            "binary" => {
                let text: Vec<u8> = arr
                    .text()
                    .unwrap_or("")
                    .bytes()
                    .filter(|c| !c.is_ascii_whitespace())
                    .collect();
                let hb = if header64 { 8 } else { 4 };
                let bad = || {
                    parse_err(
                        &self.path,
                        Some(arr),
                        "base64 data with a byte-count header",
                        "malformed base64",
                    )
                };
                let h = base64_decode(text.get(..b64_len(hb)).ok_or_else(bad)?).ok_or_else(bad)?;
                let n = read_uint(h.get(..hb).ok_or_else(bad)?, little) as usize;
                // VTK encodes the header and the data separately (the header's block then
                // ends in `=` padding: 4 or 8 bytes are no multiple of 3); others together
                let data = if text.get(b64_len(hb) - 1) == Some(&b'=') {
                    base64_decode(&text[b64_len(hb)..]).ok_or_else(bad)?
                } else {
                    let all = base64_decode(&text).ok_or_else(bad)?;
                    all.get(hb..).ok_or_else(bad)?.to_vec()
                };
                decode(data.get(..n).ok_or_else(bad)?, ty, size, little).ok_or_else(|| {
                    parse_err(&self.path, Some(arr), "whole values", "a partial value")
                })
            }
            "appended" => {
                let off: usize = arr
                    .attribute("offset")
                    .and_then(|s| s.trim().parse().ok())
                    .ok_or_else(|| {
                        parse_err(&self.path, Some(arr), "an `offset` attribute", "none")
                    })?;
                let hb = if header64 { 8 } else { 4 };
                let bad = || {
                    parse_err(
                        &self.path,
                        Some(arr),
                        &format!("appended data at offset {off}"),
                        "the end of the data",
                    )
                };
                let (raw, n) = if self.appended_base64 {
                    let t = self.appended.get(off..).ok_or_else(bad)?;
                    let h = base64_decode(t.get(..b64_len(hb)).ok_or_else(bad)?).ok_or_else(bad)?;
                    let n = read_uint(h.get(..hb).ok_or_else(bad)?, little) as usize;
                    let d = t
                        .get(b64_len(hb)..b64_len(hb) + b64_len(n))
                        .ok_or_else(bad)?;
                    (base64_decode(d).ok_or_else(bad)?, n)
                } else {
                    let n = read_uint(self.appended.get(off..off + hb).ok_or_else(bad)?, little)
                        as usize;
                    (
                        self.appended
                            .get(off + hb..off + hb + n)
                            .ok_or_else(bad)?
                            .to_vec(),
                        n,
                    )
                };
                decode(raw.get(..n).ok_or_else(bad)?, ty, size, little).ok_or_else(|| {
                    parse_err(&self.path, Some(arr), "whole values", "a partial value")
                })
            }
            f => Err(parse_err(
                &self.path,
                Some(arr),
                "format ascii, binary or appended",
                f,
            )),
        }
    }

    fn points(&self) -> Result<Vec<[f64; 3]>, LighthillError> {
        let d = self.doc()?;
        let n = self.piece_size(&d, "NumberOfPoints")?;
        let p = self.array("Points", "")?;
        if p.len() != 3 * n {
            return Err(parse_err(
                &self.path,
                None,
                &format!("{n} points × 3 coordinates"),
                &format!("{} values", p.len()),
            ));
        }
        Ok(p.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
    }

    /// The vertex average of each cell.
    fn cell_centres(&self) -> Result<Vec<[f64; 3]>, LighthillError> {
        let d = self.doc()?;
        let nc = self.piece_size(&d, "NumberOfCells")?;
        let pts = self.points()?;
        let conn = self.array("Cells", "connectivity")?;
        let offs = self.array("Cells", "offsets")?;
        if offs.len() != nc {
            return Err(parse_err(
                &self.path,
                None,
                &format!("{nc} cell offsets"),
                &format!("{}", offs.len()),
            ));
        }
        let mut out = Vec::with_capacity(nc);
        let mut start = 0usize;
        for &o in &offs {
            let end = o as usize;
            let ids = conn
                .get(start..end)
                .filter(|s| !s.is_empty())
                .ok_or_else(|| {
                    parse_err(
                        &self.path,
                        None,
                        "increasing cell offsets within the connectivity",
                        &format!("offset {end}"),
                    )
                })?;
            let mut c = [0.0; 3];
            for &i in ids {
                let p = pts.get(i as usize).ok_or_else(|| {
                    parse_err(
                        &self.path,
                        None,
                        &format!("point indices below {}", pts.len()),
                        &format!("{i}"),
                    )
                })?;
                for k in 0..3 {
                    c[k] += p[k] / ids.len() as f64;
                }
            }
            out.push(c);
            start = end;
        }
        Ok(out)
    }
}

fn find(h: &[u8], n: &[u8]) -> Option<usize> {
    h.windows(n.len()).position(|w| w == n)
}

fn b64_len(bytes: usize) -> usize {
    bytes.div_ceil(3) * 4
}

/// Standard base64 (RFC 4648, padded); `None` on a bad character.
fn base64_decode(s: &[u8]) -> Option<Vec<u8>> {
    let val = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        } as u32)
    };
    let mut out = Vec::with_capacity(s.len() / 4 * 3);
    for chunk in s.chunks(4) {
        let pad = chunk.iter().rev().take_while(|&&c| c == b'=').count();
        let mut acc = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            let v = if i < chunk.len() - pad { val(c)? } else { 0 };
            acc |= v << (18 - 6 * i);
        }
        let n = (chunk.len() * 3 / 4).saturating_sub(pad);
        out.extend_from_slice(&acc.to_be_bytes()[1..1 + n.min(3)]);
    }
    Some(out)
}

fn read_uint(b: &[u8], little: bool) -> u64 {
    let mut a = [0u8; 8];
    let n = b.len().min(8);
    if little {
        a[..n].copy_from_slice(&b[..n]);
        u64::from_le_bytes(a)
    } else {
        a[8 - n..].copy_from_slice(&b[..n]);
        u64::from_be_bytes(a)
    }
}

fn scalar_size(ty: &str) -> Option<usize> {
    Some(match ty {
        "Int8" | "UInt8" => 1,
        "Int16" | "UInt16" => 2,
        "Int32" | "UInt32" | "Float32" => 4,
        "Int64" | "UInt64" | "Float64" => 8,
        _ => return None,
    })
}

fn decode(b: &[u8], ty: &str, size: usize, little: bool) -> Option<Vec<f64>> {
    if !b.len().is_multiple_of(size) {
        return None;
    }
    Some(
        b.chunks_exact(size)
            .map(|c| {
                let mut a = [0u8; 8];
                a[..size].copy_from_slice(c);
                if !little {
                    a[..size].reverse();
                }
                match ty {
                    "Float32" => f32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
                    "Float64" => f64::from_le_bytes(a),
                    "Int8" => a[0] as i8 as f64,
                    "Int16" => i16::from_le_bytes([a[0], a[1]]) as f64,
                    "Int32" => i32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
                    "Int64" => i64::from_le_bytes(a) as f64,
                    _ => u64::from_le_bytes(a) as f64,
                }
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips_the_rfc_vectors() {
        for (plain, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64_decode(enc.as_bytes()).unwrap(), plain.as_bytes());
        }
        assert!(base64_decode(b"Zm9*").is_none());
    }
}
