//! End-to-end tests of the `railnoise` binary.

use std::path::PathBuf;
use std::process::{Command, Output};

fn railnoise(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_railnoise"))
        .args(args)
        .output()
        .expect("the railnoise binary runs")
}

/// A file in the system temp folder, unique to this test process.
fn temp_file(name: &str, contents: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("railnoise-cli-{}-{name}", std::process::id()));
    std::fs::write(&path, contents).expect("temp dir is writable");
    path
}

/// A CSV of a sine p(t) = amplitude·sin(2πft + 0.7) with a header and a time column.
fn sine_csv(name: &str, amplitude: f64, f: f64, fs: f64, n: usize) -> PathBuf {
    let mut s = String::from("time_s,p_pa\n");
    for i in 0..n {
        let t = i as f64 / fs;
        let p = amplitude * (2.0 * std::f64::consts::PI * f * t + 0.7).sin();
        s.push_str(&format!("{t},{p:.17e}\n"));
    }
    temp_file(name, &s)
}

/// Assert a failed run: non-zero exit, one line on stderr naming `needle`, no panic.
fn assert_one_line_error(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "expected failure, stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    assert!(stderr.starts_with("railnoise: error: "), "{stderr}");
    assert!(stderr.contains(needle), "`{needle}` not in: {stderr}");
}

