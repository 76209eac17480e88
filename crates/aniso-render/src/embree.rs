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

/// Whether the library traces 16-ray packets natively on this CPU.
fn native_packets(device: &Device) -> bool {
    // SAFETY: a live device.
    unsafe { sys::rtcGetDeviceProperty(device.raw, sys::RTCDeviceProperty::NATIVE_RAY16_SUPPORTED) != 0 }
}

/// A committed Embree scene, ready for ray queries from any thread.
pub struct Scene {
    raw: sys::RTCScene,
    /// Whether the library traces 16-ray packets natively (else [`RayPacket`]s go ray by ray).
    packets: bool,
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
        let scene = Self { raw, packets: native_packets(device) };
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

    /// Whether [`RayPacket`]s go to Embree as one 16-ray query (the default where the library
    /// traces 16-ray packets natively; elsewhere they always go ray by ray). `false` traces
    /// them one ray at a time.
    pub fn set_packets(&mut self, device: &Device, packets: bool) {
        self.packets = packets && native_packets(device);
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

    /// The nearest hits of a packet's active rays ([`RayPacket::hit`]): one
    /// `rtcIntersect16`, or one `rtcIntersect1` per active ray where the library has no native
    /// 16-wide packets; nothing for a packet with no active ray.
    pub fn intersect_packet(&self, packet: &mut RayPacket) {
        if packet.is_empty() {
            return;
        }
        if self.packets {
            // SAFETY: a committed scene; the packet is 64-byte aligned, initialized and laid out
            // as the library's `RTCRayHit16` (see `Hit16`); inactive lanes are ignored.
            unsafe {
                sys::rtcIntersect16(
                    packet.valid.as_ptr(),
                    self.raw,
                    (&raw mut packet.query).cast(),
                    std::ptr::null_mut(),
                )
            };
        } else {
            for lane in packet.active() {
                let (origin, direction) = packet.ray(lane);
                if let Some((t, geometry)) = self.intersect(origin, direction, packet.query.ray.tfar[lane]) {
                    packet.query.ray.tfar[lane] = t;
                    packet.query.hit.geometry[lane] = geometry;
                }
            }
        }
    }

    /// Whether anything lies along each active ray of a packet ([`RayPacket::occluded`]):
    /// one `rtcOccluded16`, or one `rtcOccluded1` per active ray; nothing for a packet with no
    /// active ray.
    pub fn occluded_packet(&self, packet: &mut RayPacket) {
        if packet.is_empty() {
            return;
        }
        if self.packets {
            // SAFETY: a committed scene; the packet's rays are an initialized `RTCRay16` at its
            // start, 64-byte aligned.
            unsafe { sys::rtcOccluded16(packet.valid.as_ptr(), self.raw, &mut packet.query.ray, std::ptr::null_mut()) };
        } else {
            for lane in packet.active() {
                let (origin, direction) = packet.ray(lane);
                if self.occluded(origin, direction, packet.query.ray.tfar[lane]) {
                    packet.query.ray.tfar[lane] = f32::NEG_INFINITY;
                }
            }
        }
    }
}

/// Rays in a [`RayPacket`].
pub const PACKET: usize = 16;

/// `RTCHit16` as the Embree we link lays it out: SoA rows, `instPrimID` included (see [`Hit`]).
#[repr(C, align(64))]
struct Hit16 {
    normal: [[f32; PACKET]; 3],
    uv: [[f32; PACKET]; 2],
    primitive: [u32; PACKET],
    geometry: [u32; PACKET],
    instance: [u32; PACKET],
    instance_primitive: [u32; PACKET],
}

/// `RTCRayHit16` with [`Hit16`].
#[repr(C, align(64))]
struct RayHit16 {
    ray: sys::RTCRay16,
    hit: Hit16,
}

/// Up to [`PACKET`] rays traced together (Embree's SoA packet, 64-byte aligned), for coherent
/// rays such as a block of camera rays: [`Scene::intersect_packet`] and
/// [`Scene::occluded_packet`]. Lanes are inactive until [`Self::set`].
pub struct RayPacket {
    query: RayHit16,
    /// `-1` for an active lane, `0` for an inactive one, as Embree's `valid` mask.
    valid: [i32; PACKET],
}

impl Default for RayPacket {
    fn default() -> Self {
        Self::new()
    }
}

impl RayPacket {
    /// A packet with every lane inactive.
    pub fn new() -> Self {
        const ZERO: [f32; PACKET] = [0.0; PACKET];
        const NONE: [u32; PACKET] = [INVALID_GEOMETRY_ID; PACKET];
        let ray = sys::RTCRay16 {
            org_x: ZERO,
            org_y: ZERO,
            org_z: ZERO,
            tnear: ZERO,
            dir_x: ZERO,
            dir_y: ZERO,
            dir_z: ZERO,
            time: ZERO,
            tfar: ZERO,
            mask: [u32::MAX; PACKET],
            id: [0; PACKET],
            flags: [0; PACKET],
        };
        let hit = Hit16 {
            normal: [ZERO; 3],
            uv: [ZERO; 2],
            primitive: NONE,
            geometry: NONE,
            instance: NONE,
            instance_primitive: NONE,
        };
        Self { query: RayHit16 { ray, hit }, valid: [0; PACKET] }
    }

    /// Makes every lane inactive.
    pub fn clear(&mut self) {
        self.valid = [0; PACKET];
    }

