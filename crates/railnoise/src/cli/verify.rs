//! `railnoise verify`: verification cases against exact solutions.
//!
//! Each area adds its cases as variants here; the code lives in
//! `verify_<area>.rs`.

use clap::Subcommand;

use super::CliResult;

#[derive(Subcommand)]
pub enum VerifyCmd {
    /// Newmark-β on a damped, harmonically forced SDOF oscillator against its closed form.
    NewmarkSdof(super::verify_structure::NewmarkSdofArgs),
    /// Lowest bending modes of a solid-element beam against Timoshenko theory.
    Beam(super::verify_structure::BeamArgs),
    /// Periodic (Floquet–Bloch) cell FE of an Euler–Bernoulli beam on springs every span,
    /// against its closed-form Floquet solution.
    PeriodicBeam(super::verify_periodic::PeriodicBeamArgs),
    /// Pulsating sphere: FE + infinite elements against the exact monopole field.
    Sphere(super::verify_acoustic::AcousticArgs),
    /// Rigid sphere oscillating along x: FE + infinite elements against the exact dipole field.
    DipoleSphere(super::verify_acoustic::AcousticArgs),
    /// Pulsating infinite cylinder (axis x): FE + cylindrical infinite elements against H0(ks);
    /// with --re, the flow past a cylinder through the immersed boundary (Strouhal number, Cd).
    Cylinder(CylinderArgs),
    /// Point monopole above a rigid plane: FE + infinite elements against source + image.
    ImageSource(super::verify_acoustic::AcousticArgs),
    /// Point monopole above a rigid plane by the 2.5D path (2-D FE per axial wavenumber) against source + image.
    #[command(name = "point-over-plane")]
    PointOverPlane(super::verify_radiation::PointOverPlaneArgs),
    /// Sphere vibrating in circumferential order N by the axisymmetric path against h_N(kr) P_N^N.
    #[command(name = "axisymmetric-sphere")]
    AxisymmetricSphere(super::verify_radiation::AxisymmetricSphereArgs),
    /// 3-D Taylor–Green vortex: kinetic energy, −dK/dt and 2νΩ history, peak dissipation, throughput.
    Tgv(super::verify_flow::TgvArgs),
    /// Lid-driven cavity to steady state: centre-line profiles (and RMS against Ghia et al. 1982).
    Cavity(super::verify_flow::CavityArgs),
    /// Cylinder wake through the immersed boundary: Strouhal number and drag coefficient.
    #[command(name = "cylinder-wake")]
    CylinderWake(super::verify_flow::CylinderArgs),
    /// Baffled circular piston: on-axis pressure against its closed form, the velocity
    /// transferred from a non-conforming disc by the one-way coupling.
    Piston(super::verify_coupling::PistonArgs),
    /// Fluid-loaded elastic spherical shell (air or water): strong u–p coupling against the
    /// exact solution.
    Shell(super::verify_coupling::ShellArgs),
    /// Gaussian quadrupole through the Lighthill source mapping and FE + infinite elements
    /// against its closed-form far field: amplitude and directivity.
    Quadrupole(super::verify_lighthill::QuadrupoleArgs),
    /// Co-rotating Lamb–Oseen vortex pair through the Lighthill chain (accumulator, Welch DFT,
    /// taper, mapping, 2-D FE) against Müller & Obermeier's rotating quadrupole.
    #[command(name = "vortex-pair")]
    VortexPair(super::verify_lighthill::VortexPairArgs),
}

pub fn run(cmd: VerifyCmd) -> CliResult {
    match cmd {
        VerifyCmd::NewmarkSdof(a) => super::verify_structure::newmark_sdof(a),
        VerifyCmd::Beam(a) => super::verify_structure::beam(a),
        VerifyCmd::PeriodicBeam(a) => super::verify_periodic::periodic_beam(a),
        VerifyCmd::Sphere(a) => {
            super::verify_acoustic::run_case(railnoise_helmholtz::verify::Case::Sphere, a)
        }
        VerifyCmd::DipoleSphere(a) => {
            super::verify_acoustic::run_case(railnoise_helmholtz::verify::Case::DipoleSphere, a)
        }
        VerifyCmd::Cylinder(a) => match a.re {
            Some(re) => super::verify_flow::cylinder(super::verify_flow::CylinderArgs {
                re,
                cells_per_diameter: a.cells_per_diameter,
                t_end: a.t_end,
                json: a.acoustic.json,
            }),
            None => super::verify_acoustic::run_case(
                railnoise_helmholtz::verify::Case::Cylinder,
                a.acoustic,
            ),
        },
        VerifyCmd::ImageSource(a) => {
            super::verify_acoustic::run_case(railnoise_helmholtz::verify::Case::ImageSource, a)
        }
        VerifyCmd::PointOverPlane(a) => super::verify_radiation::point_over_plane_cmd(a),
        VerifyCmd::AxisymmetricSphere(a) => super::verify_radiation::axisymmetric_sphere_cmd(a),
        VerifyCmd::Tgv(a) => super::verify_flow::tgv(a),
        VerifyCmd::Cavity(a) => super::verify_flow::cavity(a),
        VerifyCmd::CylinderWake(a) => super::verify_flow::cylinder(a),
        VerifyCmd::Piston(a) => super::verify_coupling::piston(a),
        VerifyCmd::Shell(a) => super::verify_coupling::shell(a),
        VerifyCmd::Quadrupole(a) => super::verify_lighthill::quadrupole(a),
        VerifyCmd::VortexPair(a) => super::verify_lighthill::vortex_pair(a),
    }
}

/// `verify cylinder` serves two issues' cases: the acoustic pulsating cylinder
/// (the default) and, when `--re` is given, the flow past a cylinder.
#[derive(clap::Args)]
pub struct CylinderArgs {
    /// Reynolds number U D / ν: selects the flow case (cylinder wake through the immersed boundary).
    #[arg(long)]
    re: Option<f64>,
    /// Flow case: cells across the diameter.
    #[arg(long = "cells-per-diameter", default_value_t = 16, requires = "re")]
    cells_per_diameter: usize,
    /// Flow case: simulated time in D/U (the last half is analysed).
    #[arg(long = "t-end", default_value_t = 100.0, requires = "re")]
    t_end: f64,
    #[command(flatten)]
    acoustic: super::verify_acoustic::AcousticArgs,
}
