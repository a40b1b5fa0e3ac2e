//! Matrix Market export (and import, for round trips and peers' matrices).
//!
//! Matrices are written as `%%MatrixMarket matrix coordinate real|complex
//! general` with 1-based indices, vectors as `array` files; numbers with 17
//! significant digits so a re-solve reproduces ours bit for bit.

use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::Path;
use std::sync::Arc;

use railnoise_core::c64;

use crate::error::FemError;
use crate::sparse::{Scalar, SparseMatrix, SparsityPattern};

fn io_err(path: &Path, source: std::io::Error) -> FemError {
    FemError::Io {
        path: path.display().to_string(),
        source,
    }
}

fn write_value<W: Write, T: Scalar>(w: &mut W, v: T) -> std::io::Result<()> {
    let c = v.to_c64();
    if T::IS_COMPLEX {
        write!(w, "{:.17e} {:.17e}", c.re, c.im)
    } else {
        write!(w, "{:.17e}", c.re)
    }
}

/// Write `a` to `path` in Matrix Market coordinate format.
pub fn write_matrix_market<T: Scalar>(path: &Path, a: &SparseMatrix<T>) -> Result<(), FemError> {
    let f = std::fs::File::create(path).map_err(|e| io_err(path, e))?;
    let mut w = BufWriter::new(f);
    let kind = if T::IS_COMPLEX { "complex" } else { "real" };
    let p = a.pattern();
    (|| -> std::io::Result<()> {
        writeln!(w, "%%MatrixMarket matrix coordinate {kind} general")?;
        writeln!(w, "% written by railnoise-fem")?;
        writeln!(w, "{} {} {}", a.n(), a.n(), a.nnz())?;
        for j in 0..a.n() {
            let p0 = p.col_ptr()[j];
            for (k, &i) in p.column(j).iter().enumerate() {
                write!(w, "{} {} ", i + 1, j + 1)?;
                write_value(&mut w, a.values()[p0 + k])?;
                writeln!(w)?;
            }
        }
        w.flush()
    })()
    .map_err(|e| io_err(path, e))
}

/// Write a vector to `path` in Matrix Market array format.
pub fn write_vector_market<T: Scalar>(path: &Path, v: &[T]) -> Result<(), FemError> {
    let f = std::fs::File::create(path).map_err(|e| io_err(path, e))?;
    let mut w = BufWriter::new(f);
    let kind = if T::IS_COMPLEX { "complex" } else { "real" };
    (|| -> std::io::Result<()> {
        writeln!(w, "%%MatrixMarket matrix array {kind} general")?;
        writeln!(w, "{} 1", v.len())?;
        for x in v {
            write_value(&mut w, *x)?;
            writeln!(w)?;
        }
        w.flush()
    })()
    .map_err(|e| io_err(path, e))
}

/// Read a square coordinate Matrix Market file (real or complex, general or
/// symmetric) as a complex matrix. Errors name the file and line.
pub fn read_matrix_market(path: &Path) -> Result<SparseMatrix<c64>, FemError> {
    let f = std::fs::File::open(path).map_err(|e| io_err(path, e))?;
    let mut lines = BufReader::new(f).lines().enumerate();
    let bad = |line: usize, what: &str| FemError::Parse {
        path: format!("{}:{}", path.display(), line + 1),
        message: what.to_string(),
    };
    let (_, header) = lines.next().ok_or_else(|| bad(0, "empty file"))?;
    let header = header.map_err(|e| io_err(path, e))?.to_lowercase();
    if !header.starts_with("%%matrixmarket matrix coordinate") {
        return Err(bad(0, "not a Matrix Market coordinate file"));
    }
    let complex = header.contains("complex");
    let symmetric = header.contains("symmetric");
    let mut size = None;
    let mut entries: Vec<(usize, usize, c64)> = Vec::new();
    for (ln, l) in lines {
        let l = l.map_err(|e| io_err(path, e))?;
        let t = l.trim();
        if t.is_empty() || t.starts_with('%') {
            continue;
        }
        let nums: Vec<&str> = t.split_whitespace().collect();
        if size.is_none() {
            let p: Vec<usize> = nums
                .iter()
                .map(|s| s.parse::<usize>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad(ln, "bad size line"))?;
            if p.len() != 3 || p[0] != p[1] {
                return Err(bad(ln, "expected a square matrix size line 'n n nnz'"));
            }
            size = Some(p[0]);
            continue;
        }
        let need = if complex { 4 } else { 3 };
        if nums.len() < need {
            return Err(bad(ln, "too few numbers in an entry"));
        }
        let i: usize = nums[0].parse().map_err(|_| bad(ln, "bad row index"))?;
        let j: usize = nums[1].parse().map_err(|_| bad(ln, "bad column index"))?;
        let re: f64 = nums[2].parse().map_err(|_| bad(ln, "bad value"))?;
        let im: f64 = if complex {
            nums[3].parse().map_err(|_| bad(ln, "bad imaginary part"))?
        } else {
            0.0
        };
        let n = size.unwrap_or(0);
        if i == 0 || j == 0 || i > n || j > n {
            return Err(bad(ln, "index out of range"));
        }
        entries.push((i - 1, j - 1, c64::new(re, im)));
        if symmetric && i != j {
            entries.push((j - 1, i - 1, c64::new(re, im)));
        }
    }
    let n = size.ok_or_else(|| bad(0, "no size line"))?;
    let ij: Vec<(usize, usize)> = entries.iter().map(|e| (e.0, e.1)).collect();
    let pattern = Arc::new(SparsityPattern::from_entries(n, &ij)?);
    let mut m = SparseMatrix::zeros(pattern);
    for (i, j, v) in entries {
        m.add(i, j, v)?;
    }
    Ok(m)
}