    /// Activates `lane` (below [`PACKET`]) with a ray and no hit yet.
    #[inline]
    pub fn set(&mut self, lane: usize, origin: [f32; 3], direction: [f32; 3], t_far: f32) {
        let ray = &mut self.query.ray;
        [ray.org_x[lane], ray.org_y[lane], ray.org_z[lane]] = origin;
        [ray.dir_x[lane], ray.dir_y[lane], ray.dir_z[lane]] = direction;
        ray.tfar[lane] = t_far;
        self.query.hit.geometry[lane] = INVALID_GEOMETRY_ID;
        self.valid[lane] = -1;
    }

    /// Whether no lane is active.
    fn is_empty(&self) -> bool {
        self.valid.iter().all(|&valid| valid == 0)
    }

    /// The active lanes.
    fn active(&self) -> impl Iterator<Item = usize> + use<> {
        let valid = self.valid;
        (0..PACKET).filter(move |&lane| valid[lane] != 0)
    }

    /// `lane`'s origin and direction.
    fn ray(&self, lane: usize) -> ([f32; 3], [f32; 3]) {
        let ray = &self.query.ray;
        ([ray.org_x[lane], ray.org_y[lane], ray.org_z[lane]], [ray.dir_x[lane], ray.dir_y[lane], ray.dir_z[lane]])
    }

    /// After [`Scene::intersect_packet`]: `(t, geometry ID)` of an active lane's nearest hit.
    #[inline]
    pub fn hit(&self, lane: usize) -> Option<(f32, u32)> {
        let geometry = self.query.hit.geometry[lane];
        (self.valid[lane] != 0 && geometry != INVALID_GEOMETRY_ID).then(|| (self.query.ray.tfar[lane], geometry))
    }

    /// After [`Scene::occluded_packet`]: whether an active lane's ray is blocked.
    #[inline]
    pub fn occluded(&self, lane: usize) -> bool {
        self.valid[lane] != 0 && self.query.ray.tfar[lane] == f32::NEG_INFINITY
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

    /// Packets, native or ray by ray, give each active lane what a single ray gives and
    /// leave inactive lanes without a hit: random rays at the cylinder from all around, with
    /// random lanes off and random lengths.
    #[test]
    fn packets_find_what_single_rays_find() {
        use rand_xoshiro::SplitMix64;
        use rand_xoshiro::rand_core::{RngCore, SeedableRng};
        let description = crate::SceneDescription::new(crate::SceneKind::Cylinder);
        let device = Device::new().expect("Embree device");
        let mut scene = Scene::new(&device, &description.meshes()).expect("scene");
        let mut random = SplitMix64::seed_from_u64(7);
        let mut uniform = move || (random.next_u32() >> 8) as f32 / (1u32 << 24) as f32;
        let point = |uniform: &mut dyn FnMut() -> f32, scale: f32| [0; 3].map(|_| scale * (2.0 * uniform() - 1.0));
        for native in [true, false] {
            scene.set_packets(&device, native);
            let (mut hits, mut blocked) = (0, 0);
            for _ in 0..400 {
                let mut packet = RayPacket::new();
                let mut rays = [None; PACKET];
                for (lane, ray) in rays.iter_mut().enumerate() {
                    let (origin, target) = (point(&mut uniform, 4.0), point(&mut uniform, 1.2));
                    let direction = [0, 1, 2].map(|k| target[k] - origin[k]);
                    // Lengths from 0.1 to 2.1 of the way to the target, some lanes off.
                    let t_far = 0.1 + 2.0 * uniform();
                    if uniform() < 0.8 {
                        packet.set(lane, origin, direction, t_far);
                        *ray = Some((origin, direction, t_far));
                    }
                }
                let mut shadows = RayPacket::new();
                for (lane, ray) in rays.iter().enumerate() {
                    if let Some((origin, direction, t_far)) = *ray {
                        shadows.set(lane, origin, direction, t_far);
                    }
                }
                scene.intersect_packet(&mut packet);
                scene.occluded_packet(&mut shadows);
                for (lane, ray) in rays.iter().enumerate() {
                    let Some((origin, direction, t_far)) = *ray else {
                        assert_eq!((packet.hit(lane), shadows.occluded(lane)), (None, false), "lane {lane} is off");
                        continue;
                    };
                    let want = scene.intersect(origin, direction, t_far);
                    assert_eq!(packet.hit(lane), want, "native {native}: lane {lane}, {origin:?} along {direction:?}");
                    assert_eq!(shadows.occluded(lane), scene.occluded(origin, direction, t_far), "lane {lane}");
                    hits += usize::from(want.is_some());
                    blocked += usize::from(shadows.occluded(lane));
                }
            }
            assert!(hits > 1000 && blocked > 1000, "{hits} hits, {blocked} blocked");
        }
    }

    /// The library writes nothing past [`RayHit`]. (With the bindings' shorter `RTCRayHit`
    /// in `Guarded`, the Embree provisioned here writes `instPrimID`, 0xffffffff, into the
    /// first canary word.)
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
        // The triangle lies at distance 1; Embree's kernels round it differently per ISA (1.0
        // with AVX-512, 1 - 2^-24 with AVX2).
        let (distance, geometry) = scene.intersect([0.0, 0.0, -1.0], [0.0, 0.0, 1.0], f32::INFINITY).expect("a hit");
        assert!((distance - 1.0).abs() <= 2.0 * f32::EPSILON && geometry == 0, "{distance}, {geometry}");
    }
}
