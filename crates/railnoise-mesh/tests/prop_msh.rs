//! Property tests of the Gmsh `.msh` reader: arbitrary and mutated input gives a clean
//! error or a mesh, never a panic or a hang. Fixed case counts (bounded time).

use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 200,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A valid small mesh file to mutate.
fn valid() -> String {
    use railnoise_mesh::generate::{box_mesh, Axis};
    let a = Axis::uniform(0.0, 1.0, 2).expect("axis");
    let m = box_mesh(&a, &a, &a, railnoise_mesh::CellType::Hex8, "air").expect("box");
    railnoise_mesh::gmsh::msh_string(&m).expect("msh")
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_bytes_do_not_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let _ = railnoise_mesh::gmsh::parse_msh(&bytes, "x.msh");
    }

    #[test]
    fn a_mutated_valid_file_gives_an_error_or_a_mesh(
        cut in 0usize..4000,
        pos in 0usize..4000,
        junk in "[-0-9 .e$a-zA-Z\n]{0,20}",
    ) {
        let text = valid();
        let mut t = text.clone();
        let p = pos % (t.len() + 1);
        let p = (0..=p).rev().find(|&i| t.is_char_boundary(i)).unwrap_or(0);
        t.insert_str(p, &junk);
        let c = (cut % (t.len() + 1)).max(p);
        let c = (0..=c).rev().find(|&i| t.is_char_boundary(i)).unwrap_or(0);
        t.truncate(c.max(1));
        if let Err(e) = railnoise_mesh::gmsh::parse_msh(t.as_bytes(), "x.msh") {
            prop_assert!(e.to_string().contains("x.msh"), "{e}");
        }
    }
}
