//! Helpers shared by the CLI test binaries (`mod common;`).

use std::process::Command;

/// The `railnoise` binary under test.
pub fn railnoise() -> Command {
    Command::new(env!("CARGO_BIN_EXE_railnoise"))
}

/// Run `railnoise args…`, assert success, parse stdout as JSON.
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = railnoise().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}
