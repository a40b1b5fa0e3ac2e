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
    let t = PeriodicTrack::seed(&rigid_rail(0.06), FastenerLayout::Springs(4)).unwrap();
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
    let t = PeriodicTrack::seed(&rigid_rail(section), FastenerLayout::Springs(4)).unwrap();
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
    let t = PeriodicTrack::seed(&rigid_rail(0.06), FastenerLayout::Springs(4)).unwrap();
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
    let t = PeriodicTrack::seed(&rigid_rail(0.06), FastenerLayout::Springs(4)).unwrap();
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
        .add_cells("bar", railnoise_fem::ElementType::Hex8, conn)
        .unwrap();
    let steel = ElasticMaterial::new("bar", 2.1e11, 0.3, 7850.0, 0.0).unwrap();
    let model = StructuralModel::new(space, vec![("bar".into(), steel)]).unwrap();
    let e = PeriodicTrack::from_model("bar", model, 1.0, 0.05, vec![]);
    assert!(matches!(e, Err(StructureError::PeriodicFaces { .. })));
}
