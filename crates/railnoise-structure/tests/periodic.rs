//! The periodic (Floquet–Bloch) cell: verification against the periodically
//! supported Euler–Bernoulli beam, the Floquet quadrature's rate, the solid
//! cell of the seed rail against the analytic discrete-support model.

use railnoise_core::c64;
use railnoise_fem::LinearSolver;
use railnoise_structure::{
    verify_periodic_beam, ElasticMaterial, FastenerLayout, FloquetMethod, Foundation, PeriodicBeam,
    PeriodicTrack, TrackParameters,
};

const FREQS: [f64; 6] = [100.0, 300.0, 600.0, 1000.0, 1500.0, 2500.0];

/// The rigid-foundation rail; `section` is the section element size (the
/// CLI uses 0.03 m; 0.06 m keeps the CI tests fast).
fn rigid_rail(section: f64) -> TrackParameters {
    TrackParameters {
        rail: ElasticMaterial::new("rail", 2.1e11, 0.3, 7850.0, 0.02).unwrap(),
        fastener_stiffness: 6e7,
        fastener_damping: 1e4,
        spacing: 0.65,
        spans: 8,
        foundation: Foundation::Rigid,
        element_size: 0.1,
        section_element_size: section,
        slab_element_size: 0.3,
    }
}

/// The coarse rigid-rail cell (section 0.06 m), built once for the tests that share it
/// (its assembly and symbolic analysis are most of a CI test's time).
fn coarse_cell() -> &'static PeriodicTrack {
    static CELL: std::sync::OnceLock<PeriodicTrack> = std::sync::OnceLock::new();
    CELL.get_or_init(|| PeriodicTrack::seed(&rigid_rail(0.06), FastenerLayout::Springs(4)).unwrap())
}

#[test]
fn beam_cell_matches_closed_form_floquet_solution() {
    let beam = PeriodicBeam::default();
    let mut errs = Vec::new();
    for ne in [8, 16, 64] {
        let r = verify_periodic_beam(&beam, ne, &FREQS).unwrap();
        eprintln!(
            "ne {ne}: response {:.3e} dispersion {:.3e} infinite {:.3e}",
            r.response_rel_error, r.dispersion_rel_error, r.infinite_rel_error
        );
        errs.push(r);
    }
    // Hermite cubics: fourth order in h
    for (name, e8, e16) in [
        (
            "response",
            errs[0].response_rel_error,
            errs[1].response_rel_error,
        ),
        (
            "dispersion",
            errs[0].dispersion_rel_error,
            errs[1].dispersion_rel_error,
        ),
        (
            "infinite",
            errs[0].infinite_rel_error,
            errs[1].infinite_rel_error,
        ),
    ] {
        let rate = (e8 / e16).log2();
        assert!((3.7..4.3).contains(&rate), "{name}: rate {rate}");
    }
    assert!(errs[2].max_rel_error < 1e-6, "{}", errs[2].max_rel_error);
}

#[test]
fn floquet_trapezoid_converges_geometrically_at_the_least_decaying_wave_rate() {
    let beam = PeriodicBeam::default();
    let cell = beam.cell(16).unwrap();
    let n = cell.n_dofs();
    let mut f = vec![c64::new(0.0, 0.0); n];
    f[16] = c64::new(1.0, 0.0); // above the support
    for freq in [300.0, 1000.0] {
        let c = cell.condense(freq, std::slice::from_ref(&f)).unwrap();
        let exact = cell
            .span_response(&c, &cell.infinite(&c, 0).unwrap(), 0, 0)
            .unwrap()[16];
        let w1 = c.bloch_waves().unwrap()[0];
        // predicted ratio per κ point: e^{−|Im κ₁| L}
        let predicted = (w1.kappa.im * beam.span).exp();
        let mut errs = Vec::new();
        for np in [16, 32, 64, 128] {
            let fl = cell.floquet(&c, 0, np).unwrap();
            let a = cell.span_response(&c, &fl, 0, 0).unwrap()[16];
            errs.push(((a - exact).norm() / exact.norm(), np));
        }
        eprintln!(
            "{freq} Hz: Im κ₁ = {:.4e} 1/m, errors {errs:?}",
            w1.kappa.im
        );
        // the rule is a ring of N cells: error ~ e^{−|Im κ₁| N L}
        let (e1, n1) = errs[1];
        let (e2, n2) = errs[2];
        let measured = (e2 / e1).powf(1.0 / (n2 - n1) as f64);
        assert!(
            (measured.ln() / predicted.ln() - 1.0).abs() < 0.1,
            "{freq} Hz: measured ratio {measured}, predicted {predicted}"
        );
    }
}

