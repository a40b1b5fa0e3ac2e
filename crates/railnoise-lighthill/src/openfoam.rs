//! OpenFOAM time directories: ASCII `volVectorField` files (`U`, and the cell centres `C`
//! of `postProcess -func writeCellCentres`), one time step in memory at a time.

use std::path::{Path, PathBuf};

use crate::error::LighthillError;
use crate::external::{check_constant_step, VelocitySeries};

/// An OpenFOAM case read as a velocity series: the time directories that hold a `U` file,
/// sorted numerically, and the cell centres.
#[derive(Debug, Clone)]
pub struct OpenFoamCase {
    dir: PathBuf,
    times: Vec<(f64, String)>,
    centres: Vec<[f64; 3]>,
    centres_path: PathBuf,
}

impl OpenFoamCase {
    /// Open the case `dir`. The cell centres come from `centres` when given, else from the
    /// first of `0/C`, `constant/C` and `<first time>/C` that exists (`postProcess -func
    /// writeCellCentres` writes them). `constant/polyMesh` is not read. The time
    /// directories must be equally spaced (the DFT needs a constant step).
    pub fn open(dir: &Path, centres: Option<&Path>) -> Result<OpenFoamCase, LighthillError> {
        let entries = std::fs::read_dir(dir).map_err(|e| LighthillError::Io {
            path: dir.display().to_string(),
            source: e,
        })?;
        let mut times = vec![];
        for e in entries {
            let e = e.map_err(|e| LighthillError::Io {
                path: dir.display().to_string(),
                source: e,
            })?;
            let name = e.file_name().to_string_lossy().into_owned();
            let Ok(t) = name.parse::<f64>() else { continue };
            if !t.is_finite() {
                continue;
            }
            let u = e.path().join("U");
            if u.is_file() {
                times.push((t, name));
            } else if e.path().join("U.gz").is_file() {
                return Err(LighthillError::Unsupported {
                    path: e.path().join("U.gz").display().to_string(),
                    what: "compressed OpenFOAM fields".into(),
                    hint: "set `writeCompression off;` in system/controlDict, or gunzip the files"
                        .into(),
                });
            }
        }
        times.sort_by(|a, b| a.0.total_cmp(&b.0));
        if times.is_empty() {
            return Err(LighthillError::Inconsistent {
                field: "openfoam case".into(),
                message: format!(
                    "{}: no time directory with a `U` file (expected directories named by \
                     their time, e.g. `100.75/U`)",
                    dir.display()
                ),
            });
        }
        let t: Vec<f64> = times.iter().map(|x| x.0).collect();
        let names: Vec<String> = times.iter().map(|x| x.1.clone()).collect();
        check_constant_step(&t, &names)?;
        let centres_path = match centres {
            Some(p) => p.to_path_buf(),
            None => {
                let first = dir.join(&times[0].1).join("C");
                [
                    dir.join("0").join("C"),
                    dir.join("constant").join("C"),
                    first,
                ]
                .into_iter()
                .find(|p| p.is_file())
                .ok_or_else(|| LighthillError::Inconsistent {
                    field: "openfoam case".into(),
                    message: format!(
                        "{}: no cell centres (`0/C`, `constant/C` or `{}/C`); run \
                             `postProcess -func writeCellCentres` in the case",
                        dir.display(),
                        times[0].1
                    ),
                })?
            }
        };
        let centres = match read_vector_field(&centres_path, None)? {
            Field::Values(v) => v,
            Field::Uniform(_) => {
                return Err(LighthillError::Parse {
                    path: centres_path.display().to_string(),
                    line: 0,
                    expected: "a nonuniform List<vector> of cell centres".into(),
                    found: "a uniform value".into(),
                })
            }
        };
        Ok(OpenFoamCase {
            dir: dir.to_path_buf(),
            times,
            centres,
            centres_path,
        })
    }

    /// The file the cell centres came from.
    pub fn centres_path(&self) -> &Path {
        &self.centres_path
    }

    /// The time directories' names, in time order.
    pub fn directory_names(&self) -> Vec<&str> {
        self.times.iter().map(|t| t.1.as_str()).collect()
    }
}

impl VelocitySeries for OpenFoamCase {
    fn positions(&self) -> &[[f64; 3]] {
        &self.centres
    }

    fn times(&self) -> Vec<f64> {
        self.times.iter().map(|t| t.0).collect()
    }

    fn label(&self, step: usize) -> String {
        self.times
            .get(step)
            .map(|t| self.dir.join(&t.1).join("U").display().to_string())
            .unwrap_or_default()
    }

    fn read(&self, step: usize, out: &mut Vec<[f64; 3]>) -> Result<(), LighthillError> {
        let (_, name) = self
            .times
            .get(step)
            .ok_or_else(|| LighthillError::OutOfRange {
                field: "time step".into(),
                value: step as f64,
                allowed: format!("0..{}", self.times.len()),
            })?;
        let path = self.dir.join(name).join("U");
        match read_vector_field(&path, Some(self.centres.len()))? {
            Field::Values(v) => *out = v,
            Field::Uniform(u) => {
                out.clear();
                out.resize(self.centres.len(), u);
            }
        }
        Ok(())
    }
}

