//! External LES series (OpenFOAM time directories, VTU/PVD): synthetic cases written by the
//! tests with a known u(x, t), whose accumulated spectra must equal feeding the same field
//! directly; error paths by variant.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use railnoise_flow::Grid;
use railnoise_lighthill::openfoam::{parse_vector_field, Field};
use railnoise_lighthill::{
    feed, Association, BlockSpectrum, Frame, LighthillAccumulator, LighthillError, OpenFoamCase,
    SourceRegion, VelocitySeries, VtuSeries, WelchPlan,
};

const RHO: f64 = 1.2;
const DT: f64 = 0.125;
const T0: f64 = 2.5;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("railnoise_external_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn grid() -> Grid {
    Grid::uniform([6, 4, 5], [0.0, -1.0, 0.5], [1.2, 0.8, 1.0]).unwrap()
}

/// A travelling wave with a mean flow: every T_ij has parts at ω and 2ω.
fn velocity(x: [f64; 3], t: f64) -> [f64; 3] {
    let w = 2.0 * PI * 1.0;
    [
        3.0 + 0.5 * (2.0 * x[0] - w * t).sin(),
        0.3 * (1.5 * x[2] - w * t).cos(),
        0.2 * (x[1] + x[0] - w * t).sin(),
    ]
}

/// |∇u| (Frobenius) bound of [`velocity`].
const GRAD_U_MAX: f64 = 1.0 + 0.45 + 0.2 * std::f64::consts::SQRT_2;

fn plan() -> WelchPlan {
    // 16 samples × 0.125 s: bins of 0.5 Hz; the 1 Hz tone is bin 2, its square bin 4
    WelchPlan::new(16, 0.5, DT, vec![1, 2, 3, 4, 5], 3).unwrap()
}

fn accumulator(g: &Grid) -> LighthillAccumulator {
    let region = SourceRegion::from_box(g, [-10.0; 3], [10.0; 3], 0.25).unwrap();
    LighthillAccumulator::new(plan(), region, 0, 1 << 26).unwrap()
}

fn centres(g: &Grid) -> Vec<[f64; 3]> {
    (0..g.cells())
        .map(|q| g.cell_centre(q % g.nx + 1, (q / g.nx) % g.ny + 1, q / (g.nx * g.ny) + 1))
        .collect()
}

fn direct(g: &Grid) -> LighthillAccumulator {
    let mut acc = accumulator(g);
    let c = centres(g);
    for m in 0..plan().samples_for(3) {
        let t = T0 + m as f64 * DT;
        let u: Vec<[f64; 3]> = c.iter().map(|x| velocity(*x, t)).collect();
        acc.record(t, &u, RHO).unwrap();
    }
    acc
}

/// max |a − b| over blocks, bins, cells and components, and max |a|.
fn difference(a: &[BlockSpectrum], b: &[BlockSpectrum]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let (mut d, mut m) = (0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        assert!((x.start_time - y.start_time).abs() < 1e-12);
        for (bx, by) in x.spectra.iter().zip(&y.spectra) {
            for (cx, cy) in bx.iter().zip(by) {
                for k in 0..6 {
                    d = d.max((cx[k] - cy[k]).norm());
                    m = m.max(cx[k].norm());
                }
            }
        }
    }
    (d, m)
}

fn foam_vectors(path: &Path, object: &str, v: &[[f64; 3]]) {
    let mut s = format!(
        "/* written by tests/external.rs */\nFoamFile\n{{\n    version 2.0;\n    format ascii;\n    \
         class volVectorField;\n    location \"x\";\n    object {object};\n}}\n\n\
         dimensions [0 1 -1 0 0 0 0];\n\ninternalField nonuniform List<vector>\n{}\n(\n",
        v.len()
    );
    for p in v {
        s.push_str(&format!("({:e} {:e} {:e})\n", p[0], p[1], p[2]));
    }
    s.push_str(
        ");\n\nboundaryField\n{\n    inlet { type fixedValue; value uniform (1 0 0); }\n}\n",
    );
    std::fs::write(path, s).unwrap();
}