#[test]
fn condensed_bloch_response_equals_the_direct_bloch_operator_solve() {
    let t = coarse_cell();
    let dof = t.rail_top_dof(-0.5 * t.length()).unwrap();
    let f = t.unit_load(dof).unwrap();
    let cases: &[(f64, f64)] = if slow() {
        &[(400.0, 0.3), (1200.0, -0.8)]
    } else {
        &[(1200.0, -0.8)]
    };
    for &(freq, kl) in cases {
        let kappa = kl * std::f64::consts::PI / t.length();
        let c = t.cell.condense(freq, std::slice::from_ref(&f)).unwrap();
        let u = t.cell.bloch_response(&c, 0, kappa).unwrap();
        let (a, mut b) = t.cell.bloch_operator(freq, kappa, &f).unwrap();
        let mut lu = railnoise_fem::SparseLu::new();
        lu.analyse(a.pattern()).unwrap();
        lu.factorise(&a).unwrap();
        lu.solve_in_place(&mut b).unwrap();
        let tr = t.cell.bloch_reduction(c64::new(kappa, 0.0));
        let max = u.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let err = u
            .iter()
            .zip(&tr)
            .map(|(ui, &(j, fj))| (ui - fj * b[j]).norm())
            .fold(0.0, f64::max);
        assert!(err < 1e-9 * max, "{freq} Hz: {err} vs {max}");
    }
}

fn slow() -> bool {
    std::env::var("RAILNOISE_SLOW_TESTS").is_ok_and(|v| v == "1")
}

#[test]
fn solid_rigid_rail_against_discrete_timoshenko() {
    use railnoise_core::Receptance;
    use railnoise_rolling::track::{
        en15461_decay_rate, en15461_positions, DiscreteTrack, Elastic, LoadPosition, RailBeam,
        Support,
    };
    // the CLI's section mesh in the slow run, a coarse one in CI
    let (section, freqs, tol_db): (f64, &[f64], f64) = if slow() {
        (0.03, &[100.0, 200.0, 400.0, 700.0, 1000.0, 1500.0], 3.0)
    } else {
        (0.06, &[700.0], 3.0)
    };
    let fine;
    let t = if section == 0.06 {
        coarse_cell()
    } else {
        fine = PeriodicTrack::seed(&rigid_rail(section), FastenerLayout::Springs(4)).unwrap();
        &fine
    };
    eprintln!("cell dofs {} face {}", t.cell.n_dofs(), t.cell.n_face());
    let rail = RailBeam {
        youngs_modulus: 2.1e11,
        shear_modulus: 2.1e11 / 2.6,
        density: 7850.0,
        area: 7.745e-3,
        second_moment: 3.217e-5,
        shear_coefficient: 0.4,
        loss_factor: 0.02,
        mass_per_length: 60.64,
    };
    let sup = Support {
        pad: Elastic {
            stiffness: 6e7,
            damping: 1e4,
            loss_factor: 0.0,
        },
        lower: None,
    };
    let d = t.length();
    let an = DiscreteTrack::new(rail, sup, d, 201, LoadPosition::MidSpan).unwrap();
    let positions = en15461_positions(d);
    let fe = t
        .transfer(freqs, -0.5 * d, &positions, FloquetMethod::Exact)
        .unwrap();
    for (i, &f) in freqs.iter().enumerate() {
        let a = an.receptance(f).unwrap();
        let dr_an = an.decay_rate_en15461(f).unwrap();
        let dr_fe = en15461_decay_rate(&positions, &fe[i]);
        let db = 20.0 * (fe[i][0].norm() / a.norm()).log10();
        eprintln!(
            "{f} Hz: |a| FE {:.4e} analytic {:.4e} ({db:+.2} dB); decay FE {dr_fe:.3} \
             analytic {dr_an:.3} dB/m",
            fe[i][0].norm(),
            a.norm(),
        );
        assert!(db.abs() < tol_db, "{f} Hz: {db} dB");
        assert!(
            (dr_fe / dr_an).log2().abs() < 0.5,
            "{f} Hz: decay FE {dr_fe} vs analytic {dr_an} dB/m"
        );
    }
}

