//! The fuzz harnesses of aniso. Each decodes raw bytes (every bit pattern is a fair float:
//! NaN payloads, infinities, subnormals, signed zeros) into parameters, lengths, vectors and
//! pointer faults, calls the code under test, and asserts:
//! - the status is a documented code, and exactly the one the documented checks give;
//! - on failure nothing was written;
//! - on success every output is finite and `>= 0` and equals the scalar reference.
//!
//! `fuzz/` runs them under libFuzzer (cargo-fuzz); `tests/replay.rs` replays the checked-in
//! corpora and regressions through the same functions in `cargo test`.

use arbitrary::{Result, Unstructured};

use aniso::glam::Vec3;
use aniso::{Level, Linear, Material, Microfacet, Ohira, ShadingBuf, Soa3Buf, Soa3Mut, Specular, Spiral, Spun};
use capi::material::{
    AnisoMaterial, AnisoMaterialDesc, AnisoSpecular, aniso_material_free, aniso_material_new, aniso_material_shade,
};
use capi::models::{AnisoMicrofacetParams, AnisoOhiraParams, aniso_microfacet_eval, aniso_ohira_eval};
use capi::soa::{AnisoShadingSoa, AnisoSoa3, AnisoSoa3Mut, AnisoVec3};
use capi::status::*;
use capi::tangent::{
    AnisoLinearField, AnisoSpiralField, AnisoSpunField, aniso_tangents_linear, aniso_tangents_spiral,
    aniso_tangents_spun,
};

/// The names of the harnesses, as the fuzz targets and the corpus folders are named.
pub const TARGETS: [&str; 7] =
    ["capi_models", "capi_shade", "capi_tangents", "capi_bsdf", "core_levels", "scene_file", "cli_args"];

/// Runs the harness called `name` on `data`.
pub fn run(name: &str, data: &[u8]) {
    match name {
        "capi_models" => capi_models(data),
        "capi_shade" => capi_shade(data),
        "capi_tangents" => capi_tangents(data),
        "capi_bsdf" => capi_bsdf(data),
        "core_levels" => core_levels(data),
        "scene_file" => scene_file(data),
        "cli_args" => cli_args(data),
        _ => panic!("unknown harness {name}"),
    }
}

const DOCUMENTED: [AnisoStatus; 4] =
    [ANISO_STATUS_OK, ANISO_STATUS_NULL_POINTER, ANISO_STATUS_INVALID_PARAMETERS, ANISO_STATUS_INVALID_ARGUMENT];
/// A NaN bit pattern no computation produces: a slot still holding it was not written.
const UNWRITTEN: u32 = 0x7fc0_1234;

fn floats(u: &mut Unstructured<'_>, n: usize) -> Result<Vec<f32>> {
    (0..n).map(|_| u.arbitrary::<f32>()).collect()
}

/// Twelve columns of `n` arbitrary floats, read column after column.
fn columns(u: &mut Unstructured<'_>, n: usize) -> Result<ShadingBuf> {
    let mut buf = ShadingBuf::default();
    for column in buf.columns_mut() {
        *column = floats(u, n)?;
    }
    Ok(buf)
}

fn soa3(columns: &Soa3Buf) -> AnisoSoa3 {
    AnisoSoa3 { x: columns.x.as_ptr(), y: columns.y.as_ptr(), z: columns.z.as_ptr() }
}

fn c_batch(columns: &ShadingBuf) -> AnisoShadingSoa {
    AnisoShadingSoa {
        normal: soa3(&columns.normal),
        tangent: soa3(&columns.tangent),
        light: soa3(&columns.light),
        view: soa3(&columns.view),
    }
}

fn point(columns: &ShadingBuf, i: usize) -> [Vec3; 4] {
    [columns.normal.get(i), columns.tangent.get(i), columns.light.get(i), columns.view.get(i)]
}

fn bits(values: &[f32]) -> Vec<u32> {
    values.iter().map(|v| v.to_bits()).collect()
}

fn check_value(got: f32, want: f32) {
    assert!(got.is_finite() && got >= 0.0, "output {got} is not finite and >= 0");
    assert_eq!(got.to_bits(), want.to_bits(), "output {got} differs from the scalar reference {want}");
}

/// `aniso_microfacet_eval` and `aniso_ohira_eval`, with null, misaligned and aliased pointers.
pub fn capi_models(data: &[u8]) {
    let _ = capi_models_inner(&mut Unstructured::new(data));
}