/// An OpenFOAM case whose cells are `samples` (in a shuffled order), with `steps` time
/// directories named by their times.
fn foam_case(name: &str, samples: &[[f64; 3]], steps: usize) -> PathBuf {
    let d = tmp(name);
    std::fs::create_dir_all(d.join("0")).unwrap();
    std::fs::create_dir_all(d.join("constant/polyMesh")).unwrap();
    foam_vectors(&d.join("0/C"), "C", samples);
    for m in 0..steps {
        let t = T0 + m as f64 * DT;
        let dir = d.join(format!("{t}"));
        std::fs::create_dir_all(&dir).unwrap();
        let u: Vec<[f64; 3]> = samples.iter().map(|x| velocity(*x, t)).collect();
        foam_vectors(&dir.join("U"), "U", &u);
    }
    d
}

/// The grid's centres in a scrambled order (so the locator, not the order, matches them).
fn shuffled(c: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let n = c.len();
    (0..n).map(|i| c[(i * 37 + 11) % n]).collect()
}

#[test]
fn openfoam_series_at_the_grid_centres_reproduces_the_direct_spectra() {
    let g = grid();
    let want = direct(&g);
    let samples = plan().samples_for(3);
    let d = foam_case("exact", &shuffled(&centres(&g)), samples + 2);
    let case = OpenFoamCase::open(&d, None).unwrap();
    assert_eq!(case.times().len(), samples + 2);
    let mut acc = accumulator(&g);
    let rep = feed(&case, &Frame::default(), &g, 1e-9, 0, RHO, &mut acc).unwrap();
    assert_eq!(rep.steps, samples, "stops when the blocks are full");
    assert_eq!(rep.max_resample_distance, 0.0);
    let (diff, max) = difference(acc.blocks(), want.blocks());
    // the files hold the shortest round-trip decimal of each f64: exact but for the
    // accumulation order (none: same order), so only round-off of the re-based times
    assert!(max > 0.1, "{max}");
    assert!(diff <= 1e-12 * max, "{diff} vs {max}");
}

#[test]
fn nearest_resampling_error_is_within_its_bound() {
    // samples offset from the grid centres by δ per axis: nearest-sample error
    // |Δu| ≤ |∇u| d, d = δ√3, so |ΔT| ≤ ρ(2|u|max|Δu| + |Δu|²) and, through the Hann
    // window (Σw = N/2) and the power scale, |ΔT̂| ≤ scale·N/2·max|ΔT|.
    let g = grid();
    let want = direct(&g);
    let delta = 0.02;
    let c: Vec<[f64; 3]> = centres(&g)
        .iter()
        .map(|x| [x[0] + delta, x[1] - delta, x[2] + delta])
        .collect();
    let d = foam_case("offset", &c, plan().samples_for(3));
    let case = OpenFoamCase::open(&d, None).unwrap();
    let mut acc = accumulator(&g);
    let rep = feed(&case, &Frame::default(), &g, 0.1, 0, RHO, &mut acc).unwrap();
    let dist = delta * 3f64.sqrt();
    assert!((rep.max_resample_distance - dist).abs() < 1e-12);
    let du = GRAD_U_MAX * dist;
    let u_max = (3.5f64.powi(2) + 0.3f64.powi(2) + 0.2f64.powi(2)).sqrt();
    let dt_max = RHO * (2.0 * u_max * du + du * du);
    let p = plan();
    let bound = p.power_scale() * p.block_len as f64 / 2.0 * dt_max;
    let (diff, max) = difference(acc.blocks(), want.blocks());
    println!("nearest resampling: max |ΔT̂| = {diff:.3e}, bound {bound:.3e}, max |T̂| {max:.3e}");
    assert!(diff > 0.0 && diff <= bound, "{diff} vs bound {bound}");
    assert!(
        bound < 0.35 * max,
        "the bound must say something: {bound} vs {max}"
    );
}

