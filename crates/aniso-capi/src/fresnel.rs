//! A conductor's Fresnel term as a kind and a parameter array (since 0.3), so that new kinds add a
//! constant, never a field.

use aniso_core::bsdf::{ComplexIor, Fresnel, FresnelKind};
use aniso_core::{Metal, glam::Vec3};

use crate::guard;
use crate::models::write_one;
use crate::pointers::writable;
use crate::status::{self, ANISO_STATUS_INVALID_ARGUMENT, AnisoStatus};

/// Which Fresnel term: `ANISO_FRESNEL_*`. Values are never reused.
pub type AnisoFresnel = u32;
/// Schlick's `F = F0 + (1 - F0) (1 - cos)^5`; parameters `F0` red, green, blue, each in
/// `[0, 1]` (`parameter_count` 3).
pub const ANISO_FRESNEL_SCHLICK: AnisoFresnel = 1;
/// The exact unpolarized reflectance of a conductor with the complex index of refraction
/// `eta + i k` per channel; parameters `eta` red, green, blue (each finite and `> 0`), then
/// `k` red, green, blue (each finite and `>= 0`) (`parameter_count` 6).
pub const ANISO_FRESNEL_CONDUCTOR: AnisoFresnel = 2;
/// Hoffman's F82-tint (OpenPBR's metal): `F0` red, green, blue, then the tint at
/// `cos = 1/7` red, green, blue, each in `[0, 1]` (`parameter_count` 6).
pub const ANISO_FRESNEL_F82_TINT: AnisoFresnel = 3;

/// The most parameters a Fresnel kind has: the length of [`AnisoFresnelDesc::parameters`].
pub const ANISO_MAX_FRESNEL_PARAMETERS: u32 = 16;

/// A Fresnel term and its parameters. Entries past `parameter_count` are ignored. An unknown
/// `kind` or a `parameter_count` other than the kind's is `ANISO_STATUS_INVALID_ARGUMENT`; a
/// parameter outside its domain `ANISO_STATUS_INVALID_PARAMETERS`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnisoFresnelDesc {
    /// `ANISO_FRESNEL_*`.
    pub kind: AnisoFresnel,
    /// How many of `parameters` are set.
    pub parameter_count: u32,
    /// The parameters.
    pub parameters: [f32; ANISO_MAX_FRESNEL_PARAMETERS as usize],
}

/// A measured metal (`ANISO_METAL_*`: its complex index of refraction near 650, 550 and
/// 450 nm, see `docs/bsdf.md`).
pub type AnisoMetal = u32;
/// Aluminium.
pub const ANISO_METAL_ALUMINIUM: AnisoMetal = 1;
/// Steel (iron).
pub const ANISO_METAL_STEEL: AnisoMetal = 2;
/// Chromium.
pub const ANISO_METAL_CHROME: AnisoMetal = 3;
/// Gold.
pub const ANISO_METAL_GOLD: AnisoMetal = 4;
/// Copper.
pub const ANISO_METAL_COPPER: AnisoMetal = 5;
/// Silver.
pub const ANISO_METAL_SILVER: AnisoMetal = 6;
/// Titanium.
pub const ANISO_METAL_TITANIUM: AnisoMetal = 7;
/// Nickel.
pub const ANISO_METAL_NICKEL: AnisoMetal = 8;
/// Brass (Cu70Zn30).
pub const ANISO_METAL_BRASS: AnisoMetal = 9;

/// The core's metal of a C value; an unknown value is `INVALID_ARGUMENT`.
pub(crate) fn metal(value: AnisoMetal) -> Result<Metal, AnisoStatus> {
    match value {
        ANISO_METAL_ALUMINIUM => Ok(Metal::Aluminium),
        ANISO_METAL_STEEL => Ok(Metal::Steel),
        ANISO_METAL_CHROME => Ok(Metal::Chrome),
        ANISO_METAL_GOLD => Ok(Metal::Gold),
        ANISO_METAL_COPPER => Ok(Metal::Copper),
        ANISO_METAL_SILVER => Ok(Metal::Silver),
        ANISO_METAL_TITANIUM => Ok(Metal::Titanium),
        ANISO_METAL_NICKEL => Ok(Metal::Nickel),
        ANISO_METAL_BRASS => Ok(Metal::Brass),
        _ => Err(ANISO_STATUS_INVALID_ARGUMENT),
    }
}

impl AnisoFresnelDesc {
    /// The descriptor of `kind` with `values` as its parameters.
    fn of(kind: AnisoFresnel, values: &[f32]) -> Self {
        let mut parameters = [0.0; ANISO_MAX_FRESNEL_PARAMETERS as usize];
        parameters[..values.len()].copy_from_slice(values);
        Self { kind, parameter_count: values.len() as u32, parameters }
    }

    /// Schlick's term of `f0`.
    pub(crate) fn schlick(f0: Vec3) -> Self {
        Self::of(ANISO_FRESNEL_SCHLICK, &f0.to_array())
    }

    /// The exact conductor of `ior`.
    pub(crate) fn conductor(ior: ComplexIor) -> Self {
        let [eta, k] = [ior.eta(), ior.k()];
        Self::of(ANISO_FRESNEL_CONDUCTOR, &[eta.x, eta.y, eta.z, k.x, k.y, k.z])
    }

    /// Checks its kind and parameter count (`INVALID_ARGUMENT`), not the parameters.
    pub(crate) fn check_kind(&self) -> Result<FresnelKind, AnisoStatus> {
        let kind = match self.kind {
            ANISO_FRESNEL_SCHLICK => FresnelKind::Schlick,
            ANISO_FRESNEL_CONDUCTOR => FresnelKind::Conductor,
            ANISO_FRESNEL_F82_TINT => FresnelKind::F82Tint,
            _ => return Err(ANISO_STATUS_INVALID_ARGUMENT),
        };
        match usize::try_from(self.parameter_count) {
            Ok(count) if count == kind.parameter_names().len() => Ok(kind),
            _ => Err(ANISO_STATUS_INVALID_ARGUMENT),
        }
    }

    /// The Fresnel term it describes: the kind, then the count, then the parameters.
    pub(crate) fn fresnel(&self) -> Result<Fresnel, AnisoStatus> {
        let kind = self.check_kind()?;
        let count = kind.parameter_names().len();
        Fresnel::with_parameters(kind, &self.parameters[..count]).map_err(status::from_param)
    }
}

/// The Fresnel descriptor of a measured metal (`ANISO_METAL_*`): Schlick's term of its `F0`.
/// Errors (nothing written), in this order: a NULL `out`: `NULL_POINTER`; an unknown metal:
/// `INVALID_ARGUMENT`. Thread-safe.
///
/// # Safety
/// `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_fresnel_metal(value: AnisoMetal, out: *mut AnisoFresnelDesc) -> AnisoStatus {
    guard::status(|| {
        writable(out)?;
        write_one(out, AnisoFresnelDesc::schlick(metal(value)?.f0()))
    })
}

/// The Fresnel descriptor of a measured metal (`ANISO_METAL_*`): `ANISO_FRESNEL_CONDUCTOR` of
/// its complex index of refraction. Errors as `aniso_fresnel_metal`. Thread-safe.
///
/// # Safety
/// `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_fresnel_metal_conductor(value: AnisoMetal, out: *mut AnisoFresnelDesc) -> AnisoStatus {
    guard::status(|| {
        writable(out)?;
        write_one(out, AnisoFresnelDesc::conductor(metal(value)?.conductor()))
    })
}
