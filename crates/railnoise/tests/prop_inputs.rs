//! Property tests of the scenario TOML reader and the CLI's argument parsing: arbitrary
//! input gives a clean error or a valid result, never a panic, an abort or a hang. Fixed
//! case counts; each CLI run is killed after 20 s (a hang fails the test).

#[allow(dead_code)]
mod common;

use proptest::prelude::*;
use railnoise::Scenario;
use std::time::{Duration, Instant};

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Values that break parsers and range checks.
fn nasty_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("inf".to_string()),
        Just("nan".to_string()),
        Just("-0.0".to_string()),
        Just("1e300".to_string()),
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("125000".to_string()),
        Just("[]".to_string()),
        Just("[1, 2]".to_string()),
        Just("{}".to_string()),
        Just("\"\"".to_string()),
        Just("\"\\u0000\"".to_string()),
        Just("true".to_string()),
        "-?[0-9]{1,6}(\\.[0-9]{0,4})?(e-?[0-9]{1,3})?",
    ]
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn arbitrary_text_is_a_clean_error(text in "[ -~\n]{0,300}") {
        let _ = Scenario::from_toml_str(&text, "x.toml");
    }

    #[test]
    fn one_mutated_value_of_the_seed_gives_an_error_or_a_valid_scenario(
        line in 0usize..400,
        value in nasty_value(),
    ) {
        let seed = Scenario::seed().to_toml_string();
        let lines: Vec<&str> = seed.lines().collect();
        let i = line % lines.len();
        let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        if let Some((key, _)) = lines[i].split_once(" = ") {
            out[i] = format!("{key} = {value}");
        } else {
            // A table header: replace it by a key of the mutated kind.
            out[i] = format!("oops = {value}");
        }
        let text = out.join("\n");
        match Scenario::from_toml_str(&text, "x.toml") {
            Ok(s) => prop_assert!(s.validate().is_ok()),
            Err(e) => {
                let m = e.to_string();
                prop_assert!(!m.is_empty() && m.lines().count() == 1, "{m}");
                // Numbers in messages are short (the list of allowed keys may be long).
                let longest_number = m
                    .split(|c: char| !(c.is_ascii_digit() || c == '.'))
                    .map(str::len)
                    .max()
                    .unwrap_or(0);
                prop_assert!(longest_number <= 16, "{m}");
            }
        }
    }
}

/// Run the CLI with `args`, killed after 20 s; returns (success, stderr).
fn run(args: &[String]) -> (bool, String) {
    let mut child = common::railnoise()
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            use std::io::Read as _;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.success(), err);
        }
        if t0.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("railnoise {args:?} hung (killed after 20 s)");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("inf".to_string()),
        Just("NaN".to_string()),
        Just("-1".to_string()),
        Just("0".to_string()),
        Just("1e300".to_string()),
        Just("1e-300".to_string()),
        Just("abc".to_string()),
        "-?[0-9]{1,5}(\\.[0-9]{1,3})?",
    ]
}

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn fast_commands_with_arbitrary_options_exit_cleanly(
        cmd in 0usize..6,
        a in number(),
        b in number(),
        log in prop_oneof![Just("warn"), Just("loud"), Just("")],
    ) {
        let fixture = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/track/seed_discrete.toml");
        let args: Vec<String> = match cmd {
            0 => vec!["bands".into(), "--from".into(), a.clone(), "--to".into(), b.clone()],
            1 => vec!["track".into(), fixture.into(), "--freq".into(), a.clone()],
            // --t-end is at most 20 (the DNS span), so with dt 0.5 a valid run is at most 40 steps.
            2 => vec!["verify".into(), "tgv".into(), "--n".into(), "4".into(), "--t-end".into(), a.clone(), "--dt".into(), "0.5".into()],
            5 => vec!["verify".into(), "tgv".into(), "--n".into(), "4".into(), "--t-end".into(), "1".into(), "--dt".into(), b.clone()],
            3 => vec!["receptance".into(), "rail".into(), "--from".into(), a.clone(), "--to".into(), "1e9".into()],
            _ => vec!["--max-memory".into(), a.clone(), "bands".into()],
        };
        let mut args = args;
        args.extend(["--log".to_string(), log.to_string()]);
        let (ok, err) = run(&args);
        if !ok {
            prop_assert!(!err.contains("panicked") && !err.contains("memory allocation"), "{args:?}: {err}");
            prop_assert!(!err.trim().is_empty(), "{args:?}: a failure says why");
        }
    }
}