#[test]
fn frame_permutes_positions_and_components() {
    // the same case written with the series' axes (z, x, y) = project (x, y, z)
    let g = grid();
    let want = direct(&g);
    let frame = Frame::from_letters("yzx", [0.0; 3]).unwrap();
    // series axis a of project axis d: series[frame.axes[d]] = project[d]
    let to_series = |p: [f64; 3]| {
        let mut s = [0.0; 3];
        for d in 0..3 {
            s[frame.axes[d]] = p[d];
        }
        s
    };
    let c: Vec<[f64; 3]> = centres(&g).iter().map(|x| to_series(*x)).collect();
    let d = tmp("frame");
    std::fs::create_dir_all(d.join("0")).unwrap();
    foam_vectors(&d.join("0/C"), "C", &c);
    for m in 0..plan().samples_for(3) {
        let t = T0 + m as f64 * DT;
        std::fs::create_dir_all(d.join(format!("{t}"))).unwrap();
        let u: Vec<[f64; 3]> = centres(&g)
            .iter()
            .map(|x| to_series(velocity(*x, t)))
            .collect();
        foam_vectors(&d.join(format!("{t}/U")), "U", &u);
    }
    let case = OpenFoamCase::open(&d, None).unwrap();
    let mut acc = accumulator(&g);
    feed(&case, &frame, &g, 1e-9, 0, RHO, &mut acc).unwrap();
    let (diff, max) = difference(acc.blocks(), want.blocks());
    assert!(diff <= 1e-12 * max, "{diff} vs {max}");
    assert!(matches!(
        Frame::from_letters("xxz", [0.0; 3]),
        Err(LighthillError::Inconsistent { ref field, .. }) if field == "axes"
    ));
}

