//! The coupled model and the CNOSSOS-EU mode.

use approx::assert_relative_eq;
use railnoise_core::{Air, BandSet, Quantity, Receiver, Spectrum};
use railnoise_rolling::radiation::{rail_radiation_efficiency, wheel_radiation_efficiency};
use railnoise_rolling::*;

/// The seed's continuously supported Timoshenko rail on the slab.
fn seed_track() -> ContinuousTrack {
    let d = 0.65;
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
    let support = Support {
        pad: Elastic {
            stiffness: 6e7 / d,
            damping: 1e4 / d,
            loss_factor: 0.0,
        },
        lower: Some((
            637.5,
            Elastic {
                stiffness: 7e9 * 1.275 / 0.03,
                damping: 0.0,
                loss_factor: 0.1,
            },
        )),
    };
    ContinuousTrack::new(rail, support, BeamTheory::Timoshenko).unwrap()
}

fn seed_wheel() -> ModalWheel {
    ModalWheel::default_920mm(2000.0)
}

fn seed_model() -> RollingModel {
    RollingModel {
        track: Box::new(seed_track()),
        wheel: Box::new(seed_wheel()),
        contact_receptance: 1e-9,
        rail_radius: 0.088,
        slab_width: 1.275,
        support_spacing: 0.65,
        air: Air::default(),
        geometry: SourceGeometry {
            rail_y: 0.75,
            rail_z: -0.09,
            wheel_z: 0.46,
            slab_z: -0.2,
        },
        frequencies_per_band: 8,
        coupling_frequencies_per_band: model::FINE_FREQUENCIES_PER_BAND,
    }
}

#[test]
fn rail_cylinder_efficiency_limits() {
    // Low frequency (π/2)(ka)³, high frequency 1.
    let x = 0.01;
    assert_relative_eq!(
        rail_radiation_efficiency(x).unwrap(),
        std::f64::consts::FRAC_PI_2 * x.powi(3),
        max_relative = 1e-3
    );
    assert_relative_eq!(
        rail_radiation_efficiency(200.0).unwrap(),
        1.0,
        epsilon = 0.01
    );
    assert!(wheel_radiation_efficiency(ModeFamily::Axial, 2, 0.1) < 1e-6);
    assert!(wheel_radiation_efficiency(ModeFamily::Axial, 2, 30.0) > 0.99);
}

#[test]
fn receiver_pressure_is_consistent_with_sound_power_far_away() {
    // Far from the track the line integral of the rail tends to the line-source law
    // p² → ρc W/(2π) · π/d / (length scale) ... checked here through the wheel point source:
    // p² = ρc W/(2π r²) exactly.
    let m = seed_model();
    let bands = BandSet::thirds(1000.0, 1000.0).unwrap();
    let r = Receiver::new("far", 0.75 + 30.0, 0.46);
    let t = m.band_transfers(&bands, &[r], None).unwrap();
    let rho_c = Air::default().impedance();
    assert_relative_eq!(
        t[0].receivers[0][1],
        rho_c * t[0].wheel_power / (2.0 * std::f64::consts::PI * 900.0),
        max_relative = 1e-9
    );
    // A rail line source seen from 30 m: W' is concentrated within a few metres, so it looks
    // like a point source of power W_rail.
    let far_rail =
        rho_c * t[0].rail_power / (2.0 * std::f64::consts::PI * (30f64.powi(2) + 0.09f64.powi(2)));
    assert_relative_eq!(t[0].receivers[0][0], far_rail, max_relative = 0.05);
}

#[test]
fn seed_band_transfers_are_physical() {
    let m = seed_model();
    let bands = BandSet::seed();
    let t = m.band_transfers(&bands, &[], None).unwrap();
    for b in &t {
        for v in [
            b.force,
            b.wheel_velocity,
            b.rail_velocity,
            b.rail_power,
            b.wheel_power,
            b.slab_power,
        ] {
            assert!(v.is_finite() && v > 0.0, "{} Hz", b.nominal_hz);
        }
        // The force per unit roughness is bounded by the contact spring: |p/R| ≤ ~1/a_c away
        // from antiresonances of the wheel+rail sum.
        assert!(
            b.force.sqrt() < 20.0 / 1e-9,
            "{} Hz: {}",
            b.nominal_hz,
            b.force.sqrt()
        );
    }
    // Rail dominates the mid frequencies away from wheel modes (TWINS predictions; the seed
    // finds 73 % rail overall), and the slab is negligible (the seed: 0.1 %).
    let i = bands.position_of(630.0).unwrap();
    assert!(t[i].rail_power > t[i].wheel_power);
    assert!(t[i].rail_power > 10.0 * t[i].slab_power);
}

