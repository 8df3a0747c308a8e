//! Ctrl-C stops a whole command: the work in flight ends cleanly (episodes stop, optimiser
//! runs stop after their iteration in flight), its files are finished and say `interrupted`,
//! nothing more runs, and the command fails with [`Interrupted`] (exit status 130).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use anyhow::{Context, Result};

static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// The process-wide flag set by Ctrl-C (SIGINT); the handler is installed on the first call.
///
/// Once set it stays set: a command polls it between units of work and stops, rather than
/// resetting it and carrying on with the next episode as if nothing had happened. Without the
/// flag, SIGINT would kill the process and a `.rrd` file would end after its last periodic
/// flush. A second signal exits at once, so a stuck loop can still be stopped.
pub fn interrupt_flag() -> Result<Arc<AtomicBool>> {
    if let Some(flag) = FLAG.get() {
        return Ok(Arc::clone(flag));
    }
    let flag = Arc::new(AtomicBool::new(false));
    let handler_flag = Arc::clone(&flag);
    ctrlc::set_handler(move || {
        if handler_flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    })
    .context("cannot install the Ctrl-C handler")?;
    Ok(Arc::clone(FLAG.get_or_init(|| flag)))
}

/// Whether Ctrl-C was pressed (false if the handler was never installed).
pub fn interrupted() -> bool {
    FLAG.get().is_some_and(|f| f.load(Ordering::Relaxed))
}

/// A command stopped by Ctrl-C; the message says what was written and what is incomplete.
/// The binary exits with status 130 (128 + SIGINT) for it.
#[derive(Debug, thiserror::Error)]
#[error("interrupted: {0}")]
pub struct Interrupted(pub String);

/// Exit status of an interrupted command (128 + SIGINT).
pub const INTERRUPTED_EXIT: u8 = 130;