/// The data of one exported file.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum ExportData<'a> {
    /// A real sparse matrix (`<name>.mtx`, coordinate real general).
    RealMatrix(&'a SparseMatrix<f64>),
    /// A complex sparse matrix (coordinate complex general).
    ComplexMatrix(&'a SparseMatrix<c64>),
    /// A real vector (array real general).
    RealVector(&'a [f64]),
    /// A complex vector (array complex general).
    ComplexVector(&'a [c64]),
}

/// One named file of an exported system: `<name>.mtx` plus its manifest
/// record.
#[derive(Debug, Clone)]
pub struct ExportEntry<'a> {
    /// File stem and the name the composition refers to (`K`, `M`, `rhs_0`…);
    /// letters, digits, `_` and `-` only.
    pub name: String,
    /// What it is, in words (goes into the manifest).
    pub description: String,
    /// The matrix or vector.
    pub data: ExportData<'a>,
}

/// How the system at one frequency is composed from the exported files:
/// A(f) = Σ coefficient_i · matrix_i, A(f) x = rhs.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportFrequency {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// (matrix name, complex coefficient) pairs.
    pub coefficients: Vec<(String, c64)>,
    /// Name of the right-hand-side vector entry.
    pub rhs: String,
    /// Name of the solution vector entry, if exported.
    pub solution: Option<String>,
}

fn json_str(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn json_num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:e}")
    } else {
        "null".into()
    }
}

