//! The panic boundary: no Rust panic unwinds into C.

use std::panic::{UnwindSafe, catch_unwind};

use crate::status::{ANISO_STATUS_PANIC, AnisoStatus};

/// Runs `body`, turning `Err(status)` into that status and a panic into `ANISO_STATUS_PANIC`.
pub(crate) fn status(body: impl FnOnce() -> Result<(), AnisoStatus> + UnwindSafe) -> AnisoStatus {
    match catch_unwind(|| {
        inject::maybe_panic();
        body()
    }) {
        Ok(Ok(())) => crate::status::ANISO_STATUS_OK,
        Ok(Err(status)) => status,
        Err(_) => ANISO_STATUS_PANIC,
    }
}

/// [`status`] for a batch entry point: `n = 0` is OK and runs nothing.
pub(crate) fn batch(n: usize, body: impl FnOnce() -> Result<(), AnisoStatus> + UnwindSafe) -> AnisoStatus {
    if n == 0 { crate::status::ANISO_STATUS_OK } else { status(body) }
}

/// A test-only way to make the next entry point on this thread panic inside the boundary.
#[cfg(test)]
pub(crate) mod inject {
    use std::cell::Cell;

    thread_local! {
        static ARMED: Cell<bool> = const { Cell::new(false) };
    }

    /// The next guarded entry point called on this thread panics.
    pub(crate) fn arm() {
        ARMED.with(|armed| armed.set(true));
    }

    pub(super) fn maybe_panic() {
        if ARMED.with(|armed| armed.replace(false)) {
            panic!("injected panic");
        }
    }
}

#[cfg(not(test))]
mod inject {
    #[inline(always)]
    pub(super) fn maybe_panic() {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::{AnisoMicrofacetParams, aniso_microfacet_eval, aniso_microfacet_eval_one};
    use crate::soa::{AnisoShadingSoa, AnisoSoa3, AnisoVec3};

    fn quietly<T>(body: impl FnOnce() -> T) -> T {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let result = body();
        std::panic::set_hook(previous);
        result
    }

    #[test]
    fn a_panic_becomes_a_status() {
        let result = quietly(|| status(|| panic!("boom")));
        assert_eq!(result, ANISO_STATUS_PANIC);
        assert_eq!(status(|| Err(3)), 3);
        assert_eq!(status(|| Ok(())), 0);
    }

    #[test]
    fn a_panic_inside_real_entry_points_is_caught_and_writes_no_out_parameter() {
        let params = AnisoMicrofacetParams { a: 1.0, b: 4.0, c: 40.0 };
        let v = |x, y, z| AnisoVec3 { x, y, z };
        let mut one = -7.0f32;
        let result = quietly(|| {
            inject::arm();
            // SAFETY: valid pointers.
            unsafe {
                aniso_microfacet_eval_one(&params, v(0., 1., 0.), v(1., 0., 0.), v(0., 1., 0.), v(0., 1., 0.), &mut one)
            }
        });
        assert_eq!(result, ANISO_STATUS_PANIC);
        assert_eq!(one, -7.0, "the out-parameter is untouched");

        let (unit, zero) = ([1.0f32; 4], [0.0f32; 4]);
        let soa = |x: &[f32; 4], y: &[f32; 4], z: &[f32; 4]| AnisoSoa3 { x: x.as_ptr(), y: y.as_ptr(), z: z.as_ptr() };
        let input = AnisoShadingSoa {
            normal: soa(&zero, &unit, &zero),
            tangent: soa(&unit, &zero, &zero),
            light: soa(&zero, &unit, &zero),
            view: soa(&zero, &unit, &zero),
        };
        let mut out = [-7.0f32; 4];
        let result = quietly(|| {
            inject::arm();
            // SAFETY: valid pointers to 4 floats each.
            unsafe { aniso_microfacet_eval(&params, &input, 4, out.as_mut_ptr()) }
        });
        assert_eq!(result, ANISO_STATUS_PANIC);
        assert_eq!(out, [-7.0; 4]);
        // The next call, not armed, succeeds: the library is still usable.
        // SAFETY: as above.
        assert_eq!(unsafe { aniso_microfacet_eval(&params, &input, 4, out.as_mut_ptr()) }, 0);
        assert!(out.iter().all(|&x| x > 0.0));
    }
}
