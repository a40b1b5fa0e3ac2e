//! Property tests of the strict time-series CSV reader: arbitrary input gives a clean
//! error or finite samples, never a panic; decimal commas and ragged rows are errors.
//! Fixed case counts keep the run bounded (well under a second).

use proptest::prelude::*;
use railnoise_post::{read_samples_csv, PostError};

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_bytes_give_an_error_or_finite_samples(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        match read_samples_csv(&bytes, "x.csv", None) {
            Ok((s, _)) => prop_assert!(!s.is_empty() && s.iter().all(|v| v.is_finite())),
            Err(e) => {
                let text = e.to_string();
                prop_assert!(text.starts_with("x.csv: "));
                // Nothing unprintable is echoed.
                prop_assert!(!text.chars().any(|c| c.is_control()), "{text:?}");
            }
        }
    }

    #[test]
    fn csv_like_text_never_panics(
        rows in proptest::collection::vec("[-0-9.,;eE#a-z \t\"]{0,12}", 0..30),
        column in proptest::option::of("[0-9a-z]{1,3}"),
    ) {
        let text = rows.join("\n");
        let _ = read_samples_csv(text.as_bytes(), "x.csv", column.as_deref());
    }

    #[test]
    fn a_column_of_numbers_reads_back_exactly(values in proptest::collection::vec(-1e6f64..1e6, 1..50)) {
        let text: String = values.iter().map(|v| format!("{v:e}\n")).collect();
        let (s, _) = read_samples_csv(text.as_bytes(), "x.csv", None).unwrap();
        prop_assert_eq!(s, values);
    }

    #[test]
    fn decimal_commas_are_an_error_not_two_samples(a in 1u32..1000, b in 1u32..1000, n in 2usize..10) {
        let text: String = (0..n).map(|_| format!("{a},{b}\n")).collect();
        let header = format!("pressure\n{text}");
        let is_csv_error = matches!(
            read_samples_csv(header.as_bytes(), "x.csv", None),
            Err(PostError::Csv { .. })
        );
        prop_assert!(is_csv_error);
    }
}

#[test]
fn a_row_with_more_fields_than_the_header_names_its_line() {
    let e = read_samples_csv(b"p\n1.0\n2.0\n3,5\n", "x.csv", None).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("line 4") && text.contains("decimal comma"),
        "{text}"
    );
    let e = read_samples_csv(b"p;q\n1,5;2\n", "x.csv", Some("p")).unwrap_err();
    assert!(e.to_string().contains("decimal comma"), "{e}");
    let e = read_samples_csv(b"1\n\x1b[2J\n", "x.csv", None).unwrap_err();
    assert!(!e.to_string().contains('\u{1b}'), "{e}");
}