fn capi_models_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let ohira: bool = u.arbitrary()?;
    let params: [f32; 3] = u.arbitrary()?;
    let n = u.int_in_range(0..=40usize)?;
    let faults: u8 = u.arbitrary()?;
    let (null_component, alias_column) = (u.int_in_range(0..=11usize)?, u.int_in_range(0..=11usize)?);
    let mut columns = columns(u, n)?;
    let before: Vec<Vec<u32>> = columns.columns().iter().map(|c| bits(c)).collect();
    let mut c_in = c_batch(&columns);
    if faults & 8 != 0 {
        let soa = match null_component / 3 {
            0 => &mut c_in.normal,
            1 => &mut c_in.tangent,
            2 => &mut c_in.light,
            _ => &mut c_in.view,
        };
        match null_component % 3 {
            0 => soa.x = std::ptr::null(),
            1 => soa.y = std::ptr::null(),
            _ => soa.z = std::ptr::null(),
        }
    }
    let mut out = vec![UNWRITTEN; n + 1];
    let out_ptr: *mut f32 = if faults & 32 != 0 {
        columns.columns_mut()[alias_column].as_mut_ptr()
    } else if faults & 16 != 0 {
        // SAFETY: one byte into a buffer of n + 1 words still leaves n floats of room.
        unsafe { (out.as_mut_ptr() as *mut u8).add(1) as *mut f32 }
    } else {
        out.as_mut_ptr() as *mut f32
    };
    let out_ptr = if faults & 4 != 0 { std::ptr::null_mut() } else { out_ptr };
    let input: *const AnisoShadingSoa = if faults & 2 != 0 { std::ptr::null() } else { &c_in };
    let [a, b, c] = params;
    let (micro, oh) = (AnisoMicrofacetParams { a, b, c }, AnisoOhiraParams { p: a, q: b, r: c });
    // SAFETY: every non-null pointer refers to at least n floats (or the parameter structs).
    let status = unsafe {
        if ohira {
            aniso_ohira_eval(if faults & 1 != 0 { std::ptr::null() } else { &oh }, input, n, out_ptr)
        } else {
            aniso_microfacet_eval(if faults & 1 != 0 { std::ptr::null() } else { &micro }, input, n, out_ptr)
        }
    };
    let model =
        if ohira { Ohira::new(a, b, c).map(Specular::Ohira) } else { Microfacet::new(a, b, c).map(Specular::Takagi) };
    let expected = if n == 0 {
        ANISO_STATUS_OK
    } else if faults & (1 | 2 | 4 | 8) != 0 {
        ANISO_STATUS_NULL_POINTER
    } else if faults & (16 | 32) != 0 {
        ANISO_STATUS_INVALID_ARGUMENT
    } else if model.is_err() {
        ANISO_STATUS_INVALID_PARAMETERS
    } else {
        ANISO_STATUS_OK
    };
    assert!(DOCUMENTED.contains(&status), "undocumented status {status}");
    assert_eq!(status, expected, "faults {faults:#x}, n {n}");
    assert!(columns.columns().iter().map(|c| bits(c)).eq(before.iter().cloned()), "inputs are never written");
    if status != ANISO_STATUS_OK || n == 0 {
        assert!(out.iter().all(|&w| w == UNWRITTEN), "nothing is written on failure");
        return Ok(());
    }
    let model = model.expect("checked");
    let got: Vec<f32> = out[..n].iter().map(|&w| f32::from_bits(w)).collect();
    for (i, &value) in got.iter().enumerate() {
        let [nn, t, l, v] = point(&columns, i);
        check_value(value, model.eval(nn, t, l, v));
    }
    assert_eq!(out[n], UNWRITTEN, "nothing past n is written");
    Ok(())
}

/// `aniso_material_new` from raw coefficients and model kinds, then `aniso_material_shade`.
pub fn capi_shade(data: &[u8]) {
    let _ = capi_shade_inner(&mut Unstructured::new(data));
}