#[test]
fn pinned_pinned_frequency_matches_timoshenko() {
    use railnoise_structure::TimoshenkoBeam;
    let t = coarse_cell();
    let fpp = t.pinned_pinned_frequency(900.0).unwrap();
    let e = 2.1e11;
    let b = TimoshenkoBeam::new(e, e / 2.6, 7850.0, 7.745e-3, 3.217e-5, 0.4, 0.65).unwrap();
    let (f_t, _) = b.pinned_pinned_hz(1);
    eprintln!("pinned-pinned: FE {fpp:.1} Hz, Timoshenko {f_t:.1} Hz");
    assert!((fpp / f_t - 1.0).abs() < 0.02, "{fpp} vs {f_t}");
}

#[test]
fn error_variants() {
    use railnoise_structure::StructureError;
    let beam = PeriodicBeam::default();
    assert!(matches!(
        beam.cell(7),
        Err(StructureError::OutOfRange { ref field, .. }) if field.contains("elements")
    ));
    let cell = beam.cell(8).unwrap();
    let c = cell.condense(500.0, &[]).unwrap();
    assert!(matches!(
        cell.floquet(&c, 0, 7),
        Err(StructureError::OutOfRange { ref field, .. }) if field == "floquet points"
    ));
    assert!(matches!(
        cell.infinite(&c, 0),
        Err(StructureError::BadIndex { .. })
    ));
    // a face DOF listed twice
    assert!(matches!(
        railnoise_structure::PeriodicCell::new(
            cell.matrices.clone(),
            cell.reduction.clone(),
            0.65,
            vec![0, 1],
            vec![0, 17],
        ),
        Err(StructureError::PeriodicFaces { .. })
    ));
    let t = coarse_cell();
    assert!(matches!(
        t.rail_top_dof(1.0),
        Err(StructureError::OutOfRange { .. })
    ));
}

#[test]
fn end_faces_that_do_not_match_are_an_error() {
    use railnoise_structure::{ElasticMaterial, StructuralModel, StructureError};
    // a hex8 bar over x in [-0.5, 0.5] whose right face is shifted in z
    let mut nodes = Vec::new();
    for &x in &[-0.5, 0.0, 0.5] {
        for &(y, z) in &[(0.0, 0.0), (0.1, 0.0), (0.1, 0.1), (0.0, 0.1)] {
            let dz = if x > 0.4 { 0.01 } else { 0.0 };
            nodes.push([x, y, z + dz]);
        }
    }
    let mut space = railnoise_fem::FeSpace::new(nodes, 3).unwrap();
    let conn: Vec<usize> = (0..2)
        .flat_map(|e| (0..8).map(move |k| 4 * e + k))
        .collect();
    space
        .add_cells("bar", railnoise_fem::CellType::Hex8, conn)
        .unwrap();
    let steel = ElasticMaterial::new("bar", 2.1e11, 0.3, 7850.0, 0.0).unwrap();
    let model = StructuralModel::new(space, vec![("bar".into(), steel)]).unwrap();
    let e = PeriodicTrack::from_model("bar", model, 1.0, 0.05, vec![]);
    assert!(matches!(e, Err(StructureError::PeriodicFaces { .. })));
}

/// The finite model with symmetric ends converging to the infinite track as
/// its spans grow: the mid-span point receptance of 2…16 spans against the
/// periodic (exact) answer, per frequency. Slow (several Krylov models).
#[test]
fn finite_spans_converge_to_the_periodic_track() {
    if !slow() {
        return;
    }
    use railnoise_structure::SeedStructure;
    let freqs = [200.0, 400.0, 630.0, 800.0, 1000.0, 1250.0, 1600.0];
    let p = rigid_rail(0.03);
    let t = PeriodicTrack::seed(&p, FastenerLayout::Springs(4)).unwrap();
    let tm = std::time::Instant::now();
    let per = t
        .point_receptance(&freqs, -0.5 * t.length(), FloquetMethod::Exact)
        .unwrap();
    eprintln!(
        "periodic: {} DOFs ({} per face), {} frequencies in {:?}",
        t.cell.n_dofs(),
        t.cell.n_face(),
        freqs.len(),
        tm.elapsed()
    );
    let mut worst = Vec::new();
    for spans in [2, 4, 8, 16] {
        let tm = std::time::Instant::now();
        let s = SeedStructure::track_with_layout(
            &TrackParameters { spans, ..p.clone() },
            FastenerLayout::Springs(4),
        )
        .unwrap();
        let fin = s.point_receptance(&freqs, None, || {}).unwrap();
        let db: Vec<f64> = fin
            .points
            .iter()
            .zip(&per.points)
            .map(|(a, b)| 20.0 * (a.magnitude / b.magnitude).log10())
            .collect();
        eprintln!(
            "{spans} spans: {} DOFs, {:?}; dB vs periodic per frequency {freqs:?}: {:?}",
            s.n_dofs(),
            tm.elapsed(),
            db.iter().map(|d| format!("{d:+.2}")).collect::<Vec<_>>()
        );
        worst.push(db.iter().fold(0.0f64, |m, d| m.max(d.abs())));
    }
    // more spans, closer to the infinite track
    assert!(worst[3] < worst[0], "{worst:?}");
}

