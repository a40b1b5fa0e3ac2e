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

fn rigid_rail_params() -> TrackParameters {
    TrackParameters {
        rail: ElasticMaterial::new("rail", 2.1e11, 0.3, 7850.0, 0.02).unwrap(),
        fastener_stiffness: 6e7,
        fastener_damping: 1e4,
        spacing: 0.65,
        spans: 8,
        foundation: Foundation::Rigid,
        element_size: 0.1,
        section_element_size: 0.03,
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
    let t = PeriodicTrack::seed(&rigid_rail_params(), FastenerLayout::Springs(4)).unwrap();
    let dof = t.rail_top_dof(-0.5 * t.length()).unwrap();
    let f = t.unit_load(dof).unwrap();
    for (freq, kl) in [(400.0, 0.3), (1200.0, -0.8)] {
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

#[test]
fn solid_rigid_rail_against_discrete_timoshenko() {
    use railnoise_core::Receptance;
    use railnoise_rolling::track::{DiscreteTrack, Elastic, LoadPosition, RailBeam, Support};
    let t = PeriodicTrack::seed(&rigid_rail_params(), FastenerLayout::Springs(4)).unwrap();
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
    let an = DiscreteTrack::new(rail, sup, 0.65, 201, LoadPosition::MidSpan).unwrap();
    let freqs = [100.0, 200.0, 400.0, 700.0, 1000.0, 1500.0];
    let tm = std::time::Instant::now();
    let (fe, decay) = t
        .point_receptance(&freqs, -0.5 * t.length(), FloquetMethod::Exact, || {})
        .unwrap();
    eprintln!("periodic sweep {:?}", tm.elapsed());
    for (i, &f) in freqs.iter().enumerate() {
        let a = an.receptance(f).unwrap();
        let sol = an.solve(f).unwrap();
        let d = 0.65;
        let dr = 20.0 * (sol.at(20.0 * d).norm() / sol.at(40.0 * d).norm()).log10() / (20.0 * d);
        let p = fe.points[i];
        eprintln!(
            "{f} Hz: |a| FE {:.4e} analytic {:.4e} ({:+.2} dB); decay FE {:.3} analytic {:.3} dB/m",
            p.magnitude,
            a.norm(),
            20.0 * (p.magnitude / a.norm()).log10(),
            decay[i],
            dr
        );
    }
    let fpp = t.pinned_pinned_frequency(900.0).unwrap();
    eprintln!("pinned-pinned {fpp} Hz");
}