fn capi_shade_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let [ambient, diffuse, specular]: [f32; 3] = u.arbitrary()?;
    let (colour, specular_colour): ([f32; 3], [f32; 3]) = (u.arbitrary()?, u.arbitrary()?);
    let kind = match u.int_in_range(0..=4u8)? {
        0 => u.arbitrary()?,
        1 | 2 => capi::material::ANISO_MODEL_MICROFACET,
        _ => capi::material::ANISO_MODEL_OHIRA,
    };
    let params: [f32; 3] = u.arbitrary()?;
    let vec3 = |v: [f32; 3]| AnisoVec3 { x: v[0], y: v[1], z: v[2] };
    let [a, b, c] = params;
    let desc = AnisoMaterialDesc {
        ambient,
        diffuse,
        specular,
        colour: vec3(colour),
        specular_colour: vec3(specular_colour),
        model: AnisoSpecular {
            model: kind,
            microfacet: AnisoMicrofacetParams { a, b, c },
            ohira: AnisoOhiraParams { p: a, q: b, r: c },
        },
    };
    let untouched = std::ptr::NonNull::<AnisoMaterial>::dangling().as_ptr();
    let mut handle = untouched;
    // SAFETY: valid pointers to a descriptor and a handle slot.
    let status = unsafe { aniso_material_new(&desc, &mut handle) };
    let model = match kind {
        capi::material::ANISO_MODEL_MICROFACET => Some(Microfacet::new(a, b, c).map(Specular::Takagi)),
        capi::material::ANISO_MODEL_OHIRA => Some(Ohira::new(a, b, c).map(Specular::Ohira)),
        _ => None,
    };
    let rust = model.map(|m| {
        m.and_then(|m| Material::new(ambient, diffuse, specular, Vec3::from(colour), Vec3::from(specular_colour), m))
    });
    let expected = match &rust {
        None => ANISO_STATUS_INVALID_ARGUMENT,
        Some(Err(_)) => ANISO_STATUS_INVALID_PARAMETERS,
        Some(Ok(_)) => ANISO_STATUS_OK,
    };
    assert_eq!(status, expected, "material_new");
    let Some(Ok(material)) = rust else {
        assert_eq!(handle, untouched, "the out-parameter is written only on success");
        return Ok(());
    };
    let n = u.int_in_range(0..=24usize)?;
    let columns = columns(u, n)?;
    let mut rgb = [vec![UNWRITTEN; n], vec![UNWRITTEN; n], vec![UNWRITTEN; n]];
    let out = AnisoSoa3Mut {
        x: rgb[0].as_mut_ptr() as *mut f32,
        y: rgb[1].as_mut_ptr() as *mut f32,
        z: rgb[2].as_mut_ptr() as *mut f32,
    };
    let c_in = c_batch(&columns);
    // SAFETY: a live material and arrays of n floats.
    let shaded = unsafe { aniso_material_shade(handle, &c_in, n, &out) };
    // SAFETY: made above, freed once.
    unsafe { aniso_material_free(handle) };
    assert_eq!(shaded, ANISO_STATUS_OK);
    for i in 0..n {
        let [nn, t, l, v] = point(&columns, i);
        let want = material.shade(nn, t, l, v);
        for (channel, values) in rgb.iter().enumerate() {
            check_value(f32::from_bits(values[i]), want[channel]);
        }
    }
    Ok(())
}

/// The tangent-field helpers with raw field parameters, positions and normals.
pub fn capi_tangents(data: &[u8]) {
    let _ = capi_tangents_inner(&mut Unstructured::new(data));
}

