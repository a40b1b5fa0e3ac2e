//! Choice of the sparse direct solver by configuration ([`SolverBackend`]).

use serde::{Deserialize, Serialize};

use crate::error::FemError;
use crate::solver::{LinearSolver, MumpsRanks, Par, SparseLu};
use crate::sparse::SparsityPattern;
use railnoise_core::c64;

/// The sparse direct solver of the complex acoustic and coupled solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "backend", deny_unknown_fields)]
#[non_exhaustive]
pub enum SolverBackend {
    /// faer's sparse LU ([`SparseLu`], pure Rust, in RAM): the default.
    #[default]
    FaerLu,
    /// MUMPS's LU (`railnoise_fem::MumpsLu`), needs railnoise-fem's `mumps` feature
    /// (Debian `libmumps-dev`).
    Mumps {
        /// Factors on disk (ICNTL(22) = 1) instead of in RAM.
        #[serde(default)]
        out_of_core: bool,
        /// Which MPI ranks share the system.
        #[serde(default)]
        ranks: MumpsRanks,
    },
}

impl SolverBackend {
    /// The option name used in error messages.
    pub const OPTION: &'static str = "solver";

    /// Short name: `faer` or `mumps`.
    pub fn name(&self) -> &'static str {
        match self {
            SolverBackend::FaerLu => "faer",
            SolverBackend::Mumps { .. } => "mumps",
        }
    }

    /// True when this build can provide the backend.
    pub fn available(&self) -> bool {
        match self {
            SolverBackend::FaerLu => true,
            SolverBackend::Mumps { .. } => cfg!(feature = "mumps"),
        }
    }

    /// Fail with [`FemError::FeatureDisabled`] when the backend is not compiled in.
    pub fn check_available(&self) -> Result<(), FemError> {
        if self.available() {
            return Ok(());
        }
        Err(FemError::FeatureDisabled {
            option: Self::OPTION.into(),
            value: self.name().into(),
            feature: "mumps".into(),
            how: "install Debian's libmumps-dev (and libopenmpi-dev) and build with \
                  `cargo build --features mumps`, or choose solver = \"faer\""
                .into(),
        })
    }

    /// faer's complex LU as the model solves use it: parallelism `par`, no
    /// conditioning probe (the models check their solutions themselves).
    pub fn faer_lu(par: Par) -> SparseLu<c64> {
        SparseLu::<c64>::new()
            .with_parallelism(par)
            .with_probe(None)
    }

    /// [`SolverBackend::faer_lu`] with the symbolic analysis of `pattern` done (reuse it
    /// across frequencies).
    pub fn analysed_faer_lu(
        par: Par,
        pattern: &SparsityPattern,
    ) -> Result<SparseLu<c64>, FemError> {
        let mut s = Self::faer_lu(par);
        s.analyse(pattern)?;
        Ok(s)
    }

    /// A solver of this backend with the symbolic analysis of `pattern` done; pass it to
    /// the solves like the faer one.
    pub fn analysed(
        &self,
        par: Par,
        pattern: &SparsityPattern,
    ) -> Result<Box<dyn LinearSolver<c64>>, FemError> {
        let mut s = self.complex_solver(par)?;
        s.analyse(pattern)?;
        Ok(s)
    }

    /// A complex solver of this backend, not yet analysed: faer's LU with `par`
    /// and no conditioning probe (as the model solves use it), or MUMPS.
    pub fn complex_solver(&self, par: Par) -> Result<Box<dyn LinearSolver<c64>>, FemError> {
        self.check_available()?;
        match *self {
            SolverBackend::FaerLu => Ok(Box::new(Self::faer_lu(par))),
            #[cfg(feature = "mumps")]
            SolverBackend::Mumps { out_of_core, ranks } => Ok(Box::new(
                crate::mumps::MumpsLu::<c64>::with_options(crate::mumps::MumpsOptions {
                    out_of_core,
                    ranks,
                    ..Default::default()
                }),
            )),
            #[cfg(not(feature = "mumps"))]
            SolverBackend::Mumps { .. } => Err(FemError::Backend(
                "unreachable: availability checked above".into(),
            )),
        }
    }
}
