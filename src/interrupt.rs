//! Ctrl-C for `handsight run`: the first SIGINT sets a flag the cycle loop
//! reads (the mission then halts its tree, brings both hands to a safe stop
//! and still writes its report); a second one ends the process at once.

use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

#[cfg(unix)]
extern "C" fn on_sigint(_: libc::c_int) {
    // Only async-signal-safe work here: an atomic swap, and _exit.
    if INTERRUPTED.swap(true, Ordering::SeqCst) {
        // SAFETY: _exit is async-signal-safe.
        unsafe { libc::_exit(130) };
    }
}

/// Installs the handler once; the flag it sets, or `None` where signals
/// are not supported.
pub fn install() -> Option<&'static AtomicBool> {
    #[cfg(unix)]
    {
        let handler: extern "C" fn(libc::c_int) = on_sigint;
        // SAFETY: the handler only touches an atomic and calls _exit.
        let previous = unsafe { libc::signal(libc::SIGINT, handler as libc::sighandler_t) };
        if previous == libc::SIG_ERR {
            return None;
        }
        Some(&INTERRUPTED)
    }
    #[cfg(not(unix))]
    {
        None
    }
}