/// Write an assembled system for peers to inspect or re-solve: each entry
/// as `dir/<name>.mtx` (Matrix Market, 17 significant digits) and
/// `dir/manifest.json` with the DOF count, the `header` key/value pairs
/// (e.g. the sign convention), one record per file (kind, field, size,
/// nnz, relative asymmetry ‖A − Aᵀ‖_max/‖A‖_max of matrices) and the
/// per-frequency composition A(f) = Σ c_i M_i, A x = rhs. Creates `dir`.
/// Returns the manifest's path.
pub fn write_system_export(
    dir: &Path,
    n_dofs: usize,
    header: &[(&str, String)],
    entries: &[ExportEntry<'_>],
    frequencies: &[ExportFrequency],
) -> Result<std::path::PathBuf, FemError> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let mut files = Vec::new();
    for e in entries {
        if e.name.is_empty()
            || !e
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(FemError::UnknownName {
                kind: "export entry name (letters, digits, '_', '-')".into(),
                name: e.name.clone(),
                available: "a non-empty file stem".into(),
            });
        }
        let file = format!("{}.mtx", e.name);
        let path = dir.join(&file);
        let (kind, field, rows, nnz, asym) = match e.data {
            ExportData::RealMatrix(m) => {
                write_matrix_market(&path, m)?;
                ("matrix", "real", m.n(), m.nnz(), Some(m.asymmetry()))
            }
            ExportData::ComplexMatrix(m) => {
                write_matrix_market(&path, m)?;
                ("matrix", "complex", m.n(), m.nnz(), Some(m.asymmetry()))
            }
            ExportData::RealVector(v) => {
                write_vector_market(&path, v)?;
                ("vector", "real", v.len(), v.len(), None)
            }
            ExportData::ComplexVector(v) => {
                write_vector_market(&path, v)?;
                ("vector", "complex", v.len(), v.len(), None)
            }
        };
        if rows != n_dofs {
            return Err(FemError::SizeMismatch {
                what: format!("rows of export entry {:?}", e.name),
                expected: n_dofs,
                got: rows,
            });
        }
        let asym = asym.map_or("null".to_string(), json_num);
        files.push(format!(
            "    {{\"name\": {}, \"file\": {}, \"kind\": \"{kind}\", \"field\": \"{field}\", \
             \"rows\": {rows}, \"nnz\": {nnz}, \"relative_asymmetry\": {asym}, \
             \"description\": {}}}",
            json_str(&e.name),
            json_str(&file),
            json_str(&e.description)
        ));
    }
    let known = |name: &str| entries.iter().any(|e| e.name == name);
    let mut freqs = Vec::new();
    for f in frequencies {
        for name in f
            .coefficients
            .iter()
            .map(|c| c.0.as_str())
            .chain(std::iter::once(f.rhs.as_str()))
            .chain(f.solution.as_deref())
        {
            if !known(name) {
                return Err(FemError::UnknownName {
                    kind: format!("export entry (frequency {} Hz)", f.frequency_hz),
                    name: name.into(),
                    available: entries
                        .iter()
                        .map(|e| e.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            }
        }
        let coeffs: Vec<String> = f
            .coefficients
            .iter()
            .map(|(n, c)| format!("{}: [{}, {}]", json_str(n), json_num(c.re), json_num(c.im)))
            .collect();
        freqs.push(format!(
            "    {{\"frequency_hz\": {}, \"coefficients\": {{{}}}, \"rhs\": {}, \"solution\": {}}}",
            json_num(f.frequency_hz),
            coeffs.join(", "),
            json_str(&f.rhs),
            f.solution.as_deref().map_or("null".into(), json_str)
        ));
    }
    let mut out = String::from("{\n  \"format\": \"railnoise system export 1\",\n");
    out.push_str(&format!("  \"n_dofs\": {n_dofs},\n"));
    out.push_str("  \"indexing\": \"Matrix Market, 1-based; DOF i of the model is row i + 1\",\n");
    for (k, v) in header {
        out.push_str(&format!("  {}: {},\n", json_str(k), json_str(v)));
    }
    out.push_str(&format!("  \"files\": [\n{}\n  ],\n", files.join(",\n")));
    out.push_str(&format!(
        "  \"frequencies\": [\n{}\n  ]\n}}\n",
        freqs.join(",\n")
    ));
    let path = dir.join("manifest.json");
    std::fs::write(&path, out).map_err(|e| io_err(&path, e))?;
    Ok(path)
}

/// Read a Matrix Market `array` file (one column, real or complex) as a
/// complex vector: the reader of [`write_vector_market`]'s files.
pub fn read_vector_market(path: &Path) -> Result<Vec<c64>, FemError> {
    let text = std::fs::read_to_string(path).map_err(|e| io_err(path, e))?;
    let bad = |line: usize, what: &str| FemError::Parse {
        path: format!("{}:{}", path.display(), line + 1),
        message: what.to_string(),
    };
    let mut lines = text.lines().enumerate();
    let (_, header) = lines.next().ok_or_else(|| bad(0, "empty file"))?;
    let header = header.to_lowercase();
    if !header.starts_with("%%matrixmarket matrix array") {
        return Err(bad(0, "not a Matrix Market array file"));
    }
    let complex = header.contains("complex");
    let mut len = None;
    let mut v = Vec::new();
    for (ln, l) in lines {
        let t = l.trim();
        if t.is_empty() || t.starts_with('%') {
            continue;
        }
        let nums: Vec<&str> = t.split_whitespace().collect();
        if len.is_none() {
            if nums.len() != 2 || nums[1] != "1" {
                return Err(bad(ln, "expected a size line 'n 1'"));
            }
            len = Some(nums[0].parse::<usize>().map_err(|_| bad(ln, "bad size"))?);
            continue;
        }
        let re: f64 = nums
            .first()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| bad(ln, "bad value"))?;
        let im: f64 = if complex {
            nums.get(1)
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| bad(ln, "bad imaginary part"))?
        } else {
            0.0
        };
        v.push(c64::new(re, im));
    }
    let n = len.ok_or_else(|| bad(0, "no size line"))?;
    if v.len() != n {
        return Err(FemError::SizeMismatch {
            what: format!("entries of {}", path.display()),
            expected: n,
            got: v.len(),
        });
    }
    Ok(v)
}