/// Little-endian bytes of `v` as Float64, with a UInt32 byte count in front.
fn counted(v: &[f64]) -> Vec<u8> {
    let mut b = ((v.len() * 8) as u32).to_le_bytes().to_vec();
    for x in v {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b
}

fn b64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for i in 0..4 {
            if i <= c.len() {
                s.push(A[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

#[derive(Clone, Copy, PartialEq)]
enum Enc {
    Ascii,
    Base64,
    AppendedRaw,
}

/// A VTU of hex8 cells, one per grid cell (nodes at the grid's faces), with U as point data
/// (at the nodes) and cell data (at the centres).
fn write_vtu(path: &Path, g: &Grid, t: f64, enc: Enc) {
    let (nx, ny, nz) = (g.nx, g.ny, g.nz);
    let node = |i: usize, j: usize, k: usize| i + (nx + 1) * (j + (ny + 1) * k);
    let mut pts = vec![];
    for k in 0..=nz {
        for j in 0..=ny {
            for i in 0..=nx {
                pts.extend([g.xf(i), g.yf(j), g.zf(k)]);
            }
        }
    }
    let mut conn = vec![];
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                for (a, b, c) in [
                    (0, 0, 0),
                    (1, 0, 0),
                    (1, 1, 0),
                    (0, 1, 0),
                    (0, 0, 1),
                    (1, 0, 1),
                    (1, 1, 1),
                    (0, 1, 1),
                ] {
                    conn.push(node(i + a, j + b, k + c) as f64);
                }
            }
        }
    }
    let offs: Vec<f64> = (1..=g.cells()).map(|c| (8 * c) as f64).collect();
    let types = vec![12.0; g.cells()];
    let pu: Vec<f64> = pts
        .chunks(3)
        .flat_map(|p| velocity([p[0], p[1], p[2]], t))
        .collect();
    let cu: Vec<f64> = centres(g).iter().flat_map(|x| velocity(*x, t)).collect();
    let mut appended = vec![];
    let mut array = |name: &str, ty: &str, comps: usize, v: &[f64]| -> String {
        let attrs = format!("type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\"");
        let as_f64 = ty == "Float64";
        match enc {
            Enc::Ascii => {
                let body: Vec<String> = v
                    .iter()
                    .map(|x| {
                        if as_f64 {
                            format!("{x:e}")
                        } else {
                            format!("{}", *x as i64)
                        }
                    })
                    .collect();
                format!(
                    "<DataArray {attrs} format=\"ascii\">{}</DataArray>\n",
                    body.join(" ")
                )
            }
            Enc::Base64 | Enc::AppendedRaw => {
                let bytes = if as_f64 {
                    counted(v)
                } else {
                    let mut b = ((v.len() * 4) as u32).to_le_bytes().to_vec();
                    for x in v {
                        b.extend_from_slice(&(*x as i32).to_le_bytes());
                    }
                    b
                };
                if enc == Enc::Base64 {
                    // VTK's way (header and data encoded apart) for the floats, one stream
                    // for the integers
                    let text = if as_f64 {
                        b64(&bytes[..4]) + &b64(&bytes[4..])
                    } else {
                        b64(&bytes)
                    };
                    format!("<DataArray {attrs} format=\"binary\">{text}</DataArray>\n")
                } else {
                    let off = appended.len();
                    appended.extend_from_slice(&bytes);
                    format!("<DataArray {attrs} format=\"appended\" offset=\"{off}\"/>\n")
                }
            }
        }
    };
    let mut xml = format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
        pts.len() / 3,
        g.cells()
    );
    xml += "<PointData>\n";
    xml += &array("U", "Float64", 3, &pu);
    xml += "</PointData>\n<CellData>\n";
    xml += &array("U", "Float64", 3, &cu);
    xml += "</CellData>\n<Points>\n";
    xml += &array("Points", "Float64", 3, &pts);
    xml += "</Points>\n<Cells>\n";
    xml += &array("connectivity", "Int32", 1, &conn);
    xml += &array("offsets", "Int32", 1, &offs);
    xml += &array("types", "Int32", 1, &types);
    xml += "</Cells>\n</Piece>\n</UnstructuredGrid>\n";
    let mut bytes = xml.into_bytes();
    if enc == Enc::AppendedRaw {
        bytes.extend_from_slice(b"<AppendedData encoding=\"raw\">\n_");
        bytes.extend_from_slice(&appended);
        bytes.extend_from_slice(b"\n</AppendedData>\n");
    }
    bytes.extend_from_slice(b"</VTKFile>\n");
    std::fs::write(path, bytes).unwrap();
}

fn vtu_series(name: &str, g: &Grid, enc: Enc, steps: usize) -> PathBuf {
    let d = tmp(name);
    let mut pvd = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    // listed in reverse: the reader sorts by time
    for m in (0..steps).rev() {
        let t = T0 + m as f64 * DT;
        write_vtu(&d.join(format!("u_{m}.vtu")), g, t, enc);
        pvd += &format!("<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"u_{m}.vtu\"/>\n");
    }
    pvd += "</Collection>\n</VTKFile>\n";
    std::fs::write(d.join("series.pvd"), pvd).unwrap();
    d.join("series.pvd")
}

#[test]
fn vtu_series_in_every_encoding_reproduces_the_direct_spectra() {
    let g = grid();
    let want = direct(&g);
    for (enc, name) in [
        (Enc::Ascii, "ascii"),
        (Enc::Base64, "base64"),
        (Enc::AppendedRaw, "raw"),
    ] {
        let pvd = vtu_series(name, &g, enc, plan().samples_for(3));
        // cell data: the vertex average of a box cell is its centre, exactly
        let s = VtuSeries::open(&pvd, "U", Association::Auto).unwrap();
        assert!(s.cell_data());
        let mut acc = accumulator(&g);
        let rep = feed(&s, &Frame::default(), &g, 1e-9, 0, RHO, &mut acc).unwrap();
        assert!(rep.max_resample_distance < 1e-12, "{name}");
        let (diff, max) = difference(acc.blocks(), want.blocks());
        assert!(diff <= 1e-12 * max, "{name}: {diff} vs {max}");
        // point data: the nodes are the faces, half a cell from the centres
        let s = VtuSeries::open(&pvd, "U", Association::Point).unwrap();
        assert!(!s.cell_data());
        assert_eq!(s.positions().len(), (g.nx + 1) * (g.ny + 1) * (g.nz + 1));
    }
}

#[test]
fn uneven_time_steps_are_refused_with_the_directory_names() {
    let g = grid();
    let d = foam_case("uneven", &centres(&g), 5);
    std::fs::rename(d.join(format!("{}", T0 + 4.0 * DT)), d.join("3.2")).unwrap();
    let e = OpenFoamCase::open(&d, None).unwrap_err();
    let LighthillError::Inconsistent { field, message } = &e else {
        panic!("{e}")
    };
    assert_eq!(field, "time steps");
    assert!(
        message.contains("2.875") && message.contains("3.2"),
        "{message}"
    );
}

#[test]
fn malformed_and_unsupported_fields_name_file_line_and_expectation() {
    let ok = b"FoamFile { format ascii; class volVectorField; }\ninternalField uniform (1 2 3);\n";
    assert_eq!(
        parse_vector_field(ok, "U", None).unwrap(),
        Field::Uniform([1.0, 2.0, 3.0])
    );
    let list = b"internalField nonuniform List<vector> 3{(1 0 0)};";
    assert_eq!(
        parse_vector_field(list, "U", Some(3)).unwrap(),
        Field::Values(vec![[1.0, 0.0, 0.0]; 3])
    );
    let bin = b"FoamFile\n{\n format binary;\n class volVectorField;\n}\n";
    assert!(matches!(
        parse_vector_field(bin, "U", None),
        Err(LighthillError::Unsupported { .. })
    ));
    let scalar = b"FoamFile { format ascii; class volScalarField; }\n";
    assert!(matches!(
        parse_vector_field(scalar, "p", None),
        Err(LighthillError::Parse { line: 1, ref expected, .. }) if expected.contains("volVectorField")
    ));
    let bad = b"internalField nonuniform List<vector>\n2\n(\n(1 0 0)\n(1 x 0)\n);\n";
    match parse_vector_field(bad, "0.5/U", Some(2)) {
        Err(LighthillError::Parse {
            path,
            line,
            expected,
            found,
        }) => {
            assert_eq!((path.as_str(), line), ("0.5/U", 5));
            assert!(
                expected.contains("number") && found.contains('x'),
                "{expected} / {found}"
            );
        }
        r => panic!("{r:?}"),
    }
    let short = b"internalField nonuniform List<vector> 2 ( (1 0 0) );";
    assert!(matches!(
        parse_vector_field(short, "U", Some(3)),
        Err(LighthillError::Parse { .. })
    ));
    assert!(matches!(
        parse_vector_field(&[0x1f, 0x8b, 8, 0], "U.gz", None),
        Err(LighthillError::Unsupported { .. })
    ));
    let missing = tmp("missing");
    assert!(matches!(
        OpenFoamCase::open(&missing, None),
        Err(LighthillError::Inconsistent { .. })
    ));
    assert!(matches!(
        OpenFoamCase::open(&missing.join("nope"), None),
        Err(LighthillError::Io { .. })
    ));
}

#[test]
fn a_source_grid_outside_the_les_is_refused() {
    let g = grid();
    let d = foam_case("gap", &centres(&g), 3);
    let case = OpenFoamCase::open(&d, None).unwrap();
    let big = Grid::uniform([6, 4, 5], [0.0, -1.0, 0.5], [3.0, 0.8, 1.0]).unwrap();
    let mut acc = accumulator(&big);
    let e = feed(&case, &Frame::default(), &big, 0.1, 0, RHO, &mut acc).unwrap_err();
    assert!(
        matches!(e, LighthillError::Inconsistent { ref field, .. } if field == "max_gap"),
        "{e}"
    );
}
