//! Safe wrappers over Embree 4: RAII for device, scene and geometry, and Embree's error
//! callback turned into Rust errors.

use std::ffi::{CStr, c_char, c_void};
use std::sync::Mutex;

use embree4_sys as sys;

/// An error Embree reported.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("Embree error {code}: {message}")]
pub struct EmbreeError {
    /// Embree's `RTCError` code.
    pub code: String,
    /// Embree's message.
    pub message: String,
}

/// The first error the callback saw since the last check.
type ErrorSlot = Mutex<Option<EmbreeError>>;

/// `RTC_INVALID_GEOMETRY_ID` of rtcore_common.h (a cast macro bindgen does not carry over).
const INVALID_GEOMETRY_ID: u32 = u32::MAX;

unsafe extern "C" fn record_error(user: *mut c_void, code: sys::RTCError, message: *const c_char) {
    // SAFETY: `user` is the `ErrorSlot` boxed in `Device`, alive while the device is.
    let slot = unsafe { &*(user as *const ErrorSlot) };
    let message = if message.is_null() {
        String::new()
    } else {
        // SAFETY: Embree passes a NUL-terminated string valid during the call.
        unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned()
    };
    if let Ok(mut slot) = slot.lock() {
        slot.get_or_insert(EmbreeError { code: format!("{code:?}"), message });
    }
}

/// An Embree device.
pub struct Device {
    raw: sys::RTCDevice,
    errors: Box<ErrorSlot>,
}

// SAFETY: Embree devices are thread-safe; the error slot is a Mutex.
unsafe impl Send for Device {}
// SAFETY: as above.
unsafe impl Sync for Device {}

impl Device {
    /// Creates a device with Embree's default configuration.
    pub fn new() -> Result<Self, EmbreeError> {
        // SAFETY: a NULL configuration string is allowed.
        let raw = unsafe { sys::rtcNewDevice(std::ptr::null()) };
        if raw.is_null() {
            // SAFETY: a NULL device asks for the error of the last device creation.
            let code = unsafe { sys::rtcGetDeviceError(std::ptr::null_mut()) };
            return Err(EmbreeError { code: format!("{code:?}"), message: "rtcNewDevice failed".to_owned() });
        }
        let errors: Box<ErrorSlot> = Box::new(Mutex::new(None));
        // SAFETY: the slot outlives the device (dropped after rtcReleaseDevice).
        unsafe { sys::rtcSetDeviceErrorFunction(raw, Some(record_error), &*errors as *const ErrorSlot as *mut c_void) };
        Ok(Self { raw, errors })
    }

    /// Embree's version number, such as 40400.
    pub fn version(&self) -> i64 {
        // SAFETY: a live device.
        unsafe { sys::rtcGetDeviceProperty(self.raw, sys::RTCDeviceProperty::VERSION) as i64 }
    }

    /// The error recorded since the last check, if any.
    pub fn check(&self) -> Result<(), EmbreeError> {
        match self.errors.lock().ok().and_then(|mut slot| slot.take()) {
            Some(error) => Err(error),
            None => Ok(()),
        }
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: releases our reference; scenes hold their own.
        unsafe { sys::rtcReleaseDevice(self.raw) };
    }
}

/// A committed Embree scene, ready for ray queries from any thread.
pub struct Scene {
    raw: sys::RTCScene,
}

// SAFETY: a committed scene may be traced from many threads at once.
unsafe impl Send for Scene {}
// SAFETY: as above.
unsafe impl Sync for Scene {}

/// A triangle mesh to attach.
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Vertex indices, three per triangle.
    pub triangles: Vec<[u32; 3]>,
}

impl Scene {
    /// Builds and commits a scene of triangle meshes; geometry `i` gets geometry ID `i`.
    pub fn new(device: &Device, meshes: &[TriangleMesh]) -> Result<Self, EmbreeError> {
        // SAFETY: a live device.
        let raw = unsafe { sys::rtcNewScene(device.raw) };
        device.check()?;
        let scene = Self { raw };
        // Watertight intersection: rays never slip between triangles that share an edge.
        // SAFETY: a live scene.
        unsafe { sys::rtcSetSceneFlags(scene.raw, sys::RTCSceneFlags::ROBUST) };
        for (id, mesh) in meshes.iter().enumerate() {
            // SAFETY: a live device; the buffers are sized for the mesh and filled before commit.
            unsafe {
                let geometry = sys::rtcNewGeometry(device.raw, sys::RTCGeometryType::TRIANGLE);
                device.check()?;
                let vertices = sys::rtcSetNewGeometryBuffer(
                    geometry,
                    sys::RTCBufferType::VERTEX,
                    0,
                    sys::RTCFormat::FLOAT3,
                    12,
                    mesh.positions.len(),
                ) as *mut [f32; 3];
                let indices = sys::rtcSetNewGeometryBuffer(
                    geometry,
                    sys::RTCBufferType::INDEX,
                    0,
                    sys::RTCFormat::UINT3,
                    12,
                    mesh.triangles.len(),
                ) as *mut [u32; 3];
                if let Err(error) = device.check() {
                    sys::rtcReleaseGeometry(geometry);
                    return Err(error);
                }
                std::ptr::copy_nonoverlapping(mesh.positions.as_ptr(), vertices, mesh.positions.len());
                std::ptr::copy_nonoverlapping(mesh.triangles.as_ptr(), indices, mesh.triangles.len());
                sys::rtcCommitGeometry(geometry);
                sys::rtcAttachGeometryByID(scene.raw, geometry, id as u32);
                sys::rtcReleaseGeometry(geometry);
            }
            device.check()?;
        }
        // SAFETY: a live scene.
        unsafe { sys::rtcCommitScene(scene.raw) };
        device.check()?;
        Ok(scene)
    }

