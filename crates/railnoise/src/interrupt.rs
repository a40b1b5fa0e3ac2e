//! Graceful interruption of the long runs (`railnoise run --model fe`, `railnoise flow`).
//!
//! [`install`] turns SIGINT and SIGTERM into a flag instead of an immediate exit; the long
//! loops poll it ([`check`], or the flag itself through `railnoise_flow::RunOptions`) at a
//! point where the work so far is safe on disk — after a band's results are stored, after a
//! flow step (the run then writes its checkpoint) — and stop there
//! with [`Interrupted`], which the CLI reports with exit code 130 and how to resume. A second
//! signal while the first is being honoured exits at once (code 1), so a stuck run can
//! still be stopped.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use thiserror::Error;

/// Exit code of an interrupted run (128 + SIGINT, as shells report it).
pub const EXIT_CODE: u8 = 130;

fn flag_cell() -> &'static Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| Arc::new(AtomicBool::new(false)))
}

/// The run was stopped by SIGINT or SIGTERM at a safe point.
#[derive(Debug, Error)]
#[error("interrupted (SIGINT/SIGTERM) {at}; everything before is saved: rerun the same command to resume")]
pub struct Interrupted {
    /// Where the run stopped, e.g. "before band 1250 Hz".
    pub at: String,
}

/// Route SIGINT and SIGTERM to the flag (idempotent). A second signal after the first
/// exits the process with code 1.
pub fn install() -> std::io::Result<()> {
    static INSTALLED: OnceLock<()> = OnceLock::new();
    if INSTALLED.get().is_some() {
        return Ok(());
    }
    let flag = flag_cell().clone();
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // Order matters: the conditional shutdown sees the flag before this signal sets it.
        signal_hook::flag::register_conditional_shutdown(sig, 1, flag.clone())?;
        signal_hook::flag::register(sig, flag.clone())?;
    }
    let _ = INSTALLED.set(());
    Ok(())
}

/// The shared flag (true once a signal arrived), for loops in other crates.
pub fn flag() -> Arc<AtomicBool> {
    flag_cell().clone()
}

/// True once SIGINT or SIGTERM arrived (after [`install`]).
pub fn requested() -> bool {
    flag_cell().load(Ordering::SeqCst)
}

/// `Err(Interrupted)` once a signal arrived; `at` names the point, e.g. "before band 500 Hz".
pub fn check(at: impl FnOnce() -> String) -> Result<(), Interrupted> {
    if requested() {
        Err(Interrupted { at: at() })
    } else {
        Ok(())
    }
}

/// Find an [`Interrupted`] anywhere in an error's source chain.
pub fn find<'a>(e: &'a (dyn std::error::Error + 'static)) -> Option<&'a Interrupted> {
    let mut cur = Some(e);
    while let Some(err) = cur {
        if let Some(i) = err.downcast_ref::<Interrupted>() {
            return Some(i);
        }
        cur = err.source();
    }
    None
}