#[test]
fn cnossos_mode_reproduces_the_tabulated_sums_exactly() {
    let bands = BandSet::thirds(50.0, 10000.0).unwrap();
    let track = cnossos::transfer_table("track", "monoblock-soft").unwrap();
    let wheel = cnossos::transfer_table("wheel", "920mm").unwrap();
    // 0 dB roughness, one axle: the emission is the table itself.
    let zero = Spectrum::from_levels(bands.clone(), Quantity::Roughness, vec![0.0; 24]).unwrap();
    let e = cnossos::emission_from_roughness(&zero, "monoblock-soft", "920mm", 1.0).unwrap();
    for i in 0..24 {
        assert_eq!(e.track.levels_db[i], track[i].1);
        assert_eq!(e.wheel.levels_db[i], wheel[i].1);
    }
    // A real roughness and 4 axles: L_W = L_R,TOT + L_H + 10 lg 4 in every band.
    let rail = TableRoughness::cnossos_rail("iso3095-limit").unwrap();
    let w = TableRoughness::cnossos_wheel("disc-braked").unwrap();
    let a3 = TableRoughness::cnossos_contact_filter("50kN-920mm").unwrap();
    let e = cnossos::emission(
        &rail,
        &w,
        &a3,
        300.0 / 3.6,
        &bands,
        BandConversion::EnergyLogInterpolation,
        "monoblock-soft",
        "920mm",
        4.0,
    )
    .unwrap();
    for i in 0..24 {
        let lr = e.roughness.levels_db[i];
        assert_relative_eq!(
            e.track.levels_db[i],
            lr + track[i].1 + 10.0 * 4f64.log10(),
            epsilon = 1e-12
        );
        assert_relative_eq!(
            e.wheel.levels_db[i],
            lr + wheel[i].1 + 10.0 * 4f64.log10(),
            epsilon = 1e-12
        );
        let tot = 10.0
            * (10f64.powf(e.track.levels_db[i] / 10.0) + 10f64.powf(e.wheel.levels_db[i] / 10.0))
                .log10();
        assert_relative_eq!(e.total.levels_db[i], tot, epsilon = 1e-9);
    }
}

#[test]
fn discrete_track_model_runs() {
    let mut m = seed_model();
    let d = 0.65;
    let c = seed_track();
    let per_support = Support {
        pad: Elastic {
            stiffness: 6e7,
            damping: 1e4,
            loss_factor: 0.0,
        },
        lower: c.support.lower.map(|(ms, f)| {
            (
                ms * d,
                Elastic {
                    stiffness: f.stiffness * d,
                    ..f
                },
            )
        }),
    };
    m.track =
        Box::new(DiscreteTrack::new(c.rail, per_support, d, 60, LoadPosition::MidSpan).unwrap());
    m.frequencies_per_band = 2;
    m.coupling_frequencies_per_band = 64;
    let bands = BandSet::thirds(200.0, 400.0).unwrap();
    let disc = m.band_transfers(&bands, &[], None).unwrap();
    let cont = seed_model().band_transfers(&bands, &[], None).unwrap();
    for (a, b) in disc.iter().zip(&cont) {
        // Below the pinned–pinned frequency the rail power agrees within 2 dB.
        assert!(
            (10.0 * (a.rail_power / b.rail_power).log10()).abs() < 2.0,
            "{} Hz",
            a.nominal_hz
        );
    }
}