/// Where the waves die before the model's ends the finite model must be the infinite track:
/// with a rail loss factor of 1 and 8 spans (5.2 m round trip to the symmetric ends and
/// back), the wave reflected at the ends returns tens of dB down,
/// and the finite mid-span receptance matches the periodic (exact) one within 0.2–0.3 dB.
/// This separates the two suspects of the 6.6 dB gap at the seed's damping: an error in the
/// periodic path would stay; the finite model's standing waves vanish.
#[test]
fn heavily_damped_finite_track_equals_the_periodic_track() {
    // Slow only: 2 spans at η = 1 (the largest loss factor allowed) are still 2.3 dB off at
    // 1250 Hz (the images return only ~5 dB down), so the check needs 8 spans. The CI
    // variant of this question is the images test below.
    if !slow() {
        eprintln!("skipped: set RAILNOISE_SLOW_TESTS=1");
        return;
    }
    use railnoise_structure::SeedStructure;
    let mut p = rigid_rail(0.06);
    let (spans, eta, freqs, tol_db): (usize, f64, &[f64], f64) =
        (8, 1.0, &[500.0, 800.0, 1250.0, 2000.0], 0.2);
    p.rail = ElasticMaterial::new("rail", 2.1e11, 0.3, 7850.0, eta).unwrap();
    let t = PeriodicTrack::seed(&p, FastenerLayout::Springs(4)).unwrap();
    let per = t
        .point_receptance(freqs, -0.5 * t.length(), FloquetMethod::Exact)
        .unwrap();
    let s = SeedStructure::track_with_layout(
        &TrackParameters { spans, ..p.clone() },
        FastenerLayout::Springs(4),
    )
    .unwrap();
    let fin = s.point_receptance(freqs, None, || {}).unwrap();
    for ((f, a), b) in freqs.iter().zip(&fin.points).zip(&per.points) {
        let db = 20.0 * (a.magnitude / b.magnitude).log10();
        let decay = if slow() {
            t.bloch_waves(*f).unwrap()[0].decay_db_per_m
        } else {
            f64::NAN
        };
        eprintln!(
            "{f} Hz, {spans} spans, η {eta}: {db:+.3} dB vs periodic; least decay {decay:.3} dB/m"
        );
        assert!(db.abs() < tol_db, "{f} Hz: {db} dB");
    }
}

/// The seed's slab track with the CLI's mesh (rail h 0.1 m, section 0.03 m, slab 0.3 m,
/// four springs per pad): the chain's `fe-8-span` and `periodic` models.
fn seed_slab_track(spans: usize) -> TrackParameters {
    use railnoise_structure::SlabLayer;
    let concrete = |name: &str, e: f64, rho: f64, eta: f64| {
        ElasticMaterial::new(name, e, 0.2, rho, eta).unwrap()
    };
    TrackParameters {
        rail: ElasticMaterial::new("rail", 2.1e11, 0.3, 7850.0, 0.02).unwrap(),
        fastener_stiffness: 6e7,
        fastener_damping: 1e4,
        spacing: 0.65,
        spans,
        foundation: Foundation::Slab {
            slab: SlabLayer {
                material: concrete("slab", 3.57e10, 2500.0, 0.02),
                width: 2.55,
                thickness: 0.20,
            },
            mortar: SlabLayer {
                material: concrete("mortar", 7e9, 1800.0, 0.1),
                width: 2.55,
                thickness: 0.03,
            },
            base_plate: SlabLayer {
                material: concrete("base plate", 3.65e10, 2500.0, 0.02),
                width: 2.95,
                thickness: 0.30,
            },
        },
        element_size: 0.1,
        section_element_size: 0.03,
        slab_element_size: 0.3,
    }
}