fn capi_tangents_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let kind = u.int_in_range(0..=2u8)?;
    let (centre, axis, pitch): ([f32; 3], [f32; 3], f32) = (u.arbitrary()?, u.arbitrary()?, u.arbitrary()?);
    let n = u.int_in_range(0..=24usize)?;
    let inputs: Vec<Vec<f32>> = (0..6).map(|_| floats(u, n)).collect::<Result<_>>()?;
    let vec3 = |v: [f32; 3]| AnisoVec3 { x: v[0], y: v[1], z: v[2] };
    let soa = |k: usize| AnisoSoa3 { x: inputs[k].as_ptr(), y: inputs[k + 1].as_ptr(), z: inputs[k + 2].as_ptr() };
    let (positions, normals) = (soa(0), soa(3));
    let mut out = [vec![UNWRITTEN; n], vec![UNWRITTEN; n], vec![UNWRITTEN; n]];
    let out_soa = AnisoSoa3Mut {
        x: out[0].as_mut_ptr() as *mut f32,
        y: out[1].as_mut_ptr() as *mut f32,
        z: out[2].as_mut_ptr() as *mut f32,
    };
    let (c, a) = (Vec3::from(centre), Vec3::from(axis));
    // Which pointer, if any, is NULL: none, the field, positions, normals, out, or one array.
    let hole = u.int_in_range(0..=5u8)?;
    let mut positions = positions;
    if hole == 5 {
        positions.y = std::ptr::null();
    }
    let null_if = |k: u8, p: *const AnisoSoa3| if hole == k { std::ptr::null() } else { p };
    let (positions, normals) = (null_if(2, &positions), null_if(3, &normals));
    let out_ptr: *const AnisoSoa3Mut = if hole == 4 { std::ptr::null() } else { &out_soa };
    let field_ptr = |field: *const u8| if hole == 1 { std::ptr::null() } else { field };
    let (spun, spiral, linear) = (
        AnisoSpunField { centre: vec3(centre), axis: vec3(axis) },
        AnisoSpiralField { centre: vec3(centre), axis: vec3(axis), pitch },
        AnisoLinearField { direction: vec3(axis) },
    );
    // SAFETY: each pointer is NULL or points to a valid field struct or arrays of n floats.
    let (status, valid) = unsafe {
        match kind {
            0 => (
                aniso_tangents_spun(field_ptr((&raw const spun).cast()).cast(), positions, normals, n, out_ptr),
                Spun::new(c, a).is_ok(),
            ),
            1 => (
                aniso_tangents_spiral(field_ptr((&raw const spiral).cast()).cast(), positions, normals, n, out_ptr),
                Spiral::new(c, a, pitch).is_ok(),
            ),
            _ => (
                aniso_tangents_linear(field_ptr((&raw const linear).cast()).cast(), positions, normals, n, out_ptr),
                Linear::new(a).is_ok(),
            ),
        }
    };
    // The documented order: NULL pointers before the field's parameters.
    let expected = match (n, hole, valid) {
        (0, ..) => ANISO_STATUS_OK,
        (_, 1..=5, _) => ANISO_STATUS_NULL_POINTER,
        (_, _, true) => ANISO_STATUS_OK,
        _ => ANISO_STATUS_INVALID_ARGUMENT,
    };
    assert_eq!(status, expected, "hole {hole}, valid field {valid}");
    if status != ANISO_STATUS_OK || n == 0 {
        assert!(out.iter().flatten().all(|&w| w == UNWRITTEN));
        return Ok(());
    }
    for i in 0..n {
        let t = Vec3::new(f32::from_bits(out[0][i]), f32::from_bits(out[1][i]), f32::from_bits(out[2][i]));
        assert!(t.is_finite(), "tangent {t} is not finite");
        if t != Vec3::ZERO {
            assert!((t.length() - 1.0).abs() <= 1e-5, "tangent {t} is not unit length");
            let normal = aniso::frame::direction(Vec3::new(inputs[3][i], inputs[4][i], inputs[5][i]))
                .expect("a tangent needs a normal");
            assert!(t.dot(normal).abs() <= 1e-5, "tangent {t} is not in the tangent plane of {normal}");
        }
    }
    Ok(())
}

/// The core crate's batch functions at every SIMD level this CPU has, against the scalar level.
pub fn core_levels(data: &[u8]) {
    let _ = core_levels_inner(&mut Unstructured::new(data));
}

fn core_levels_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let [a, b, c]: [f32; 3] = u.arbitrary()?;
    let Ok(microfacet) = Microfacet::new(a, b, c) else { return Ok(()) };
    let n = u.int_in_range(0..=70usize)?;
    let columns = columns(u, n)?;
    let input = columns.batch();
    let mut models = vec![Specular::Takagi(microfacet)];
    models.extend(Ohira::matched_to(&microfacet).ok().map(Specular::Ohira));
    for model in models {
        let mut reference = vec![0.0; n];
        model.eval_batch_at(Level::Scalar, &input, &mut reference).expect("equal lengths");
        // The plastic preset scales k by 1/peak, which is refused for extreme parameters.
        let material = Material::plastic(Vec3::new(0.7, 0.2, 0.1), model).ok();
        let mut shaded = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let [r, g, bl] = &mut shaded;
        if let Some(material) = &material {
            material.shade_batch_at(Level::Scalar, &input, Soa3Mut::new(r, g, bl)).expect("equal lengths");
        }
        for level in Level::supported() {
            let mut got = vec![f32::NAN; n];
            model.eval_batch_at(level, &input, &mut got).expect("equal lengths");
            for (i, (&g, &w)) in got.iter().zip(&reference).enumerate() {
                check_value(g, w);
                let [nn, t, l, v] = point(&columns, i);
                assert_eq!(w.to_bits(), model.eval(nn, t, l, v).to_bits());
            }
            if let Some(material) = &material {
                let mut rgb = [vec![f32::NAN; n], vec![f32::NAN; n], vec![f32::NAN; n]];
                let [r, g, bl] = &mut rgb;
                material.shade_batch_at(level, &input, Soa3Mut::new(r, g, bl)).expect("equal lengths");
                assert!(rgb.iter().flatten().all(|v| v.is_finite() && *v >= 0.0), "{level} shade is finite");
                assert_eq!(bits(&rgb.concat()), bits(&shaded.concat()), "{level} shade");
            }
        }
    }
    Ok(())
}