    /// The nearest hit along a ray: `(t, geometry ID)`, or `None`.
    #[inline]
    pub fn intersect(&self, origin: [f32; 3], direction: [f32; 3], t_far: f32) -> Option<(f32, u32)> {
        let mut query = RayHit::new(origin, direction, t_far);
        // SAFETY: a committed scene; the query is initialized and laid out as the library's
        // `RTCRayHit` (see `RayHit`); NULL arguments mean defaults.
        unsafe { sys::rtcIntersect1(self.raw, (&raw mut query).cast(), std::ptr::null_mut()) };
        (query.hit.geometry != INVALID_GEOMETRY_ID).then_some((query.ray.tfar, query.hit.geometry))
    }

    /// Whether anything lies along the ray before `t_far`.
    #[inline]
    pub fn occluded(&self, origin: [f32; 3], direction: [f32; 3], t_far: f32) -> bool {
        let mut query = ray(origin, direction, t_far);
        // SAFETY: a committed scene; NULL arguments mean defaults.
        unsafe { sys::rtcOccluded1(self.raw, &mut query, std::ptr::null_mut()) };
        // Embree sets tfar to -inf when the ray is occluded.
        query.tfar == f32::NEG_INFINITY
    }
}

/// `RTCHit` as the Embree we link lays it out. Its `rtcore_config.h` defines
/// `RTC_GEOMETRY_INSTANCE_ARRAY`, which appends `instPrimID` to the hit; the bindings of
/// `embree4-sys` come from older headers without it, so their `RTCRayHit` is 16 bytes short
/// and Embree would write past it. This layout is right with or without the option (without
/// it, the last field is merely unused).
#[repr(C, align(16))]
struct Hit {
    normal: [f32; 3],
    uv: [f32; 2],
    primitive: u32,
    geometry: u32,
    instance: [u32; 1],
    instance_primitive: [u32; 1],
}

/// `RTCRayHit` with [`Hit`].
#[repr(C, align(16))]
struct RayHit {
    ray: sys::RTCRay,
    hit: Hit,
}

impl RayHit {
    /// A query along a ray, with no hit yet.
    fn new(origin: [f32; 3], direction: [f32; 3], t_far: f32) -> Self {
        let none = INVALID_GEOMETRY_ID;
        Self {
            ray: ray(origin, direction, t_far),
            hit: Hit {
                normal: [0.0; 3],
                uv: [0.0; 2],
                primitive: none,
                geometry: none,
                instance: [none],
                instance_primitive: [none],
            },
        }
    }
}

fn ray(origin: [f32; 3], direction: [f32; 3], t_far: f32) -> sys::RTCRay {
    sys::RTCRay {
        org_x: origin[0],
        org_y: origin[1],
        org_z: origin[2],
        tnear: 0.0,
        dir_x: direction[0],
        dir_y: direction[1],
        dir_z: direction[2],
        time: 0.0,
        tfar: t_far,
        mask: u32::MAX,
        id: 0,
        flags: 0,
    }
}

impl Drop for Scene {
    fn drop(&mut self) {
        // SAFETY: releases our reference to a live scene.
        unsafe { sys::rtcReleaseScene(self.raw) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_triangle() -> (Device, Scene) {
        let device = Device::new().expect("Embree device");
        let mesh = TriangleMesh {
            positions: vec![[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]],
            triangles: vec![[0, 1, 2]],
        };
        let scene = Scene::new(&device, &[mesh]).expect("scene");
        (device, scene)
    }

    /// The library writes nothing past [`RayHit`]. (With the bindings' shorter `RTCRayHit`
    /// in `Guarded`, the Embree provisioned here writes `instPrimID`, 0xffffffff, into the
    /// first canary word: measured on 2026-12-15.)
    #[test]
    fn a_hit_writes_nothing_past_our_hit_layout() {
        #[repr(C)]
        struct Guarded<T> {
            query: T,
            canary: [u32; 8],
        }
        let (_device, scene) = one_triangle();
        let canary = [0xdead_beef; 8];
        let mut ours = Guarded { query: RayHit::new([0.0, 0.0, -1.0], [0.0, 0.0, 1.0], f32::INFINITY), canary };
        // SAFETY: a committed scene and an initialized query.
        unsafe { sys::rtcIntersect1(scene.raw, (&raw mut ours.query).cast(), std::ptr::null_mut()) };
        assert_eq!(ours.query.hit.geometry, 0, "the ray hits the triangle");
        assert_eq!(ours.canary, canary, "nothing past RayHit is written");
        assert_eq!(scene.intersect([0.0, 0.0, -1.0], [0.0, 0.0, 1.0], f32::INFINITY), Some((1.0, 0)));
    }
}
