//! The panic boundary: no Rust panic unwinds into C.

use std::panic::{UnwindSafe, catch_unwind};

use crate::status::{ANISO_STATUS_PANIC, AnisoStatus};

/// Runs `body`, turning `Err(status)` into that status and a panic into `ANISO_STATUS_PANIC`.
pub(crate) fn status(body: impl FnOnce() -> Result<(), AnisoStatus> + UnwindSafe) -> AnisoStatus {
    match catch_unwind(body) {
        Ok(Ok(())) => crate::status::ANISO_STATUS_OK,
        Ok(Err(status)) => status,
        Err(_) => ANISO_STATUS_PANIC,
    }
}

/// [`status`] for a batch entry point: `n = 0` is OK and runs nothing.
pub(crate) fn batch(n: usize, body: impl FnOnce() -> Result<(), AnisoStatus> + UnwindSafe) -> AnisoStatus {
    if n == 0 { crate::status::ANISO_STATUS_OK } else { status(body) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_a_status() {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let result = status(|| panic!("boom"));
        std::panic::set_hook(previous);
        assert_eq!(result, ANISO_STATUS_PANIC);
        assert_eq!(status(|| Err(3)), 3);
        assert_eq!(status(|| Ok(())), 0);
    }
}
