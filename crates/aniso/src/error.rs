//! Typed errors of the core crate, and the parameter checks that raise them.

/// A model or material parameter is out of its domain.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A parameter that must be finite and strictly positive is not.
    #[error("{model} parameter `{name}` must be finite and > 0, got {value}")]
    NotPositive {
        /// The model or material the parameter belongs to.
        model: &'static str,
        /// The parameter's name as the paper writes it.
        name: &'static str,
        /// The rejected value.
        value: f32,
    },
    /// A parameter that must be finite and non-negative is not.
    #[error("{model} parameter `{name}` must be finite and >= 0, got {value}")]
    Negative {
        /// The model or material the parameter belongs to.
        model: &'static str,
        /// The parameter's name.
        name: &'static str,
        /// The rejected value.
        value: f32,
    },
    /// A direction parameter (an axis, a brush direction) has no direction.
    #[error("{model} parameter `{name}` must be a finite non-zero vector")]
    Degenerate {
        /// The field or model the parameter belongs to.
        model: &'static str,
        /// The parameter's name.
        name: &'static str,
    },
    /// A parameter must be finite and within `[low, high]`.
    #[error("{model} parameter `{name}` must be finite and within [{low}, {high}], got {value}")]
    OutOfRange {
        /// The model or part the parameter belongs to.
        model: &'static str,
        /// The parameter's name.
        name: &'static str,
        /// The rejected value (one component of a colour).
        value: f32,
        /// The smallest value allowed.
        low: f32,
        /// The largest value allowed.
        high: f32,
    },
    /// The material's brightest possible colour would overflow `f32`.
    #[error("material coefficients let eq. 7 reach {value:e}, beyond f32")]
    Overflow {
        /// The bound that overflowed (as `f64`).
        value: f64,
    },
    /// A model was given the wrong number of parameters.
    #[error("{model} takes {expected} parameters, got {found}")]
    Count {
        /// The model.
        model: &'static str,
        /// How many it takes.
        expected: usize,
        /// How many were given.
        found: usize,
    },
    /// The model has no local-shading form of eq. 7 (only a BSDF).
    #[error("{model} has no local-shading form (eq. 7); use its BSDF")]
    NoLocalShading {
        /// The model.
        model: &'static str,
    },
    /// The parameters are individually valid but a ratio the model needs overflows `f32`.
    #[error("{model} parameters give {ratio} = {value}, which is not a finite f32")]
    RatioOverflow {
        /// The model the parameters belong to.
        model: &'static str,
        /// The ratio, such as `c/a`.
        ratio: &'static str,
        /// The computed (non-finite) value.
        value: f32,
    },
}

/// A batch call was given slices that do not fit together.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BatchError {
    /// One slice's length differs from the first input slice's.
    #[error("slice `{name}` has length {found}, but the batch has {expected} elements")]
    LengthMismatch {
        /// Which slice, such as `normal.y` or `out`.
        name: &'static str,
        /// The batch length (that of `normal.x`).
        expected: usize,
        /// The length found.
        found: usize,
    },
    /// The SIMD level asked for cannot run here.
    #[error(transparent)]
    Simd(#[from] SimdError),
}

/// A SIMD level cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SimdError {
    /// The level exists but this CPU (or this build's target) lacks it.
    #[error("SIMD level `{0}` is not supported by this CPU")]
    Unsupported(&'static str),
    /// A level name (from the API or `ANISO_SIMD`) is not known.
    #[error("unknown SIMD level `{0}` (expected scalar, sse2, avx2, avx512, neon or auto)")]
    UnknownName(String),
    /// The environment variable `ANISO_SIMD` names no level this CPU can run.
    #[error("ANISO_SIMD={value:?} is not usable: {cause}; accepted here: {accepted}")]
    Environment {
        /// The variable's value as set.
        value: String,
        /// Why it cannot be used (an unknown name, or a level this CPU lacks).
        cause: Box<SimdError>,
        /// The values accepted on this CPU, such as `auto, scalar, sse2, avx2`.
        accepted: String,
    },
}

/// Checks that a parameter is finite and strictly positive.
pub(crate) fn positive(model: &'static str, name: &'static str, value: f32) -> Result<f32, ParamError> {
    if value.is_finite() && value > 0.0 { Ok(value) } else { Err(ParamError::NotPositive { model, name, value }) }
}

/// `(numerator/denominator)^2`, which must be finite.
pub(crate) fn squared_ratio(
    model: &'static str,
    ratio: &'static str,
    numerator: f32,
    denominator: f32,
) -> Result<f32, ParamError> {
    let value = (numerator / denominator) * (numerator / denominator);
    if value.is_finite() && numerator.is_finite() && (2.0 * numerator).is_finite() {
        Ok(value)
    } else {
        Err(ParamError::RatioOverflow { model, ratio, value })
    }
}
