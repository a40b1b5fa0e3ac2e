//! # railnoise: wheel–rail rolling and aerodynamic noise
//!
//! This crate joins the stages: it reads a [`Scenario`] (TOML), runs the
//! pipeline stage by stage and writes results. The `railnoise` binary is its
//! command-line front end.
//!
//! The model is the one of the seed paper: roughness excites the wheel, rail
//! and slab through the wheel–rail force `p = R/(a_w + a_r + a_c)`; their
//! surfaces radiate into an acoustic FE domain closed by infinite elements; the
//! LES of the near-field flow provides Lighthill sources in the same domain;
//! rolling and aerodynamic contributions add by energy at the receivers.
//!
//! Conventions (e^{+iωt}, SI units, axes, dB references) are those of
//! `railnoise-core`.
//!
//! ## The main job
//!
//! `railnoise run` runs, for now, the analytic rolling-noise path of `railnoise-rolling` on
//! the scenario (its `[rolling]` section holds what the other sections do not): roughness →
//! contact filter → frequency bands → receptances → force → vibration → sound power → SPL at
//! the receivers → ISO 3095 pass-by, with the CNOSSOS-EU emission mode beside it.
//! A-weighting is `railnoise-post`'s.
//!
//! The path is cut into typed stages ([`stages`]): each has an input (the scenario fields it
//! reads), a key ([`store::StageKey`]: SHA-256 of those inputs, the stage's version and the
//! upstream keys) and a serialisable output kept in the content-addressed [`store`]
//! (`OUT/store`: atomic writes, checksummed files, a lock on the folder). A rerun reads what
//! is up to date and recomputes what a changed field invalidates; `run --dry-run` lists
//! which. Formatting is separate: [`pipeline::write_tables`] and [`pipeline::write_reports`]
//! turn [`pipeline::RollingResults`] into the CSV tables, `results.json`, `summary.json`, SVG
//! plots ([`plots`], plotters: spectra with octave ticks, component split, polar
//! directivity) and `report.md`.
//!
//! The scenario's choices are types ([`scenario::TrackModelChoice`],
//! [`scenario::ContactFilterChoice`], ...): an unknown value is a parse error naming the key
//! and the allowed set.
//!
//! ## Validation: the axle box
//!
//! [`axle_box`] computes the seed's validation case (§2.3: 225 km/h, axle-box acceleration,
//! 152.7 dB measured, 149.8 dB simulated, 40 Hz peak): roughness → force → axle acceleration
//! `A = −ω² H_axle p`, with the analytic receptances or with the FE wheel and FE slab track
//! built by [`structures`] (the one scenario → `SeedStructure` mapping). `railnoise axle-box`
//! runs it; `cargo xtask validate --only structure` reports it beside the seed's figures, and
//! `cargo xtask validate --only seed` writes the field-validation table (axle box, near field,
//! component shares).
//!
//! ## The analytic wheel from the FE wheel
//!
//! [`wheel_modes`] turns the FE wheel's modes into the analytic path's modal wheel (modal
//! masses at the contact, radiating modal masses from the surface); `railnoise wheel-modes`
//! writes the table that `railnoise_rolling::WheelModalSet::FeSeed` reads.
//!
//! ## Surface vibration
//!
//! [`surface_velocity`] gives, per band, the FE wheel's or track's surface-averaged normal
//! velocity on each radiating face set and a VTU field for ParaView, for the analytic
//! contact-force spectrum of the scenario or any other (`railnoise surface-velocity`); each
//! band is kept on disk as it finishes and a rerun resumes.
//!
//! ## The FE rolling-noise chain
//!
//! `railnoise run --model fe` (or `model = "fe"` in the scenario) runs [`fe_chain`]: the
//! scenario's roughness → FE receptances a_w, a_r (Krylov) → rms contact force
//! F = R/|a_w + a_r + a_c| at each band's centre frequency → wheel (+F) and track (−F) nodal
//! displacement → closest-point transfer of the surface velocity vector onto the air's
//! `rail_surface_air`, `wheel_surface_air`, `track_surface_air` → per band one factorisation
//! of the P2 + infinite-element system and three right-hand sides (rail, wheel, slab;
//! [`fe_chain::domain::AirDomain`] implements [`band_solver::BandSolver`]) → complex receiver
//! pressures per component and their complex sum. The air is body-fitted to wheel, rail and
//! slab: the committed Gmsh fixture `crates/railnoise/data/mesh/fe_chain_air.msh` (script beside it; Gmsh
//! is not needed to run), refined in Rust per band (tets split in eight, wheel and arc
//! midpoints projected onto the true surfaces, curved P2 with a fold check). Per band the
//! level reaching the scenario's elements per wavelength within `--max-dofs` is used; the
//! achieved elements per wavelength, the expected error from the measured sphere table
//! ([`fe_chain::accuracy`]) and a resolved flag are written per band; unresolved bands are
//! flagged in `report.md` and `--json`. Each finished band is stored at once in the artifact
//! store (`OUT/store`, stage `acoustic_band`, keyed by everything the band reads) and a rerun
//! resumes; `run --model fe --dry-run` lists the bands and which are cached.
//!
//! ## Band shards and Slurm
//!
//! [`shard`]: `railnoise run --shard I/N` (0-based) computes only shard I's bands into the
//! store and writes no tables; a later plain `run` on the same store assembles and computes
//! what is missing. The FE bands are dealt out by expected cost (greedy longest-processing-time
//! on `N_dofs²` of each band's level), the analytic stages all go to shard 0. The shards open
//! the store with a shared lock ([`store::ArtifactStore::open_shared`]), the merge exclusively.
//! `--shard auto` reads the Slurm array task; `railnoise slurm` writes the array job, the
//! dependent merge job and a driver that submits both. With the off-by-default `mpi` feature
//! (rsmpi), `mpirun -np N railnoise run` makes rank r shard r/N, and rank 0 assembles once
//! every rank has finished.
//!
//! ## Current limitations
//!
//! * FE chain: the built-in air is a quarter cylinder of radius 2.0 m (the seed: 4.25 m) and
//!   two fastener spans long with rigid ends (the source is imaged every 1.3 m along the
//!   track; the 8-span rail's vibration beyond ±0.65 m does not radiate). On this machine's
//!   budget only the bands up to about 250 Hz (level 0) and 500 Hz (level 1, ~80 k DOFs) reach
//!   3 P2 elements per wavelength; the bands above are computed on the finest affordable
//!   mesh and flagged unresolved, so the 5 kHz accuracy of the seed's 5-million-element mesh is
//!   out of reach. The band level is the centre frequency's. The transfer
//!   ([`fe_chain::transfer::SurfaceMap`], `railnoise-coupling`'s `OneWayTransfer`) is
//!   closest-point interpolation plus a per-face-set volume-velocity correction, not a
//!   mortar projection: local v_n carries the two surfaces' geometric difference (the
//!   fixture's wheel sits 1 mm low); `contact.model = "hertz"` is not used by the FE
//!   chain (it takes `contact.receptance`). Beyond the arc the report puts the infinite
//!   elements beside the Kirchhoff–Helmholtz integral (eq. 7, [`fe_chain::kirchhoff`]) at 5
//!   receivers, on air levels 0 and 1 only (its cost, ~30 µs per arc sample, mode and
//!   receiver): the cylindrical infinite elements expand each axial mode of the rigid-ended
//!   air in the free k and reflect the modes m ≥ 1 (measured on an exact duct mode), so the
//!   two part in the bands where those modes propagate (0.7 dB at 200–250 Hz, level 0). The end-to-end resume test is gated by `RAILNOISE_SLOW_TESTS` (about
//!   110 s of CPU in the dev profile).
//! * The pipeline runs only the stages whose crates have landed; see
//!   `docs/architecture.md` for the stage list. `railnoise run` runs the analytic rolling
//!   path by default and the FE rolling chain with `--model fe`; no aerodynamic noise yet
//!   (`railnoise-lighthill` and its verification exist, the aero stage in `run` does not).
//! * The axle-box FE path interprets the seed's "unsprung mass 2000 kg" as a point mass on
//!   the wheel's axle node, on top of the FE wheel's own mass. The axle-box roughness adds the
//!   German low-disturbance track irregularity by default (5 m … 0.316 m); `railnoise run`
//!   does not add it yet (at 350 km/h it would raise the 100–250 Hz bands).
//! * The surface-velocity bands are solved at the band centre only (no in-band average), and
//!   the force spectrum comes from the analytic receptances, not the FE ones.
//! * One artifact store (`railnoise_core::store`, re-exported as [`store`]) holds every
//!   resume artifact: the analytic stages, the FE bands (`acoustic_band`), the aero bands and
//!   accumulator states (`aero_band`, `aero_accumulator`), the surface-velocity bands
//!   (`surface_velocity`), the structure sweeps (`structure_sweep`, `receptance --store DIR`
//!   and the axle box) and helmholtz's sweeps (`helmholtz_frequency`). The resume files of
//!   earlier versions (`OUT/aero/bands/*.json`, `surface_velocity.jsonl`, the JSON-lines
//!   sweep files) are not read: their results are recomputed once. The aero LES checkpoint is
//!   still the flow crate's own file (`OUT/aero/les_checkpoint.bin`, keyed by its inputs).
//! * The analytic `transfers` stage computes receptances, force, vibration and radiation per
//!   unit roughness in one call of `railnoise-rolling`; the `receptances` stage reports a_w,
//!   a_r at the band centres only (the transfers average them over each band).
//! * `ArtifactStore::contains` (and so `--dry-run`) does not verify a file: a corrupted
//!   artifact shows as cached until a run reads it, finds it out and recomputes it.
//! * The store keeps every artifact it was given; nothing removes old ones yet (only the
//!   aero accumulator states are pruned to the last two).
//! * Shards: each shard that computes an FE band builds the FE wheel and track itself (minutes;
//!   they are not stored), and each level it needs; the cost model counts only the acoustic
//!   factorisation. The store's lock is `flock`: on a cluster file system that does not
//!   support it (Lustre mounted without `flock`) opening the store fails with
//!   `StoreError::Locked`. Old `OUT/bands/<band>.json` files of earlier versions are not read.
//!   MPI ranks share nothing but the store (no band is split over ranks; a band too large for
//!   one node needs a distributed solver, issue #15 part 3), and the MPI test runs the
//!   analytic path (its stages are all rank 0's).

pub mod aero;
pub mod axle_box;
pub mod band_solver;
pub mod fe_chain;
pub mod interrupt;
pub mod output;
pub mod pipeline;
pub mod plots;
pub mod radiation_2p5d;
pub mod radiation_axisym;
pub mod report_html;
pub mod scenario;
pub mod shard;
pub mod stages;
pub mod store;
pub mod structures;
pub mod surface_velocity;
pub mod wheel_modes;

mod error;

pub use error::ScenarioError;
pub use scenario::Scenario;

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
