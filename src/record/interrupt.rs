//! Graceful Ctrl-C: the episode loops poll a flag instead of being killed mid-write.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use super::error::{RecordError, Result};

/// Installs a SIGINT/SIGTERM handler that sets the returned flag.
///
/// Loops check `flag.load(Ordering::Relaxed)`, stop, and call `finish()` so that the `.rrd`
/// file gets its footer. Without this, SIGINT kills the process and the file ends after the
/// last periodic flush (still readable, see the crate README). A second signal exits at once,
/// so a stuck loop can still be stopped. Can be installed once per process.
pub fn install_interrupt_flag() -> Result<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    let handler_flag = Arc::clone(&flag);
    ctrlc::set_handler(move || {
        if handler_flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    })
    .map_err(|err| RecordError::Rerun(format!("cannot install the Ctrl-C handler: {err}")))?;
    Ok(flag)
}