/// The measurement of `docs/performance.md` and the manual (release, ~15 min on 2 shared
/// cores): the seed slab track's mid-span receptance over 21 third-octave bands
/// (100 Hz–10 kHz) from the periodic cell and from the finite model of 2, 4, 8 and 16
/// spans, their cost and DOFs in the same run, and the spans each band needs for 1 dB.
/// `RAILNOISE_MEASURE=1 cargo test --release -p railnoise-structure --test periodic
/// seed_slab_track_spans_against_the_periodic_track -- --nocapture`
#[test]
fn seed_slab_track_spans_against_the_periodic_track() {
    if std::env::var("RAILNOISE_MEASURE").is_err() {
        eprintln!("skipped: set RAILNOISE_MEASURE=1 (release)");
        return;
    }
    use railnoise_rolling::track::{en15461_decay_rate, en15461_positions};
    use railnoise_structure::SeedStructure;
    let bands: Vec<f64> = (0..21)
        .map(|i| 100.0 * 10f64.powf(i as f64 / 10.0))
        .collect();
    let tm = std::time::Instant::now();
    let t = PeriodicTrack::seed(&seed_slab_track(1), FastenerLayout::Springs(4)).unwrap();
    let build = tm.elapsed();
    let positions = en15461_positions(t.length());
    let tm = std::time::Instant::now();
    let rows = t
        .transfer(&bands, -0.5 * t.length(), &positions, FloquetMethod::Exact)
        .unwrap();
    let sweep = tm.elapsed();
    eprintln!(
        "periodic cell: {} DOFs ({} per face); build {build:.1?}, 21 bands {sweep:.1?}",
        t.cell.n_dofs(),
        t.cell.n_face()
    );
    let per: Vec<f64> = rows.iter().map(|r| r[0].norm()).collect();
    let decay: Vec<f64> = rows
        .iter()
        .map(|r| en15461_decay_rate(&positions, r))
        .collect();
    let span_counts = [2usize, 4, 8, 16];
    let mut db = Vec::new();
    for &spans in &span_counts {
        let tm = std::time::Instant::now();
        let s =
            SeedStructure::track_with_layout(&seed_slab_track(spans), FastenerLayout::Springs(4))
                .unwrap();
        let built = tm.elapsed();
        let fin = s.point_receptance(&bands, None, || {}).unwrap();
        let d: Vec<f64> = fin
            .points
            .iter()
            .zip(&per)
            .map(|(a, b)| 20.0 * (a.magnitude / b).log10())
            .collect();
        eprintln!(
            "{spans} spans: {} DOFs, build {built:.1?}, Krylov model + 21 bands {:.1?}",
            s.n_dofs(),
            tm.elapsed() - built
        );
        db.push(d);
    }
    eprintln!("| band Hz | periodic |a_r| m/N | decay dB/m | 2 | 4 | 8 | 16 spans (dB vs periodic) | spans for 1 dB |");
    let mut worst = [0.0f64; 4];
    for (i, f) in bands.iter().enumerate() {
        // the fewest spans within 1 dB from there on
        let need = (0..span_counts.len())
            .find(|&k| (k..span_counts.len()).all(|j| db[j][i].abs() <= 1.0))
            .map_or("> 16".to_string(), |k| span_counts[k].to_string());
        eprintln!(
            "| {f:.0} | {:.3e} | {:.2} | {:+.2} | {:+.2} | {:+.2} | {:+.2} | {need} |",
            per[i], decay[i], db[0][i], db[1][i], db[2][i], db[3][i]
        );
        for k in 0..4 {
            worst[k] = worst[k].max(db[k][i].abs());
        }
    }
    eprintln!("worst |ΔdB| per span count {span_counts:?}: {worst:?}");
    assert!(decay.iter().all(|d| *d > 0.0), "{decay:?}");
    let mean = |k: usize| db[k].iter().map(|d| d.abs()).sum::<f64>() / bands.len() as f64;
    assert!(
        mean(3) < mean(0),
        "mean |ΔdB| 16 spans {} vs 2 spans {}",
        mean(3),
        mean(0)
    );
}