/// The scene-file parser on arbitrary text.
pub fn scene_file(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(file) = aniso_render::description::parse(&text) {
        assert!(file.settings.width >= 1 && file.settings.height >= 1);
    }
}

/// The command line's option parsing and checks, on arbitrary words (nothing is rendered).
pub fn cli_args(data: &[u8]) {
    use clap::Parser as _;
    let mut u = Unstructured::new(data);
    let Ok(words) = u.arbitrary::<Vec<String>>() else { return };
    let words = std::iter::once("aniso".to_owned()).chain(words.into_iter().take(16));
    if let Ok(aniso_cli::Cli { command: aniso_cli::Command::Render(args) }) = aniso_cli::Cli::try_parse_from(words)
        && let Ok((_, settings)) = aniso_cli::render_settings(&args)
    {
        assert!(settings.exposure.is_finite() && settings.exposure > 0.0);
    }
}

/// `aniso_bsdf_new_conductor`, `_eval`, `_pdf` and `_sample` with arbitrary parameters, F0,
/// vectors and uniform numbers: the documented status, finite outputs `>= 0`, unit lights,
/// `pdf` equal to `aniso_bsdf_pdf`'s, zeros for failed samples, nothing written on failure.
pub fn capi_bsdf(data: &[u8]) {
    let _ = capi_bsdf_inner(&mut Unstructured::new(data));
}

