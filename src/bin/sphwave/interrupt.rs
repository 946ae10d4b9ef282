//! Ctrl-C (SIGINT) and SIGTERM during `run` and `resume`: the first signal asks the run to
//! stop after the current step (it then writes a checkpoint and the outputs so far, prints
//! how to resume and exits with 130); a second one exits at once with 130 (every output is
//! written atomically, so no file is left half written).

use std::sync::atomic::{AtomicBool, Ordering};

/// Set by the first signal.
static REQUESTED: AtomicBool = AtomicBool::new(false);

/// The exit code of an interrupted run (128 + SIGINT, as a shell reports it).
pub const EXIT_CODE: u8 = 130;

/// Installs the handler; an error (a handler already installed) is returned as text.
pub fn install() -> Result<(), String> {
    ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::SeqCst) {
            std::process::exit(i32::from(EXIT_CODE));
        }
    })
    .map_err(|e| format!("cannot install the Ctrl-C / SIGTERM handler: {e}"))
}

/// True once a signal has asked the run to stop.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}
