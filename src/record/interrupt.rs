//! Graceful Ctrl-C: the episode loops poll a flag instead of being killed mid-write.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use super::error::{RecordError, Result};

static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// The process-wide flag set by SIGINT/SIGTERM; the handler is installed on the first call.
///
/// Loops check `flag.load(Ordering::Relaxed)`, stop, and call `finish()` so that the `.rrd`
/// file gets its footer. Without this, SIGINT kills the process and the file ends after the
/// last periodic flush. A second signal exits at once, so a stuck loop can still be stopped.
pub fn install_interrupt_flag() -> Result<Arc<AtomicBool>> {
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
    .map_err(|err| RecordError::Rerun(format!("cannot install the Ctrl-C handler: {err}")))?;
    Ok(Arc::clone(FLAG.get_or_init(|| flag)))
}
