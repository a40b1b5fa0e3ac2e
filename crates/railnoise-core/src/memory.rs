//! Memory estimates checked before a large allocation.
//!
//! A solver entry point computes what it will allocate (DOFs, factor fill, grid cells ×
//! fields × 8 bytes) and calls [`check_memory`] first, so an oversized request is refused
//! with a message naming the option to change instead of aborting in the allocator. The
//! limit is, in this order: [`set_memory_limit`] (the CLI's `--max-memory`), the
//! `RAILNOISE_MAX_MEMORY` environment variable (bytes, or with a suffix k/M/G/T, powers of
//! 1024), `MemAvailable` from `/proc/meminfo`; with none of them there is no check.

use crate::error::CoreError;
use crate::fmt::Short;
use std::sync::OnceLock;

static LIMIT: OnceLock<u64> = OnceLock::new();

/// Set the process-wide memory limit in bytes (once; later calls are ignored).
pub fn set_memory_limit(bytes: u64) {
    let _ = LIMIT.set(bytes);
}

/// Parse a size: a number of bytes with an optional suffix k, M, G or T (powers of 1024,
/// an optional trailing `B`/`iB`), e.g. `8G`, `512MiB`, `1.5e9`.
pub fn parse_size(text: &str) -> Result<u64, CoreError> {
    let t = text.trim();
    let lower = t.to_ascii_lowercase();
    let body = lower
        .strip_suffix("ib")
        .or_else(|| lower.strip_suffix('b'))
        .unwrap_or(&lower);
    let (num, scale) = match body.chars().last() {
        Some('k') => (&body[..body.len() - 1], 1u64 << 10),
        Some('m') => (&body[..body.len() - 1], 1 << 20),
        Some('g') => (&body[..body.len() - 1], 1 << 30),
        Some('t') => (&body[..body.len() - 1], 1 << 40),
        _ => (body, 1),
    };
    let bad = || CoreError::BadSize {
        text: crate::fmt::quote_input(t),
    };
    let v: f64 = num.trim().parse().map_err(|_| bad())?;
    let bytes = v * scale as f64;
    if !(bytes.is_finite() && (1.0..1.8e19).contains(&bytes)) {
        return Err(bad());
    }
    Ok(bytes as u64)
}

/// The memory a request may use, in bytes, and where that figure comes from.
pub fn memory_limit() -> Option<(u64, &'static str)> {
    if let Some(&b) = LIMIT.get() {
        return Some((b, "--max-memory"));
    }
    if let Ok(v) = std::env::var("RAILNOISE_MAX_MEMORY") {
        if let Ok(b) = parse_size(&v) {
            return Some((b, "RAILNOISE_MAX_MEMORY"));
        }
    }
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some((kib.saturating_mul(1024), "MemAvailable in /proc/meminfo"))
}

/// Refuse `bytes` for `what` when they exceed [`memory_limit`]; `change` says which option
/// makes the request smaller (e.g. "a coarser les.grid.spacing").
pub fn check_memory(what: &str, bytes: f64, change: &str) -> Result<(), CoreError> {
    let Some((limit, from)) = memory_limit() else {
        return Ok(());
    };
    // NaN counts as too much.
    if bytes.is_nan() || bytes > limit as f64 {
        return Err(CoreError::InsufficientMemory {
            what: what.to_string(),
            needed: Short(bytes).bytes(),
            available: Short(limit as f64).bytes(),
            limit_from: from.to_string(),
            change: change.to_string(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_binary_suffixes() {
        assert_eq!(parse_size("8G").unwrap(), 8 << 30);
        assert_eq!(parse_size("512MiB").unwrap(), 512 << 20);
        assert_eq!(parse_size("1.5e9").unwrap(), 1_500_000_000);
        assert_eq!(parse_size("2kb").unwrap(), 2048);
        for bad in ["", "G", "-1G", "inf", "1e300", "0", "eight"] {
            assert!(
                matches!(parse_size(bad), Err(CoreError::BadSize { .. })),
                "{bad}"
            );
        }
    }

    #[test]
    fn a_request_above_the_limit_names_the_option() {
        set_memory_limit(1 << 30);
        assert!(check_memory("x", 1e8, "y").is_ok());
        match check_memory("the LES grid", 9.1e9, "a coarser les.grid.spacing") {
            Err(CoreError::InsufficientMemory {
                needed,
                available,
                limit_from,
                ..
            }) => {
                assert_eq!(needed, "9.1 GB");
                assert_eq!(available, "1.07 GB");
                assert_eq!(limit_from, "--max-memory");
            }
            other => panic!("{other:?}"),
        }
    }
}