/// The analytic track transfer (rail + slab, per axle) lies near the CNOSSOS-EU
/// monoblock/soft-pad transfer in the mid frequencies, where the rail dominates both; the
/// table is printed for the record (`cargo test -p railnoise-rolling --test model -- --nocapture`).
#[test]
fn transfer_functions_beside_cnossos() {
    let m = seed_model();
    let bands = BandSet::thirds(50.0, 10000.0).unwrap();
    let t = m.band_transfers(&bands, &[], None).unwrap();
    let track = cnossos::transfer_table("track", "monoblock-soft").unwrap();
    let df = cnossos::transfer_table("track", "direct-fastening").unwrap();
    let wheel = cnossos::transfer_table("wheel", "920mm").unwrap();
    for (i, b) in t.iter().enumerate() {
        println!("{:6} rail {:6.1} slab {:6.1} track/axle {:6.1} cn-soft {:6.1} cn-df {:6.1} | wheel/axle {:6.1} (rad {:6.1} ax {:6.1}) cn {:6.1} | F {:6.1} ar {:.2e} aw {:.2e} DR {:.2}",
            b.nominal_hz, 10.0*b.rail_power.log10(), 10.0*b.slab_power.log10(),
            10.0*(2.0*(b.rail_power+b.slab_power)).log10(), track[i].1, df[i].1,
            10.0*(2.0*b.wheel_power).log10(), 10.0*(2.0*b.wheel_power_radial).log10(), 10.0*(2.0*b.wheel_power_axial).log10(), wheel[i].1,
            10.0*(b.force*1e-12).log10(), b.rail_receptance, b.wheel_receptance, b.decay_rate);
    }
    for (i, b) in t.iter().enumerate() {
        if (315.0..=1250.0).contains(&b.nominal_hz) {
            let lh = 10.0 * (2.0 * (b.rail_power + b.slab_power)).log10();
            assert!(
                (lh - track[i].1).abs() < 6.0,
                "{} Hz: {lh} vs {}",
                b.nominal_hz,
                track[i].1
            );
        }
    }
}

/// The band averages converge in both frequency samplings: the smooth factors (coarse
/// nodes) and the coupling with the lightly damped wheel modes (fine nodes).
#[test]
fn band_averages_converge_in_frequency_sampling() {
    let bands = BandSet::thirds(250.0, 4000.0).unwrap();
    let total = |coarse: usize, fine: usize| {
        let mut m = seed_model();
        m.frequencies_per_band = coarse;
        m.coupling_frequencies_per_band = fine;
        let t = m.band_transfers(&bands, &[], None).unwrap();
        let w: f64 = t.iter().map(|b| b.wheel_power).sum();
        let r: f64 = t.iter().map(|b| b.rail_power).sum();
        (10.0 * w.log10(), 10.0 * r.log10())
    };
    let (w_ref, r_ref) = total(8, 8192);
    let (w, r) = total(8, model::FINE_FREQUENCIES_PER_BAND);
    assert!(
        (w - w_ref).abs() < 0.1 && (r - r_ref).abs() < 0.1,
        "{w} {w_ref} {r} {r_ref}"
    );
    let (w2, r2) = total(32, model::FINE_FREQUENCIES_PER_BAND);
    assert!(
        (w2 - w).abs() < 0.1 && (r2 - r).abs() < 0.1,
        "{w2} {w} {r2} {r}"
    );
    // Too coarse a coupling grid misses the wheel resonances.
    let (w_bad, _) = total(8, 32);
    println!("wheel power: 32 → {w_bad:.2}, 2048 → {w:.2}, 8192 → {w_ref:.2} dB");
}

#[test]
fn wheel_modal_sets_parse_and_round_trip() {
    use railnoise_rolling::wheel::{modes_csv, parse_modes_csv};
    let fe = WheelModalSet::FeSeed.modes().expect("committed FE table");
    // crates/railnoise-rolling/data/wheel/fe_seed_wheel_modes.csv: 63 FE modes 20–6000 Hz, 32 after merging pairs
    assert_eq!(fe.len(), 32);
    assert!(fe.windows(2).all(|p| p[0].frequency_hz < p[1].frequency_hz));
    assert!(fe.iter().all(|m| (20.0..=6000.0).contains(&m.frequency_hz)));
    // the lowest radial mode strongly coupled to the vertical force: n = 1 near 1.4 kHz
    let first_radial = fe
        .iter()
        .find(|m| m.family == ModeFamily::Radial)
        .expect("radial");
    assert_relative_eq!(first_radial.frequency_hz, 1408.542, epsilon = 1e-3);
    assert_relative_eq!(first_radial.modal_mass, 529.1436, max_relative = 1e-6);
    let ill = WheelModalSet::Illustrative920mm.modes().expect("built in");
    assert_eq!(ill, ModalWheel::default_920mm(1.0).modes);
    // write → read gives the same modes to the written precision
    let back = parse_modes_csv("t.csv", &modes_csv("a comment", &fe)).expect("round trip");
    for (a, b) in fe.iter().zip(&back) {
        assert_eq!((a.family, a.nodal_diameters), (b.family, b.nodal_diameters));
        assert_relative_eq!(a.modal_mass, b.modal_mass, max_relative = 1e-6);
        assert_relative_eq!(a.frequency_hz, b.frequency_hz, epsilon = 1e-3);
    }
}