/// The inverse Floquet transform of the solid cell converges to the exact (cyclic
/// reduction) answer at 500–2000 Hz: the trapezoid error at the mid-span rail top falls
/// geometrically with the κ points (a ring of N spans: the images N spans away). So the
/// exact path, the chain's default, is the limit of the Brillouin-zone integral there too.
#[test]
fn solid_cell_floquet_quadrature_converges_to_the_exact_response() {
    let t = coarse_cell();
    let dof = t.rail_top_dof(-0.5 * t.length()).unwrap();
    let freqs: &[f64] = if slow() {
        &[500.0, 1000.0, 2000.0]
    } else {
        &[1000.0]
    };
    let load = t.unit_load(dof).unwrap();
    let r = t.cell.reduction.reduced(dof).unwrap();
    for &f in freqs {
        // one condensation, then each rule on it
        let c = t.cell.condense(f, std::slice::from_ref(&load)).unwrap();
        let exact = t.cell.infinite(&c, 0).unwrap();
        let a = t.cell.span_response(&c, &exact, 0, 0).unwrap()[r];
        let errs: Vec<f64> = [16usize, 32, 64, 128]
            .iter()
            .map(|&n| {
                let fl = t.cell.floquet(&c, 0, n).unwrap();
                (t.cell.span_response(&c, &fl, 0, 0).unwrap()[r] - a).norm() / a.norm()
            })
            .collect();
        let rate = (errs[3] / errs[1]).powf(1.0 / 96.0);
        eprintln!(
            "{f} Hz: trapezoid errors at 16/32/64/128 points {errs:?}, ratio per point {rate:.4}"
        );
        assert!(errs[3] < errs[2] && errs[2] < errs[1], "{f} Hz: {errs:?}");
        assert!(errs[3] < 1e-3, "{f} Hz: {errs:?}");
    }
}

/// The finite model's symmetric ends (u_x = 0, free shear) are mirror planes at mid-span, so
/// the N-span model is the infinite track loaded at every x = m·N·L (the images of the
/// contact): its point receptance is exactly Σ_m a_∞(m·N·L), the periodic track's rail-top
/// transfer receptances summed over the images. At the seed's damping this reproduces the
/// finite model's standing-wave dips and peaks (the 6.6 dB above 400 Hz) from the periodic
/// path alone: the gap is the finite model's images, and the periodic answer is the
/// infinite track's.
#[test]
fn finite_model_is_the_periodic_track_plus_the_images_of_its_symmetric_ends() {
    use railnoise_structure::SeedStructure;
    let (spans, freqs): (usize, &[f64]) = if slow() {
        (8, &[400.0, 814.0, 1149.0])
    } else {
        (2, &[1000.0])
    };
    let t = coarse_cell();
    let l = t.length();
    let period = spans as f64 * l;
    // images out to ≥ 150 m: at ≥ 0.5 dB/m they are 75 dB down
    let m_max = (150.0 / period).ceil() as i64;
    let distances: Vec<f64> = (-m_max..=m_max).map(|m| m as f64 * period).collect();
    let a = t
        .transfer(freqs, -0.5 * l, &distances, FloquetMethod::Exact)
        .unwrap();
    let s = SeedStructure::track_with_layout(
        &TrackParameters {
            spans,
            ..rigid_rail(0.06)
        },
        FastenerLayout::Springs(4),
    )
    .unwrap();
    let fin = s.point_receptance(freqs, None, || {}).unwrap();
    for (i, f) in freqs.iter().enumerate() {
        let centre = m_max as usize;
        let images: c64 = a[i].iter().sum();
        let alone = a[i][centre];
        let fe = c64::new(fin.points[i].re, fin.points[i].im);
        let db = |x: c64| 20.0 * (x.norm() / fe.norm()).log10();
        eprintln!(
            "{f} Hz, {spans} spans: infinite track {:+.2} dB, with the images {:+.3} dB from \
             the finite model (phase {:+.4} rad)",
            db(alone),
            db(images),
            (images / fe).arg()
        );
        // The images close the gap to the two models' own difference (their meshes along x
        // differ between the pads; 0.1 dB where the images are negligible, see
        // `heavily_damped_finite_track_equals_the_periodic_track`). Measured (release):
        // 2 spans at 1000 Hz −19.28 → +0.63 dB, 8 spans at 400 Hz −2.48 → +0.19 dB.
        assert!(
            db(images).abs() < 0.1 * db(alone).abs() && db(images).abs() < 1.0,
            "{f} Hz: {} dB with the images, {} dB without",
            db(images),
            db(alone)
        );
    }
}