#[test]
fn spectrum_of_a_sine_gives_its_band_and_overall_level() {
    let (amplitude, f, fs) = (0.5, 250.0, 16_000.0);
    let path = sine_csv("sine.csv", amplitude, f, fs, 32_000);
    let p = path.to_str().unwrap();
    // SPL of a tone: 20 lg((A/√2)/20 µPa).
    let unweighted = 20.0 * (amplitude / 2f64.sqrt() / 20e-6).log10();
    for (weighting, offset) in [("Z", 0.0), ("A", railnoise_post::Weighting::A.gain_db(f))] {
        let out = railnoise(&[
            "spectrum",
            p,
            "--sample-rate",
            "16000",
            "--column",
            "p_pa",
            "--weighting",
            weighting,
            "--block",
            "4096",
            "--overlap",
            "0.5",
            "--from",
            "50",
            "--to",
            "5000",
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON output");
        assert_eq!(v["weighting"], weighting);
        let bands = v["bands"].as_array().unwrap();
        assert_eq!(bands.len(), 21); // 50 Hz … 5 kHz
        let band = bands
            .iter()
            .find(|b| b["label"] == "250")
            .expect("the 250 Hz band");
        assert!((band["centre_hz"].as_f64().unwrap() - 251.188_643_150_958).abs() < 1e-9);
        let expected = unweighted + offset;
        let level = band["level_db"].as_f64().unwrap();
        assert!(
            (level - expected).abs() < 0.05,
            "{weighting}: band {level} vs {expected}"
        );
        let overall = v["overall_db"].as_f64().unwrap();
        assert!(
            (overall - expected).abs() < 0.05,
            "{weighting}: overall {overall} vs {expected}"
        );
    }
    // The A-weighting at 250 Hz is about −8.7 dB: the two runs really differ.
    assert!(railnoise_post::Weighting::A.gain_db(f) < -8.0);

    // Text output, octave bands, default range (up to the Nyquist frequency).
    let out = railnoise(&[
        "spectrum",
        p,
        "--sample-rate",
        "16000",
        "--column",
        "2",
        "--bands",
        "octave",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let overall: f64 = text
        .lines()
        .find(|l| l.trim_start().starts_with("overall"))
        .and_then(|l| l.split_whitespace().last())
        .and_then(|v| v.parse().ok())
        .expect("an overall line");
    assert!(
        (overall - unweighted).abs() < 0.05,
        "overall {overall} vs {unweighted}"
    );
    assert!(text.contains("  4000 "), "{text}");
    assert!(
        !text.contains("  8000 "),
        "8 kHz octave reaches above Nyquist: {text}"
    );
    let _ = std::fs::remove_file(path);
}

#[test]
fn spectrum_reads_a_single_headerless_column() {
    let fs = 8000.0;
    let s: String = (0..8192)
        .map(|i| {
            format!(
                "{}\n",
                (2.0 * std::f64::consts::PI * 1000.0 * i as f64 / fs).sin()
            )
        })
        .collect();
    let path = temp_file("single.csv", &s);
    let out = railnoise(&[
        "spectrum",
        path.to_str().unwrap(),
        "--sample-rate",
        "8000",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let expected = 20.0 * (1.0 / 2f64.sqrt() / 20e-6).log10();
    assert!((v["overall_db"].as_f64().unwrap() - expected).abs() < 0.05);
    assert_eq!(v["weighting"], "Z");
    let _ = std::fs::remove_file(path);
}

#[test]
fn spectrum_bad_input_is_a_one_line_error() {
    let missing = std::env::temp_dir().join("railnoise-cli-no-such-file.csv");
    let out = railnoise(&[
        "spectrum",
        missing.to_str().unwrap(),
        "--sample-rate",
        "48000",
    ]);
    assert_one_line_error(&out, "railnoise-cli-no-such-file.csv");

    let bad = temp_file("bad-cell.csv", "t,p\n0,0.1\n1,0.2\n2,abc\n3,0.4\n");
    let out = railnoise(&[
        "spectrum",
        bad.to_str().unwrap(),
        "--sample-rate",
        "48000",
        "--column",
        "p",
    ]);
    assert_one_line_error(&out, "line 4, column 2 (\"p\"): \"abc\" is not a number");
    let _ = std::fs::remove_file(bad);

    let nan = temp_file("nan.csv", "0.1\n0.2\nNaN\n");
    let out = railnoise(&["spectrum", nan.to_str().unwrap(), "--sample-rate", "48000"]);
    assert_one_line_error(&out, "line 3, column 1");
    let _ = std::fs::remove_file(nan);

    let short = sine_csv("short.csv", 1.0, 1000.0, 48_000.0, 1000);
    let sp = short.to_str().unwrap();
    let out = railnoise(&[
        "spectrum",
        sp,
        "--sample-rate",
        "48000",
        "--column",
        "p_pa",
        "--block",
        "8192",
    ]);
    assert_one_line_error(&out, "1000 samples are too few for a block of 8192");

    for rate in ["0", "-5", "nan"] {
        let out = railnoise(&["spectrum", sp, "--sample-rate", rate, "--column", "p_pa"]);
        assert_one_line_error(&out, "sample rate");
    }

    let out = railnoise(&["spectrum", sp, "--sample-rate", "48000"]);
    assert_one_line_error(&out, "choose one with --column");
    let out = railnoise(&[
        "spectrum",
        sp,
        "--sample-rate",
        "48000",
        "--column",
        "pressure",
    ]);
    assert_one_line_error(&out, "no column named \"pressure\"");
    let out = railnoise(&[
        "spectrum",
        sp,
        "--sample-rate",
        "48000",
        "--column",
        "p_pa",
        "--overlap",
        "1",
    ]);
    assert_one_line_error(&out, "overlap = 1");
    let out = railnoise(&[
        "spectrum",
        sp,
        "--sample-rate",
        "8000",
        "--column",
        "p_pa",
        "--to",
        "5000",
    ]);
    assert_one_line_error(&out, "Nyquist");
    let _ = std::fs::remove_file(short);
}

/// `railnoise scenario show | head -1` and `railnoise bands | head -1`: a reader that has
/// closed the pipe is not an error (no broken-pipe panic, exit code 0). The read end is closed
/// before the child starts, so every write meets EPIPE.
#[test]
fn closed_stdout_pipe_is_not_an_error() {
    for args in [
        &["scenario", "show"][..],
        &["bands", "--from", "10", "--to", "20000"][..],
        &["axle-box"][..],
    ] {
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_railnoise"))
            .args(args)
            .stdout(writer)
            .output()
            .expect("the railnoise binary runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