#[test]
fn wheel_mode_table_errors_name_file_and_line() {
    use railnoise_rolling::wheel::{parse_modes_csv, WHEEL_MODES_HEADER};
    match parse_modes_csv("m.csv", "# c\nfamily,f\n") {
        Err(RollingError::ModeTable { file, line, .. }) => {
            assert_eq!((file.as_str(), line), ("m.csv", 2))
        }
        other => panic!("{other:?}"),
    }
    let text = format!("{WHEEL_MODES_HEADER}\nlateral,2,0,100,1,1,0\n");
    assert!(matches!(
        parse_modes_csv("m.csv", &text),
        Err(RollingError::ModeTable { line: 2, .. })
    ));
    let text = format!("{WHEEL_MODES_HEADER}\nradial,2,0,100,-1,1,0\n");
    assert!(matches!(
        parse_modes_csv("m.csv", &text),
        Err(RollingError::OutOfRange { .. })
    ));
}

/// A receptance that is the same at every frequency (a stand-in for an FE table).
struct Constant(railnoise_core::c64);

impl railnoise_core::Receptance for Constant {
    fn receptance(
        &self,
        _f: f64,
    ) -> std::result::Result<railnoise_core::c64, railnoise_core::CoreError> {
        Ok(self.0)
    }
}

#[test]
fn contact_force_is_one_function_behind_the_receptance_seam() {
    use railnoise_core::c64;
    let m = seed_model();
    let pair = m.contact_pair().unwrap();
    let f = 500.0;
    let (w, r) = pair.receptances(f).unwrap();
    assert_eq!(w, m.wheel.receptance(f).unwrap());
    assert_eq!(r, m.track.receptance(f).unwrap());
    // seed eq. 1: p (a_w + a_r + a_c) = R, per unit roughness
    let p = pair.force(f).unwrap();
    let one = p * (w + r + c64::new(m.contact_receptance, 0.0));
    assert_relative_eq!(one.re, 1.0, epsilon = 1e-12);
    assert_relative_eq!(one.im, 0.0, epsilon = 1e-12);
    // any receptance plugs in for the track (an FE table the same way)
    let stiff = c64::new(0.0, -2e-9);
    let swapped = ContactPair::new(
        Box::new(seed_wheel()),
        Box::new(Constant(stiff)),
        m.contact_receptance,
    )
    .unwrap();
    let q = swapped.force(f).unwrap();
    let expected = contact_force(w, stiff, m.contact_receptance);
    assert_relative_eq!(
        (q - expected).norm() / expected.norm(),
        0.0,
        epsilon = 1e-15
    );
    assert!(
        (q - p).norm() > 1e-3 * p.norm(),
        "the track receptance matters"
    );
    // the contact receptance is checked where the pair is made
    match ContactPair::new(Box::new(Constant(w)), Box::new(Constant(r)), 0.0) {
        Err(RollingError::OutOfRange { field, .. }) => assert_eq!(field, "contact_receptance"),
        other => panic!("expected OutOfRange, got {:?}", other.err()),
    }
}

/// A user's wheel behind the [`WheelResponse`] seam: the seed wheel with its receptance
/// scaled by `scale`, radiating as the seed wheel does.
struct ScaledWheel {
    wheel: ModalWheel,
    scale: f64,
}

impl railnoise_core::Receptance for ScaledWheel {
    fn receptance(
        &self,
        f: f64,
    ) -> std::result::Result<railnoise_core::c64, railnoise_core::CoreError> {
        Ok(self.wheel.receptance(f)? * self.scale)
    }
    fn name(&self) -> String {
        "scaled-wheel".into()
    }
}

