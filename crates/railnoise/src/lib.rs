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
//! ## Current limitations
//!
//! * The pipeline runs only the stages whose crates have landed; see
//!   `docs/architecture.md` for the stage list. `railnoise run` runs the analytic rolling
//!   path only (no FE, no aerodynamic noise yet).
//! * The axle-box FE path interprets the seed's "unsprung mass 2000 kg" as a point mass on
//!   the wheel's axle node, on top of the FE wheel's own mass. The axle-box roughness adds the
//!   German low-disturbance track irregularity by default (5 m … 0.316 m); `railnoise run`
//!   does not add it yet (at 350 km/h it would raise the 100–250 Hz bands).
//! * The surface-velocity bands are solved at the band centre only (no in-band average), and
//!   the force spectrum comes from the analytic receptances, not the FE ones.
//! * `railnoise run` keeps its stages in the artifact store; `railnoise surface-velocity`
//!   (its `surface_velocity.jsonl`, keyed by structure name and DOF count only), helmholtz's
//!   `ResultsFile` (no model key) and `receptance --store` (now keyed by
//!   [`structures::structure_key`], refused on a mismatch) still have their own resume
//!   formats, not yet moved into the store.
//! * The analytic `transfers` stage computes receptances, force, vibration and radiation per
//!   unit roughness in one call of `railnoise-rolling`; the `receptances` stage reports a_w,
//!   a_r at the band centres only (the transfers average them over each band).
//! * `ArtifactStore::contains` (and so `--dry-run`) does not verify a file: a corrupted
//!   artifact shows as cached until a run reads it, finds it out and recomputes it.
//! * The store keeps every artifact it was given; nothing removes old ones yet.

pub mod axle_box;
pub mod band_solver;
pub mod output;
pub mod pipeline;
pub mod plots;
pub mod radiation_2p5d;
pub mod scenario;
pub mod stages;
pub mod store;
pub mod structures;
pub mod surface_velocity;
pub mod wheel_modes;

mod error;

pub use error::ScenarioError;
pub use scenario::Scenario;