/// The internal field of a `volVectorField` file.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Field {
    /// `internalField uniform (a b c);`
    Uniform([f64; 3]),
    /// `internalField nonuniform List<vector> N ( (a b c) ... );`
    Values(Vec<[f64; 3]>),
}

/// Read the internal field of an ASCII OpenFOAM `volVectorField` file. `expected_len`, when
/// given, is the number of cells a nonuniform list must have. Binary and compressed
/// files, and other field classes, are rejected with the file, the line and what was
/// expected.
pub fn read_vector_field(
    path: &Path,
    expected_len: Option<usize>,
) -> Result<Field, LighthillError> {
    let bytes = std::fs::read(path).map_err(|e| LighthillError::Io {
        path: path.display().to_string(),
        source: e,
    })?;
    parse_vector_field(&bytes, &path.display().to_string(), expected_len)
}

/// [`read_vector_field`] on the file's bytes (`path` names it in errors).
pub fn parse_vector_field(
    bytes: &[u8],
    path: &str,
    expected_len: Option<usize>,
) -> Result<Field, LighthillError> {
    if bytes.starts_with(&[0x1f, 0x8b]) {
        return Err(LighthillError::Unsupported {
            path: path.into(),
            what: "gzip-compressed OpenFOAM fields".into(),
            hint: "set `writeCompression off;` in system/controlDict".into(),
        });
    }
    let mut lx = Lexer {
        s: bytes,
        i: 0,
        line: 1,
        path,
    };
    loop {
        let Some(tok) = lx.next()? else {
            return Err(lx.err("the keyword `internalField`", "the end of the file"));
        };
        match tok {
            Tok::Word(b"FoamFile") => lx.header()?,
            Tok::Word(b"internalField") => return lx.internal_field(expected_len),
            Tok::Open(b'{') => lx.skip_block(b'{', b'}')?,
            _ => {}
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok<'a> {
    Word(&'a [u8]),
    Open(u8),
    Close(u8),
    Semi,
}

struct Lexer<'a> {
    s: &'a [u8],
    i: usize,
    line: usize,
    path: &'a str,
}

fn show(t: Option<Tok<'_>>) -> String {
    match t {
        None => "the end of the file".into(),
        Some(Tok::Word(w)) => format!("`{}`", String::from_utf8_lossy(&w[..w.len().min(40)])),
        Some(Tok::Open(c) | Tok::Close(c)) => format!("`{}`", c as char),
        Some(Tok::Semi) => "`;`".into(),
    }
}

impl<'a> Lexer<'a> {
    fn err(&self, expected: &str, found: &str) -> LighthillError {
        LighthillError::Parse {
            path: self.path.into(),
            line: self.line,
            expected: expected.into(),
            found: found.into(),
        }
    }

    fn skip_space(&mut self) {
        while self.i < self.s.len() {
            let c = self.s[self.i];
            if c == b'\n' {
                self.line += 1;
                self.i += 1;
            } else if c.is_ascii_whitespace() {
                self.i += 1;
            } else if self.s[self.i..].starts_with(b"//") {
                while self.i < self.s.len() && self.s[self.i] != b'\n' {
                    self.i += 1;
                }
            } else if self.s[self.i..].starts_with(b"/*") {
                self.i += 2;
                while self.i < self.s.len() && !self.s[self.i..].starts_with(b"*/") {
                    if self.s[self.i] == b'\n' {
                        self.line += 1;
                    }
                    self.i += 1;
                }
                self.i = (self.i + 2).min(self.s.len());
            } else {
                break;
            }
        }
    }

    fn next(&mut self) -> Result<Option<Tok<'a>>, LighthillError> {
        self.skip_space();
        let Some(&c) = self.s.get(self.i) else {
            return Ok(None);
        };
        let t = match c {
            b'(' | b'{' | b'[' => {
                self.i += 1;
                Tok::Open(c)
            }
            b')' | b'}' | b']' => {
                self.i += 1;
                Tok::Close(c)
            }
            b';' => {
                self.i += 1;
                Tok::Semi
            }
            b'"' => {
                let start = self.i;
                self.i += 1;
                while self.i < self.s.len() && self.s[self.i] != b'"' {
                    self.i += 1;
                }
                self.i = (self.i + 1).min(self.s.len());
                Tok::Word(&self.s[start..self.i])
            }
            _ => {
                let start = self.i;
                while self.i < self.s.len() {
                    let d = self.s[self.i];
                    if d.is_ascii_whitespace() || b"(){}[];\"".contains(&d) {
                        break;
                    }
                    if !d.is_ascii() || d < 0x20 {
                        return Err(self.err(
                            "ASCII text",
                            "non-text bytes (a binary field? set `writeFormat ascii;` in \
                             system/controlDict, or run `foamFormatConvert`)",
                        ));
                    }
                    self.i += 1;
                }
                Tok::Word(&self.s[start..self.i])
            }
        };
        Ok(Some(t))
    }

    fn skip_block(&mut self, open: u8, close: u8) -> Result<(), LighthillError> {
        let mut depth = 1;
        while depth > 0 {
            match self.next()? {
                None => {
                    return Err(self.err(&format!("`{}`", close as char), "the end of the file"))
                }
                Some(Tok::Open(c)) if c == open => depth += 1,
                Some(Tok::Close(c)) if c == close => depth -= 1,
                _ => {}
            }
        }
        Ok(())
    }

    /// `FoamFile { format ascii; class volVectorField; ... }`
    fn header(&mut self) -> Result<(), LighthillError> {
        match self.next()? {
            Some(Tok::Open(b'{')) => {}
            t => return Err(self.err("`{` after FoamFile", &show(t))),
        }
        loop {
            match self.next()? {
                Some(Tok::Close(b'}')) => return Ok(()),
                Some(Tok::Word(k)) => {
                    let key = k.to_vec();
                    let v = self.next()?;
                    if key == b"format" {
                        match v {
                            Some(Tok::Word(b"ascii")) => {}
                            Some(Tok::Word(b"binary")) => {
                                return Err(LighthillError::Unsupported {
                                    path: self.path.into(),
                                    what: format!("binary OpenFOAM fields (line {})", self.line),
                                    hint: "set `writeFormat ascii;` in system/controlDict, or \
                                           convert with `foamFormatConvert` after switching it"
                                        .into(),
                                });
                            }
                            t => return Err(self.err("`ascii` after `format`", &show(t))),
                        }
                    } else if key == b"class" {
                        match v {
                            Some(Tok::Word(b"volVectorField")) => {}
                            t => {
                                return Err(
                                    self.err("class `volVectorField` (a velocity field)", &show(t))
                                )
                            }
                        }
                    }
                    // to the end of the entry
                    let mut t = v;
                    while !matches!(t, Some(Tok::Semi)) {
                        if t.is_none() {
                            return Err(self.err("`;`", "the end of the file"));
                        }
                        t = self.next()?;
                    }
                }
                t => return Err(self.err("a header entry or `}`", &show(t))),
            }
        }
    }

    fn number(&mut self) -> Result<f64, LighthillError> {
        match self.next()? {
            Some(Tok::Word(w)) => std::str::from_utf8(w)
                .ok()
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| self.err("a finite number", &show(Some(Tok::Word(w))))),
            t => Err(self.err("a number", &show(t))),
        }
    }

    fn vector(&mut self) -> Result<[f64; 3], LighthillError> {
        match self.next()? {
            Some(Tok::Open(b'(')) => {}
            t => return Err(self.err("`(` starting a vector (a b c)", &show(t))),
        }
        let v = [self.number()?, self.number()?, self.number()?];
        match self.next()? {
            Some(Tok::Close(b')')) => Ok(v),
            t => Err(self.err("`)` closing a 3-vector", &show(t))),
        }
    }

    fn expect_semi(&mut self) -> Result<(), LighthillError> {
        match self.next()? {
            Some(Tok::Semi) => Ok(()),
            t => Err(self.err("`;`", &show(t))),
        }
    }

    fn internal_field(&mut self, expected_len: Option<usize>) -> Result<Field, LighthillError> {
        match self.next()? {
            Some(Tok::Word(b"uniform")) => {
                let v = self.vector()?;
                self.expect_semi()?;
                Ok(Field::Uniform(v))
            }
            Some(Tok::Word(b"nonuniform")) => {
                match self.next()? {
                    Some(Tok::Word(b"List<vector>")) => {}
                    t => return Err(self.err("`List<vector>` (a velocity field)", &show(t))),
                }
                let line = self.line;
                let n = self.number()?;
                if n < 0.0 || n.fract() != 0.0 || n > u32::MAX as f64 {
                    return Err(self.err("a list length", &format!("{n}")));
                }
                let n = n as usize;
                if let Some(m) = expected_len {
                    if n != m {
                        return Err(LighthillError::Parse {
                            path: self.path.into(),
                            line,
                            expected: format!("{m} values (one per cell centre)"),
                            found: format!("a list of {n}"),
                        });
                    }
                }
                let mut out = Vec::with_capacity(n);
                match self.next()? {
                    Some(Tok::Open(b'(')) => {
                        for _ in 0..n {
                            out.push(self.vector()?);
                        }
                        match self.next()? {
                            Some(Tok::Close(b')')) => {}
                            t => return Err(self.err(&format!("`)` after {n} vectors"), &show(t))),
                        }
                    }
                    // N{(a b c)}: a list of N equal values
                    Some(Tok::Open(b'{')) => {
                        let v = self.vector()?;
                        match self.next()? {
                            Some(Tok::Close(b'}')) => {}
                            t => return Err(self.err("`}`", &show(t))),
                        }
                        out.resize(n, v);
                    }
                    t => return Err(self.err("`(` starting the list", &show(t))),
                }
                self.expect_semi()?;
                Ok(Field::Values(out))
            }
            t => Err(self.err("`uniform` or `nonuniform`", &show(t))),
        }
    }
}