impl WheelResponse for ScaledWheel {
    fn radius(&self) -> f64 {
        self.wheel.radius
    }
    fn radiated_power(&self, f: f64, air: &Air) -> Result<WheelPower> {
        self.wheel.radiated_power(f, air)
    }
}

#[test]
fn a_user_wheel_drives_the_model_through_the_wheel_response_seam() {
    use railnoise_core::Receptance;
    let bands = BandSet::thirds(500.0, 2000.0).unwrap();
    let r = [Receiver::new("r", 7.5, 1.2)];
    // Scale 1: the same numbers as the modal wheel itself, bit for bit.
    let mut m = seed_model();
    m.wheel = Box::new(ScaledWheel {
        wheel: seed_wheel(),
        scale: 1.0,
    });
    assert_eq!(m.contact_pair().unwrap().wheel.name(), "scaled-wheel");
    let base = seed_model().band_transfers(&bands, &r, None).unwrap();
    let same = m.band_transfers(&bands, &r, None).unwrap();
    for (a, b) in base.iter().zip(&same) {
        assert_eq!(
            (a.force, a.wheel_power, a.rail_power, a.receivers[0]),
            (b.force, b.wheel_power, b.rail_power, b.receivers[0])
        );
    }
    // Scale 3, one coupling frequency per band (the band's centre in ln f): the force is
    // seed eq. 1 with the user's a_w = 3 a_w,seed, and the wheel velocity ω²|a_w|²|p|².
    m.wheel = Box::new(ScaledWheel {
        wheel: seed_wheel(),
        scale: 3.0,
    });
    m.frequencies_per_band = 1;
    m.coupling_frequencies_per_band = 1;
    let t = m.band_transfers(&bands, &[], None).unwrap();
    let (wheel, track) = (seed_wheel(), seed_track());
    for (b, band) in t.iter().zip(bands.bands()) {
        let (l0, l1) = (band.lower_hz.ln(), band.upper_hz.ln());
        let f = (l0 + 0.5 * (l1 - l0)).exp();
        let aw = wheel.receptance(f).unwrap() * 3.0;
        let p2 = contact_force(aw, track.receptance(f).unwrap(), 1e-9).norm_sqr();
        let w2 = (2.0 * std::f64::consts::PI * f).powi(2);
        assert_relative_eq!(b.force, p2, max_relative = 1e-12);
        assert_relative_eq!(
            b.wheel_velocity,
            w2 * aw.norm_sqr() * p2,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            b.wheel_receptance,
            3.0 * wheel.receptance(b.centre_hz).unwrap().norm(),
            max_relative = 1e-12
        );
    }
    // The softer wheel takes a different force than the seed wheel.
    let seed_force = {
        let mut s = seed_model();
        s.frequencies_per_band = 1;
        s.coupling_frequencies_per_band = 1;
        s.band_transfers(&bands, &[], None).unwrap()
    };
    assert!(t
        .iter()
        .zip(&seed_force)
        .any(|(a, b)| (a.force / b.force - 1.0).abs() > 0.1));
}

/// A track that reports no load position: the model refuses it by name.
struct NoLoads;

impl railnoise_core::Receptance for NoLoads {
    fn receptance(
        &self,
        _f: f64,
    ) -> std::result::Result<railnoise_core::c64, railnoise_core::CoreError> {
        Ok(railnoise_core::c64::new(1e-9, 0.0))
    }
    fn name(&self) -> String {
        "no-loads".into()
    }
}

impl TrackResponse for NoLoads {
    fn rail_response(&self, _f: f64, _x: &[f64], _w: &[f64]) -> Result<Vec<RailResponse>> {
        Ok(Vec::new())
    }
}

#[test]
fn a_user_track_without_load_positions_is_an_error() {
    let mut m = seed_model();
    m.track = Box::new(NoLoads);
    let bands = BandSet::thirds(500.0, 500.0).unwrap();
    match m.band_transfers(&bands, &[], None) {
        Err(RollingError::OutOfRange { field, value, .. }) => {
            assert!(
                field.contains("no-loads") && field.contains("load positions"),
                "{field}"
            );
            assert_eq!(value, 0.0);
        }
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}
