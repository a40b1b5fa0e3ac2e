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
//! `railnoise run` ([`pipeline::run_rolling`]) runs, for now, the analytic rolling-noise path
//! of `railnoise-rolling` on the scenario (its `[rolling]` section holds what the other
//! sections do not): roughness → contact filter → frequency bands → receptances → force →
//! vibration → sound power → SPL at the receivers → ISO 3095 pass-by, with the CNOSSOS-EU
//! emission mode beside it. Each stage's CSV is written when the stage finishes; then
//! `results.json`, `summary.json`, SVG plots ([`plots`], plotters) and `report.md`.
//! A-weighting is `railnoise-post`'s.
//!
//! ## Validation: the axle box
//!
//! [`axle_box`] computes the seed's validation case (§2.3: 225 km/h, axle-box acceleration,
//! 152.7 dB measured, 149.8 dB simulated, 40 Hz peak): roughness → force → axle acceleration
//! `A = −ω² H_axle p`, with the analytic receptances or with the FE wheel and FE slab track
//! built by [`structures`] (the one scenario → `SeedStructure` mapping). `railnoise axle-box`
//! runs it; `cargo xtask validate --only structure` reports it beside the seed's figures.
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
//!   the wheel's axle node, on top of the FE wheel's own mass, and holds the 2 m end level of
//!   the CNOSSOS roughness for longer wavelengths (bands below 31.5 Hz at 225 km/h).
//! * The surface-velocity bands are solved at the band centre only (no in-band average), and
//!   the force spectrum comes from the analytic receptances, not the FE ones.
//! * A rerun of `railnoise run` recomputes everything: the analytic path takes well under a second, so no
//!   resume from written stages is implemented.

pub mod axle_box;
pub mod band_solver;
pub mod fe_chain;
pub mod pipeline;
pub mod plots;
pub mod scenario;
pub mod structures;
pub mod surface_velocity;

mod error;

pub use error::ScenarioError;
pub use scenario::Scenario;
