//! Test helpers (re-exported from the crate's verification module).
#![allow(dead_code)]

pub use railnoise_fem::verification::Family;

pub fn unit_cube(n: usize, family: Family, components: usize) -> railnoise_fem::FeSpace {
    railnoise_fem::verification::unit_cube(n, family, components).unwrap()
}
