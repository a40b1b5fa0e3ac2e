//! Build script: only with the `mumps` feature, compile the C shim over MUMPS
//! (`src/mumps/shim.c`) against the system's MUMPS and MPI headers and link
//! `zmumps`, `dmumps`, `mumps_common` and `mpi`. Without the feature it does nothing,
//! so the default build needs only Rust.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "mumps")]
    mumps::build();
}

#[cfg(feature = "mumps")]
mod mumps {
    use std::path::PathBuf;
    use std::process::Command;

    /// Directories from `mpicc --showme:<what>` (Open MPI), or none.
    fn mpicc(what: &str) -> Vec<PathBuf> {
        let out = Command::new("mpicc")
            .arg(format!("--showme:{what}"))
            .output();
        match out {
            Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout)
                .split_whitespace()
                .map(PathBuf::from)
                .collect(),
            _ => Vec::new(),
        }
    }

    fn dirs(var: &str) -> Vec<PathBuf> {
        println!("cargo:rerun-if-env-changed={var}");
        std::env::var_os(var)
            .map(|v| std::env::split_paths(&v).collect())
            .unwrap_or_default()
    }

    pub fn build() {
        println!("cargo:rerun-if-changed=src/mumps/shim.c");
        // Debian: MUMPS headers in /usr/include (libmumps-dev), Open MPI's under
        // /usr/lib/x86_64-linux-gnu/openmpi (libopenmpi-dev, found through mpicc).
        let mut include = dirs("MUMPS_INCLUDE_DIR");
        include.extend(dirs("MPI_INCLUDE_DIR"));
        if include.is_empty() || std::env::var_os("MPI_INCLUDE_DIR").is_none() {
            include.extend(mpicc("incdirs"));
        }
        let mut lib = dirs("MUMPS_LIB_DIR");
        lib.extend(dirs("MPI_LIB_DIR"));
        lib.extend(mpicc("libdirs"));
        let mut cc = cc::Build::new();
        cc.file("src/mumps/shim.c").warnings(true);
        for d in &include {
            cc.include(d);
        }
        cc.compile("railnoise_mumps_shim");
        for d in &lib {
            println!("cargo:rustc-link-search=native={}", d.display());
        }
        for l in ["zmumps", "dmumps", "mumps_common", "mpi"] {
            println!("cargo:rustc-link-lib=dylib={l}");
        }
    }
}