fn capi_bsdf_inner(u: &mut Unstructured<'_>) -> Result<()> {
    use capi::bsdf::*;
    use capi::material::{ANISO_MODEL_MICROFACET, ANISO_MODEL_OHIRA};
    let ohira: bool = u.arbitrary()?;
    let params: [f32; 3] = u.arbitrary()?;
    let f0: [f32; 3] = u.arbitrary()?;
    let [a, b, c] = params;
    let specular = AnisoSpecular {
        model: if ohira { ANISO_MODEL_OHIRA } else { ANISO_MODEL_MICROFACET },
        microfacet: AnisoMicrofacetParams { a, b, c },
        ohira: AnisoOhiraParams { p: a, q: b, r: c },
    };
    let model =
        if ohira { Ohira::new(a, b, c).map(Specular::Ohira) } else { Microfacet::new(a, b, c).map(Specular::Takagi) };
    let valid = model.is_ok() && f0.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v));
    let sentinel = 0x10 as *mut AnisoBsdf;
    let mut handle = sentinel;
    // SAFETY: valid pointers.
    let status =
        unsafe { aniso_bsdf_new_conductor(&specular, AnisoVec3 { x: f0[0], y: f0[1], z: f0[2] }, &mut handle) };
    if !valid {
        assert_eq!(status, ANISO_STATUS_INVALID_PARAMETERS);
        assert_eq!(handle, sentinel, "the out-parameter is written only on success");
        return Ok(());
    }
    assert_eq!(status, ANISO_STATUS_OK);
    let n = u.int_in_range(0..=16usize)?;
    let columns = columns(u, n)?;
    let (u1, u2) = (floats(u, n)?, floats(u, n)?);
    let c_in = c_batch(&columns);
    let mut f = [vec![UNWRITTEN; n], vec![UNWRITTEN; n], vec![UNWRITTEN; n]];
    let f_out = AnisoSoa3Mut {
        x: f[0].as_mut_ptr() as *mut f32,
        y: f[1].as_mut_ptr() as *mut f32,
        z: f[2].as_mut_ptr() as *mut f32,
    };
    let mut pdf = vec![0.0f32; n];
    let (mut fused, mut fused_pdf) = (Soa3Buf::zeros(n), vec![0.0f32; n]);
    let mut light = Soa3Buf::zeros(n);
    let mut weight = Soa3Buf::zeros(n);
    let mut drawn_pdf = vec![0.0f32; n];
    let s_in = AnisoSampleSoa {
        normal: soa3(&columns.normal),
        tangent: soa3(&columns.tangent),
        view: soa3(&columns.view),
        u1: u1.as_ptr(),
        u2: u2.as_ptr(),
    };
    let out_soa = |b: &mut Soa3Buf| AnisoSoa3Mut { x: b.x.as_mut_ptr(), y: b.y.as_mut_ptr(), z: b.z.as_mut_ptr() };
    let s_out =
        AnisoSampleOut { light: out_soa(&mut light), pdf: drawn_pdf.as_mut_ptr(), weight: out_soa(&mut weight) };
    // SAFETY: a live handle and arrays of n floats each.
    let statuses = unsafe {
        [
            aniso_bsdf_eval(handle, &c_in, n, &f_out),
            aniso_bsdf_pdf(handle, &c_in, n, pdf.as_mut_ptr()),
            aniso_bsdf_sample(handle, &s_in, n, &s_out),
            aniso_bsdf_eval_pdf(handle, &c_in, n, &out_soa(&mut fused), fused_pdf.as_mut_ptr()),
        ]
    };
    assert_eq!(statuses, [ANISO_STATUS_OK; 4]);
    for i in 0..n {
        let value = [0, 1, 2].map(|k| f32::from_bits(f[k][i]));
        // The fused call: the two calls' values, or 0 for both where the pdf was not finite.
        let (g, q) = (fused.get(i), fused_pdf[i]);
        assert!(q.to_bits() == pdf[i].to_bits(), "fused pdf {q} vs {}", pdf[i]);
        assert!(
            g.to_array().map(f32::to_bits) == value.map(f32::to_bits) || (g == Vec3::ZERO && q == 0.0),
            "fused f {g} vs {value:?}"
        );
        assert!(value.iter().all(|v| v.is_finite() && *v >= 0.0), "f = {value:?}");
        assert!(pdf[i].is_finite() && pdf[i] >= 0.0);
        let (l, w, p) = (light.get(i), weight.get(i), drawn_pdf[i]);
        assert!(l.is_finite() && w.is_finite() && p.is_finite() && p >= 0.0 && w.min_element() >= 0.0);
        if p == 0.0 {
            assert_eq!((l, w), (Vec3::ZERO, Vec3::ZERO), "a failed sample writes zeros");
        } else {
            assert!((l.length() - 1.0).abs() < 1e-5, "light {l} is not unit");
            // SAFETY: the live handle and one point.
            let again = unsafe {
                let one = |v: f32| [v];
                let (nx, ny, nz) = (one(columns.normal.x[i]), one(columns.normal.y[i]), one(columns.normal.z[i]));
                let (tx, ty, tz) = (one(columns.tangent.x[i]), one(columns.tangent.y[i]), one(columns.tangent.z[i]));
                let (vx, vy, vz) = (one(columns.view.x[i]), one(columns.view.y[i]), one(columns.view.z[i]));
                let (lx, ly, lz) = (one(l.x), one(l.y), one(l.z));
                let soa = |x: &[f32; 1], y: &[f32; 1], z: &[f32; 1]| AnisoSoa3 {
                    x: x.as_ptr(),
                    y: y.as_ptr(),
                    z: z.as_ptr(),
                };
                let point = AnisoShadingSoa {
                    normal: soa(&nx, &ny, &nz),
                    tangent: soa(&tx, &ty, &tz),
                    light: soa(&lx, &ly, &lz),
                    view: soa(&vx, &vy, &vz),
                };
                let mut again = [0.0f32];
                assert_eq!(aniso_bsdf_pdf(handle, &point, 1, again.as_mut_ptr()), ANISO_STATUS_OK);
                again[0]
            };
            assert!((again - p).abs() <= 1e-5 * p, "pdf {again} vs sampled {p}");
        }
    }
    // SAFETY: made above, freed once.
    unsafe { aniso_bsdf_free(handle) };
    Ok(())
}
