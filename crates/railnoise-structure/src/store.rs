//! Keeps each finished frequency of a sweep in the artifact store
//! ([`railnoise_core::store`]), and resumes from it.
//!
//! A [`SweepStore`] is a store folder and a model label.
//! [`SeedStructure::transfer`](crate::SeedStructure::transfer) keys every frequency by [`SweepStore::key`]: stage
//! `structure_sweep`, the label, the structure's content fingerprint (the SHA-256 of its
//! reduced K, K_η, C, M and the loaded DOF: [`crate::SeedStructure::fingerprint`]), the
//! sweep method, the output DOFs and the frequency's bits. Each frequency is written
//! atomically as soon as it is finished, so a killed sweep loses at most the frequencies in
//! flight; a rerun of the same model reads every stored frequency back bit for bit, and a
//! changed model (another mesh, stiffness, damping or method) gives other keys, so results
//! of different models never mix. A corrupted file is reported with a warning, moved aside
//! and recomputed.
//!
//! The JSON-lines files of earlier versions (`--store FILE`) are not read: their
//! frequencies are recomputed once into the folder.

use std::path::Path;

use railnoise_core::c64;
use railnoise_core::store::{ArtifactStore, StageKey};
use serde::Serialize;

use crate::StructureError;

/// The store stage of one frequency of a structural sweep.
pub const SWEEP_STAGE: &str = "structure_sweep";

/// Bump when a stored frequency's numbers change for the same key.
const SWEEP_VERSION: u32 = 2;

/// Everything one stored frequency depends on.
#[derive(Serialize)]
struct FrequencyInputs<'a> {
    model: &'a str,
    /// [`crate::SeedStructure::fingerprint`].
    structure: &'a str,
    /// The sweep method (`Direct`, or Krylov with its size and shift).
    method: &'a str,
    /// Full DOFs of the outputs.
    outputs: &'a [usize],
    /// The frequency's IEEE-754 bits (the same grid regenerates the same bits).
    frequency_bits: u64,
}

/// The per-frequency artifacts of the sweeps of one model, in an artifact store folder.
#[derive(Debug, Clone)]
pub struct SweepStore {
    store: ArtifactStore,
    model: String,
}

impl SweepStore {
    /// Open (or create) the store folder `dir` for the model described by `model` (a label
    /// that goes into every key; the structure's content is keyed as well).
    pub fn open(dir: &Path, model: &str) -> Result<Self, StructureError> {
        Ok(SweepStore {
            store: ArtifactStore::open(dir)?,
            model: model.to_string(),
        })
    }

    /// A sweep store on an open artifact store (a run's `OUT/store`).
    pub fn in_store(store: &ArtifactStore, model: &str) -> SweepStore {
        SweepStore {
            store: store.clone(),
            model: model.to_string(),
        }
    }

    /// The key of one frequency of a sweep of the structure with content `fingerprint`,
    /// solved by `method`, at full DOFs `outputs`.
    pub fn key(
        &self,
        fingerprint: &str,
        method: &str,
        outputs: &[usize],
        frequency_hz: f64,
    ) -> Result<StageKey, StructureError> {
        let inputs = FrequencyInputs {
            model: &self.model,
            structure: fingerprint,
            method,
            outputs,
            frequency_bits: frequency_hz.to_bits(),
        };
        Ok(StageKey::new(SWEEP_STAGE, SWEEP_VERSION, &inputs, &[])?)
    }

    /// The stored result of `key`, or `None` (absent, or corrupted: warned and moved aside).
    pub fn get(&self, key: &StageKey) -> Result<Option<Vec<c64>>, StructureError> {
        Ok(self.store.get(key)?)
    }

    /// Store one finished frequency, atomically.
    pub fn write(&self, key: &StageKey, values: &[c64]) -> Result<(), StructureError> {
        Ok(self.store.put(key, &values)?)
    }

    /// The artifact store.
    pub fn store(&self) -> &ArtifactStore {
        &self.store
    }
}
