//! One-way against strong coupling on the seed structure (issue #12): `run --model fe
//! --coupling strong` on the coarsest FE-chain options (two low bands, the coarse air fixture,
//! infinite elements of order 2, coarse FE wheel and rail), and the coupling option's errors.

#[allow(dead_code)]
mod common;

use common::{fe_plan_keys as keys, railnoise, small_fe_scenario, TempDir, FE_ARGS};
use railnoise::Scenario;

/// Measured (dev profile): max |ΔL| 0.028 dB at 100 Hz (3 iterations), 0.032 dB at 125 Hz (4
/// iterations), the largest at L1's wheel component; about 40 s with the dry runs.
#[test]
fn strong_coupling_on_the_seed_is_within_a_tenth_of_a_decibel_of_one_way() {
    let dir = TempDir::new("seed");
    let scenario = small_fe_scenario(dir.path(), 125.0);
    let out = dir.path().join("out");
    // the band key names the coupling: a stored one-way band never answers for a strong run
    let one_way = keys(&scenario, &out, &[]);
    let strong = keys(&scenario, &out, &["--coupling", "strong"]);
    assert_eq!(one_way.len(), 2);
    assert_eq!(strong.len(), 2);
    for k in &strong {
        assert!(!one_way.contains(k), "{k} in {one_way:?}");
    }
    assert_eq!(one_way, keys(&scenario, &out, &["--coupling", "one-way"]));
    let o = railnoise()
        .args(FE_ARGS)
        .args(["--no-vtu", "--coupling", "strong"])
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let bands = j["coupling"]["bands"].as_array().unwrap();
    assert_eq!(bands.len(), 2, "{j}");
    for (b, hz) in bands.iter().zip([100.0, 125.0]) {
        eprintln!("{b}");
        assert_eq!(b["band_hz"].as_f64().unwrap(), hz);
        let d = b["max_delta_db"].as_f64().unwrap();
        assert!(d.is_finite() && d < 0.1, "{b}");
        assert!(b["iterations"].as_u64().unwrap() >= 2, "{b}");
        // the total's change is bounded by the components' and the band is resolved
        let t = b["max_delta_total_db"].as_f64().unwrap();
        assert!(t.is_finite() && t <= d + 1e-12, "{b}");
        assert_eq!(b["resolved"].as_bool(), Some(true), "{b}");
    }
    // every level of both couplings per band, receiver and component
    let csv = std::fs::read_to_string(out.join("coupling.csv")).unwrap();
    let n_receivers = Scenario::seed().named_receivers().len();
    assert_eq!(csv.lines().count(), 1 + 2 * n_receivers * 4);
    for line in csv.lines().skip(1) {
        let cols: Vec<&str> = line.split(',').collect();
        let (lo, ls): (f64, f64) = (cols[4].parse().unwrap(), cols[5].parse().unwrap());
        assert!(lo.is_finite() && (ls - lo).abs() < 0.1, "{line}");
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## One-way against strong coupling"), "{md}");
}

#[test]
fn a_bad_coupling_value_names_the_allowed_set() {
    let dir = TempDir::new("bad");
    let s = Scenario::seed().to_toml_string();
    let bad = s.replace(
        "[acoustic_domain]\n",
        "[acoustic_domain]\ncoupling = \"two-way\"\n",
    );
    assert_ne!(bad, s);
    let e = Scenario::from_toml_str(&bad, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("two-way") && e.contains("one-way") && e.contains("strong"),
        "{e}"
    );
    assert!(e.contains("coupling"), "{e}");
    // the scenario's key round-trips, and one-way is left out of the TOML
    let strong = s.replace(
        "[acoustic_domain]\n",
        "[acoustic_domain]\ncoupling = \"strong\"\n",
    );
    let parsed = Scenario::from_toml_str(&strong, "strong.toml").unwrap();
    assert_eq!(
        parsed.acoustic_domain.coupling,
        railnoise::scenario::CouplingChoice::Strong
    );
    assert!(!s.contains("coupling ="));
    // the CLI flag lists the allowed values
    let o = railnoise()
        .args(FE_ARGS)
        .args(["--coupling", "two-way", "--dry-run"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("one-way") && e.contains("strong"), "{e}");
    // strong coupling needs the finite track: an error naming the option and what is allowed
    let p = dir.path().join("periodic.toml");
    let mut sc = parsed.clone();
    sc.track.model = railnoise::scenario::FeTrackModel::Periodic;
    std::fs::write(&p, sc.to_toml_string()).unwrap();
    let o = railnoise()
        .args(FE_ARGS)
        .arg(&p)
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("acoustic_domain.coupling") && e.contains("fe-8-span"),
        "{e}"
    );
}
