//! `include/aniso.glsl` against the library, in a real browser: every model of the C registry
//! has its `ANISO_MODEL_*` number in the shader, and for each with a local-shading form the shader's
//! `aniso_eval` and `aniso_shade` (eq. 9, eq. 5, eq. 7), run by WebGL2 in headless Chromium
//! into a float render target, agree with `aniso_model_eval_one` and `Material::shade` at 4096
//! points: within 1e-4 relative where the value is above 1e-3 of its peak (1e-7 of the peak
//! below), exactly 0 at degenerate input, never NaN. The BSDF form of each model with a BSDF
//! (`aniso_bsdf_eval`, and for Takagi `aniso_bsdf_eval_smith_table` with its Smith texture),
//! with each Fresnel kind, agrees with `Bsdf::eval` by the same rule (Takagi's approximate
//! `Lambda` within `APPROXIMATE_LAMBDA_ERROR`).
//!
//! The quick start of `docs/realtime.md` (`ffi_tests/glsl/quickstart.frag`) must compile there too.
//! glslang, the Khronos reference compiler, compiles `ffi_tests/glsl/desktop.frag` (GLSL 4.50,
//! every entry point) to SPIR-V for OpenGL and for Vulkan, and the quick start as GLSL ES 3.00.
//!
//! Needs Chromium and glslang-tools (`make setup` installs them). WebGL2 runs on SwiftShader
//! there, in IEEE single precision (`highp` float: 23 mantissa bits).

use std::ffi::CStr;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use aniso::registry::{
    ANISO_FORM_BSDF, ANISO_FORM_LOCAL_SHADING, ANISO_MAX_PARAMETERS, AnisoModelDesc, AnisoModelInfo, aniso_model_count,
    aniso_model_eval_one, aniso_model_info,
};
use aniso::soa::AnisoVec3;
use aniso::status::ANISO_STATUS_OK;
use aniso_core::bsdf::{F82Tint, FresnelKind, Schlick};
use aniso_core::glam::Vec3;
use aniso_core::microfacet::TakagiNdf;
use aniso_core::shader::ShaderBsdf;
use aniso_core::{Bsdf, Fresnel, Material, Metal, ModelKind};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

const SHADER: &str = include_str!("../../../include/aniso.glsl");
/// The quick start of `docs/realtime.md`, which includes the shader by name.
const QUICKSTART: &str = include_str!("../../../ffi_tests/glsl/quickstart.frag");
/// A desktop GLSL 4.50 fragment shader that includes the shader and calls every entry point.
const DESKTOP: &str = "ffi_tests/glsl/desktop.frag";
/// Points per pass: a 64 x 64 render target.
const SIDE: usize = 64;
const POINTS: usize = SIDE * SIDE;
/// The largest relative error allowed for Takagi's BSDF with `aniso_bsdf_eval`'s approximate
/// `Lambda` (GGX's at the grazing-matched roughness) against the library's table at these
/// points: 6.9e-2 measured at (1, 4, 40), 3.2e-2 at a random typical set, with a margin.
const APPROXIMATE_LAMBDA_ERROR: f64 = 0.085;

/// A model as the C registry describes it.
struct Model {
    kind: ModelKind,
    value: u32,
    name: String,
    local_shading: bool,
    bsdf: bool,
    defaults: Vec<f32>,
    typical: Vec<(f32, f32)>,
}

fn registry() -> Vec<Model> {
    (0..aniso_model_count())
        .map(|index| {
            let mut info = std::mem::MaybeUninit::<AnisoModelInfo>::uninit();
            // SAFETY: `info` is valid for writes; the library fills it on success.
            assert_eq!(unsafe { aniso_model_info(index, info.as_mut_ptr()) }, ANISO_STATUS_OK);
            // SAFETY: written on success.
            let info = unsafe { info.assume_init() };
            // SAFETY: the registry's strings are static and NUL-terminated.
            let name = unsafe { CStr::from_ptr(info.name) }.to_str().unwrap().to_owned();
            // SAFETY: `parameters` holds `parameter_count` static entries.
            let parameters = unsafe { std::slice::from_raw_parts(info.parameters, info.parameter_count as usize) };
            Model {
                kind: ModelKind::from_name(&name).unwrap(),
                value: info.kind,
                local_shading: info.forms & ANISO_FORM_LOCAL_SHADING != 0,
                bsdf: info.forms & ANISO_FORM_BSDF != 0,
                defaults: parameters.iter().map(|p| p.default_value).collect(),
                typical: parameters.iter().map(|p| (p.typical_min, p.typical_max)).collect(),
                name,
            }
        })
        .collect()
}

/// The value of `const int NAME = value;` in the shader.
fn shader_constant(name: &str) -> Option<i64> {
    let prefix = format!("const int {name} = ");
    SHADER.lines().find_map(|line| line.strip_prefix(&prefix)?.strip_suffix(';')?.trim().parse().ok())
}

#[test]
fn every_model_has_its_registry_number_in_the_shader() {
    let models = registry();
    assert!(models.iter().filter(|model| model.local_shading).count() >= 2);
    for model in &models {
        let constant = format!("ANISO_MODEL_{}", model.name.to_uppercase());
        assert_eq!(shader_constant(&constant), Some(i64::from(model.value)), "{constant} in include/aniso.glsl");
    }
}

/// The Fresnel kinds' numbers and the Smith table's layout are the library's.
#[test]
fn the_shader_has_the_fresnel_numbers_and_the_smith_layout() {
    use aniso::fresnel::{ANISO_FRESNEL_CONDUCTOR, ANISO_FRESNEL_F82_TINT, ANISO_FRESNEL_SCHLICK};
    for (name, value) in [
        ("ANISO_FRESNEL_SCHLICK", ANISO_FRESNEL_SCHLICK),
        ("ANISO_FRESNEL_CONDUCTOR", ANISO_FRESNEL_CONDUCTOR),
        ("ANISO_FRESNEL_F82_TINT", ANISO_FRESNEL_F82_TINT),
    ] {
        assert_eq!(shader_constant(name), Some(i64::from(value)), "{name}");
    }
    let ndf = TakagiNdf::new(&aniso_core::Microfacet::new(1.0, 4.0, 40.0).unwrap());
    let texture = ndf.smith_table().texture();
    assert_eq!(shader_constant("ANISO_SMITH_ROWS"), Some(texture.height as i64));
    assert_eq!(shader_constant("ANISO_SMITH_COLUMNS"), Some(texture.width as i64 - 1));
    assert_eq!(shader_constant("ANISO_SMITH_FIRST_OCTAVE"), Some(i64::from(texture.first_octave)));
    assert_eq!(shader_constant("ANISO_SMITH_OCTAVE_STEPS"), Some(texture.octave_steps as i64));
}

/// One shading point: normal, tangent, light, view.
type Inputs = [Vec3; 4];

fn unit(rng: &mut Pcg64) -> Vec3 {
    loop {
        let v = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        if (0.01..1.0).contains(&v.length_squared()) {
            return v.normalize();
        }
    }
}

/// Random points (unnormalized, some with the light or eye below the surface, half the lights
/// near the eye's mirror direction), then the degenerate ones, which must give exactly 0.
fn points() -> (Vec<Inputs>, usize) {
    let mut rng = Pcg64::seed_from_u64(29);
    let degenerate: Vec<Inputs> = {
        let (n, t, l, e) = (Vec3::Z, Vec3::X, Vec3::new(0.3, 0.2, 1.0), Vec3::new(-0.2, 0.1, 1.0));
        let (nan, inf) = (Vec3::new(f32::NAN, 0.0, 1.0), Vec3::new(0.0, f32::INFINITY, 1.0));
        vec![
            [Vec3::ZERO, t, l, e],
            [n, Vec3::ZERO, l, e],
            [n, t, Vec3::ZERO, e],
            [n, t, l, Vec3::ZERO],
            [nan, t, l, e],
            [n, nan, l, e],
            [n, t, inf, e],
            [n, t, l, -inf],
            [n, n * 3.0, l, e],
            [n, t, l, -l],
            [n, t, l * 7.0, -l * 0.5],
        ]
    };
    let mut out = Vec::with_capacity(POINTS);
    while out.len() < POINTS - degenerate.len() {
        let normal = (Vec3::Z + 0.3 * unit(&mut rng)).normalize();
        let tangent = unit(&mut rng);
        let view = unit(&mut rng);
        let light = if out.len() % 2 == 0 {
            let mirror = 2.0 * normal.dot(view) * normal - view;
            (mirror + 0.15 * unit(&mut rng)).normalize()
        } else {
            unit(&mut rng)
        };
        // Lengths from 1/4 to 4, and one point in 16 scaled by 1e-30 or 1e30, where squares leave the range of f32 (the prescale).
        let mut scale = || {
            let s = rng.random_range(0.25f32..4.0);
            if rng.random_range(0..16) == 0 { s * [1e-30, 1e30][rng.random_range(0..2)] } else { s }
        };
        out.push([normal * scale(), tangent * scale(), light * scale(), view * scale()]);
    }
    let first_degenerate = out.len();
    out.extend(degenerate);
    (out, first_degenerate)
}

/// A pass of the page: `aniso_eval` of a model, `aniso_shade` of a material, or the BSDF
/// (`aniso_bsdf_eval_smith_table` when `table`, else `aniso_bsdf_eval`).
enum Pass {
    Eval { value: u32, params: [f32; 3] },
    Shade { value: u32, material: Material },
    Bsdf { value: u32, bsdf: Box<Bsdf>, uniforms: Box<ShaderBsdf>, table: bool },
}

/// `AnisoFresnel`'s kind: the C ABI's number of `ShaderBsdf::fresnel`.
fn fresnel_number(kind: FresnelKind) -> u32 {
    use aniso::fresnel::{ANISO_FRESNEL_CONDUCTOR, ANISO_FRESNEL_F82_TINT, ANISO_FRESNEL_SCHLICK};
    match kind {
        FresnelKind::Schlick => ANISO_FRESNEL_SCHLICK,
        FresnelKind::Conductor => ANISO_FRESNEL_CONDUCTOR,
        FresnelKind::F82Tint => ANISO_FRESNEL_F82_TINT,
    }
}

impl Pass {
    fn javascript(&self) -> String {
        match self {
            Pass::Eval { value, params } => format!("{{mode:0,model:{value},params:{params:?}}}"),
            Pass::Shade { value, material: m } => {
                let p = m.model().parameters();
                format!(
                    "{{mode:1,model:{value},params:[{},{},{}],ambient:{:?},diffuse:{:?},specular:{:?},colour:{:?},specular_colour:{:?}}}",
                    p[0],
                    p[1],
                    p[2],
                    m.ambient(),
                    m.diffuse(),
                    m.specular(),
                    m.colour().to_array(),
                    m.specular_colour().to_array()
                )
            }
            Pass::Bsdf { value, uniforms: u, table, .. } => {
                let smith: Vec<String> = u.smith_texels.iter().map(|t| t.to_bits().to_string()).collect();
                format!(
                    "{{mode:{},model:{value},params:{:?},normalization:{:?},lambda_alpha:{:?},smith_ratio:{:?},smith_swapped:{},fresnel_kind:{},first:{:?},second:{:?},smith_width:{},smith_height:{},smith:[{}]}}",
                    if *table { 3 } else { 2 },
                    u.params,
                    u.normalization,
                    u.lambda_alpha,
                    u.smith_ratio,
                    u.smith_swapped,
                    fresnel_number(u.fresnel),
                    u.fresnel_first,
                    u.fresnel_second,
                    u.smith_width,
                    u.smith_height,
                    smith.join(",")
                )
            }
        }
    }

    /// The largest error allowed, relative where the value is above 1e-3 of its peak:
    /// `f32` rounding, except for Takagi's BSDF with the approximate `Lambda`
    /// ([`APPROXIMATE_LAMBDA_ERROR`]).
    fn tolerance(&self) -> f64 {
        match self {
            Pass::Bsdf { bsdf, table: false, .. } if bsdf.model().kind() == ModelKind::Takagi => {
                APPROXIMATE_LAMBDA_ERROR
            }
            _ => 1e-4,
        }
    }

    /// A short label for messages.
    fn label(&self) -> String {
        match self {
            Pass::Bsdf { bsdf, table, .. } => format!(
                "bsdf {:?} {:?} {:?}{}",
                bsdf.model().kind(),
                &bsdf.model().parameters()[..],
                bsdf.fresnel().kind(),
                if *table { " (Smith table)" } else { "" }
            ),
            _ => self.javascript(),
        }
    }

    /// The library's value at each point, per channel (one channel for `Eval`).
    fn expected(&self, inputs: &[Inputs]) -> Vec<Vec<f32>> {
        match self {
            Pass::Eval { value, params } => {
                let mut desc = AnisoModelDesc {
                    kind: *value,
                    parameter_count: 3,
                    parameters: [0.0; ANISO_MAX_PARAMETERS as usize],
                };
                desc.parameters[..3].copy_from_slice(params);
                let c = |v: Vec3| AnisoVec3 { x: v.x, y: v.y, z: v.z };
                let values = inputs
                    .iter()
                    .map(|&[n, t, l, e]| {
                        let mut out = f32::NAN;
                        // SAFETY: `desc` and `out` are valid.
                        let status = unsafe { aniso_model_eval_one(&desc, c(n), c(t), c(l), c(e), &mut out) };
                        assert_eq!(status, ANISO_STATUS_OK);
                        out
                    })
                    .collect();
                vec![values]
            }
            Pass::Shade { material, .. } => {
                let rgb: Vec<Vec3> = inputs.iter().map(|&[n, t, l, e]| material.shade(n, t, l, e)).collect();
                (0..3).map(|k| rgb.iter().map(|c| c[k]).collect()).collect()
            }
            Pass::Bsdf { bsdf, .. } => {
                let rgb: Vec<Vec3> = inputs.iter().map(|&[n, t, l, e]| bsdf.eval(n, t, l, e)).collect();
                (0..3).map(|k| rgb.iter().map(|c| c[k]).collect()).collect()
            }
        }
    }
}

fn passes(models: &[Model]) -> Vec<Pass> {
    let mut rng = Pcg64::seed_from_u64(5);
    let mut out = Vec::new();
    for model in models.iter().filter(|model| model.local_shading) {
        let mut sets = vec![model.defaults.clone()];
        for _ in 0..2 {
            sets.push(model.typical.iter().map(|&(lo, hi)| rng.random_range(lo..=hi)).collect());
        }
        for params in sets {
            out.push(Pass::Eval { value: model.value, params: params.clone().try_into().unwrap() });
        }
        let specular = model.kind.with_parameters(&model.defaults).unwrap();
        for material in [
            Material::plastic(Vec3::new(0.8, 0.3, 0.1), specular).unwrap(),
            Material::metal(Vec3::new(0.95, 0.64, 0.54), specular).unwrap(),
        ] {
            out.push(Pass::Shade { value: model.value, material });
        }
    }
    let fresnels: [Fresnel; 3] = [
        Schlick::new(Vec3::new(0.95, 0.64, 0.54)).unwrap().into(),
        Metal::Gold.conductor().into(),
        F82Tint::new(Vec3::new(0.91, 0.92, 0.92), Vec3::new(0.95, 0.9, 0.8)).unwrap().into(),
    ];
    for model in models.iter().filter(|model| model.bsdf) {
        let typical: Vec<f32> = model.typical.iter().map(|&(lo, hi)| rng.random_range(lo..=hi)).collect();
        for (params, fresnel) in
            [(&model.defaults, &fresnels[0]), (&typical, &fresnels[1]), (&model.defaults, &fresnels[2])]
        {
            let specular = model.kind.with_parameters(params).unwrap();
            let tables = if model.kind == ModelKind::Takagi { vec![false, true] } else { vec![false] };
            for table in tables {
                let bsdf = Box::new(Bsdf::with_fresnel(specular, *fresnel));
                let uniforms = Box::new(ShaderBsdf::new(&bsdf));
                out.push(Pass::Bsdf { value: model.value, bsdf, uniforms, table });
            }
        }
    }
    out
}

/// The page: the shader runs each pass over the points (read from an RGBA32F texture, four
/// texels a point) into a 64 x 64 RGBA32F target; the read-back bits go into the DOM.
fn page(inputs: &[Inputs], passes: &[Pass]) -> String {
    let mut bits = String::new();
    for point in inputs {
        for v in point {
            for x in v.to_array().into_iter().chain([0.0]) {
                write!(bits, "{},", x.to_bits()).unwrap();
            }
        }
    }
    let passes: Vec<String> = passes.iter().map(Pass::javascript).collect();
    format!(
        r#"<!doctype html><html><body><canvas id="c" width="{SIDE}" height="{SIDE}"></canvas>
<pre id="result"></pre><script id="shader" type="x-shader/x-fragment">#version 300 es
precision highp float;
precision highp int;
{SHADER}
uniform highp sampler2D points;
uniform int mode;
uniform int model;
uniform vec3 params;
uniform float ambient, diffuse, specular;
uniform vec3 colour, specular_colour;
uniform float normalization, smith_ratio;
uniform vec2 lambda_alpha;
uniform bool smith_swapped;
uniform int fresnel_kind;
uniform vec3 fresnel_first, fresnel_second;
uniform highp sampler2D smith;
out vec4 result;
vec3 input_vector(ivec2 cell, int k) {{ return texelFetch(points, ivec2(4 * cell.x + k, cell.y), 0).xyz; }}
void main() {{
  ivec2 cell = ivec2(gl_FragCoord.xy);
  vec3 n = input_vector(cell, 0), t = input_vector(cell, 1), l = input_vector(cell, 2), e = input_vector(cell, 3);
  if (mode == 0) {{
    result = vec4(aniso_eval(model, params, n, t, l, e), 0.0, 0.0, 1.0);
  }} else if (mode == 1) {{
    AnisoMaterial m = AnisoMaterial(model, params, ambient, diffuse, specular, colour, specular_colour);
    result = vec4(aniso_shade(m, n, t, l, e), 1.0);
  }} else {{
    AnisoBsdf b = AnisoBsdf(model, params, normalization, lambda_alpha, smith_ratio, smith_swapped,
      AnisoFresnel(fresnel_kind, fresnel_first, fresnel_second));
    vec3 f = mode == 2 ? aniso_bsdf_eval(b, n, t, l, e) : aniso_bsdf_eval_smith_table(b, smith, n, t, l, e);
    result = vec4(f, 1.0);
  }}
}}
</script><script id="quickstart" type="x-shader/x-fragment">{quickstart}</script><script>
const side = {SIDE};
const bits = new Uint32Array([{bits}]);
const passes = [{passes}];
const out = document.getElementById('result');
try {{
  const gl = document.getElementById('c').getContext('webgl2');
  if (!gl) throw new Error('no WebGL2');
  if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('no EXT_color_buffer_float');
  const compile = (type, source) => {{
    const s = gl.createShader(type); gl.shaderSource(s, source); gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error('compile: ' + gl.getShaderInfoLog(s));
    return s;
  }};
  const program = gl.createProgram();
  gl.attachShader(program, compile(gl.VERTEX_SHADER,
    '#version 300 es\nvoid main() {{ vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2); gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0); }}'));
  gl.attachShader(program, compile(gl.FRAGMENT_SHADER, document.getElementById('shader').textContent));
  compile(gl.FRAGMENT_SHADER, document.getElementById('quickstart').textContent);
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error('link: ' + gl.getProgramInfoLog(program));
  gl.useProgram(program);
  const texture = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 4 * side, side, 0, gl.RGBA, gl.FLOAT, new Float32Array(bits.buffer));
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  const target = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, target);
  gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, side, side);
  const framebuffer = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0);
  gl.viewport(0, 0, side, side);
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D, texture);
  const at = (name) => gl.getUniformLocation(program, name);
  gl.uniform1i(at('points'), 0);
  gl.uniform1i(at('smith'), 1);
  const smith = gl.createTexture();
  gl.activeTexture(gl.TEXTURE1);
  gl.bindTexture(gl.TEXTURE_2D, smith);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.R32F, 1, 1, 0, gl.RED, gl.FLOAT, new Float32Array(1));
  const lines = [];
  for (const pass of passes) {{
    if (pass.mode >= 2) {{
      gl.uniform1f(at('normalization'), pass.normalization); gl.uniform2fv(at('lambda_alpha'), pass.lambda_alpha);
      gl.uniform1f(at('smith_ratio'), pass.smith_ratio); gl.uniform1i(at('smith_swapped'), pass.smith_swapped ? 1 : 0);
      gl.uniform1i(at('fresnel_kind'), pass.fresnel_kind);
      gl.uniform3fv(at('fresnel_first'), pass.first); gl.uniform3fv(at('fresnel_second'), pass.second);
      if (pass.smith.length > 0) {{
        gl.texImage2D(gl.TEXTURE_2D, 0, gl.R32F, pass.smith_width, pass.smith_height, 0, gl.RED, gl.FLOAT,
          new Float32Array(new Uint32Array(pass.smith).buffer));
      }}
    }}
    gl.uniform1i(at('mode'), pass.mode);
    gl.uniform1i(at('model'), pass.model);
    gl.uniform3fv(at('params'), pass.params);
    if (pass.mode === 1) {{
      gl.uniform1f(at('ambient'), pass.ambient); gl.uniform1f(at('diffuse'), pass.diffuse);
      gl.uniform1f(at('specular'), pass.specular);
      gl.uniform3fv(at('colour'), pass.colour); gl.uniform3fv(at('specular_colour'), pass.specular_colour);
    }}
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    const pixels = new Float32Array(4 * side * side);
    gl.readPixels(0, 0, side, side, gl.RGBA, gl.FLOAT, pixels);
    lines.push(Array.from(new Uint32Array(pixels.buffer)).join(','));
  }}
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  const precision = gl.getShaderPrecisionFormat(gl.FRAGMENT_SHADER, gl.HIGH_FLOAT).precision;
  out.setAttribute('data-renderer', debug ? gl.getParameter(debug.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  out.setAttribute('data-precision', String(precision));
  out.textContent = lines.join('\n');
  out.setAttribute('data-status', 'ok');
}} catch (error) {{
  out.setAttribute('data-status', 'failed');
  out.textContent = String(error);
}}
</script></body></html>
"#,
        bits = bits.trim_end_matches(','),
        quickstart = quickstart_source(),
        passes = passes.join(",")
    )
}

/// The quick start with the shader in place of its `#include` line, as an engine's
/// preprocessor would give it to the compiler.
fn quickstart_source() -> String {
    QUICKSTART.replace("#include \"aniso.glsl\"", SHADER)
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `page` loaded in headless Chromium; its DOM after the scripts ran.
fn run_in_chromium(html: &str) -> String {
    let dir = workspace_root().join("target/glsl-check");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("index.html");
    std::fs::write(&file, html).unwrap();
    let profile = dir.join("profile");
    let output = Command::new("chromium")
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking"])
        .args(["--disable-component-update", "--disable-sync", "--virtual-time-budget=30000", "--dump-dom"])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("file://{}", file.canonicalize().unwrap().display()))
        .output()
        .expect("chromium runs (`make setup` installs Debian's chromium)");
    assert!(output.status.success(), "chromium failed: {}", String::from_utf8_lossy(&output.stderr));
    String::from_utf8(output.stdout).unwrap()
}

fn attribute<'a>(dom: &'a str, name: &str) -> Option<&'a str> {
    let start = dom.find(&format!("{name}=\""))? + name.len() + 2;
    Some(&dom[start..start + dom[start..].find('"')?])
}

#[test]
fn the_shader_agrees_with_the_library_in_webgl2() {
    let models = registry();
    let (inputs, first_degenerate) = points();
    let passes = passes(&models);
    let dom = run_in_chromium(&page(&inputs, &passes));
    let body = dom.split("<pre id=\"result\"").nth(1).expect("the result element");
    let status = attribute(body, "data-status");
    let text = &body[body.find('>').unwrap() + 1..body.find("</pre>").unwrap()];
    assert_eq!(status, Some("ok"), "the page failed: {text}");
    eprintln!(
        "WebGL2 renderer: {}; highp float precision: {} bits",
        attribute(body, "data-renderer").unwrap_or("?"),
        attribute(body, "data-precision").unwrap_or("?")
    );
    let rows: Vec<Vec<f32>> =
        text.lines().map(|line| line.split(',').map(|v| f32::from_bits(v.parse().unwrap())).collect()).collect();
    assert_eq!(rows.len(), passes.len());
    let mut failures = Vec::new();
    for (pass, row) in passes.iter().zip(&rows) {
        let label = pass.label();
        for (channel, expected) in pass.expected(&inputs).iter().enumerate() {
            let peak = expected.iter().copied().filter(|v| v.is_finite()).fold(0.0f32, f32::max);
            let mut worst = (0.0f64, 0usize);
            for (i, &want) in expected.iter().enumerate() {
                // Texel (x, y) of the read-back is point y * side + x.
                let got = row[4 * i + channel];
                if !got.is_finite() {
                    failures.push(format!("{label}: point {i} channel {channel} gives {got}"));
                } else if i >= first_degenerate && got != 0.0 && want == 0.0 {
                    failures.push(format!("{label}: degenerate point {i} gives {got}, not 0"));
                } else {
                    let scale = f64::from(want.abs().max(1e-3 * peak));
                    let error = f64::from(got - want).abs() / scale;
                    if error > worst.0 {
                        worst = (error, i);
                    }
                }
            }
            if worst.0 > pass.tolerance() {
                let i = worst.1;
                failures.push(format!(
                    "{label}: channel {channel} point {i} {:?}: shader {} against {} ({:.2e} relative)",
                    inputs[i],
                    row[4 * i + channel],
                    expected[i],
                    worst.0
                ));
            }
            eprintln!("{label} channel {channel}: largest relative error {:.2e} (point {})", worst.0, worst.1);
        }
    }
    assert!(failures.is_empty(), "{} failure(s):\n{}", failures.len(), failures.join("\n"));
}

/// `glslangValidator` with `arguments`; panics with its output unless it succeeds.
fn glslang(arguments: &[&std::ffi::OsStr]) {
    let output = Command::new("glslangValidator")
        .args(arguments)
        .output()
        .unwrap_or_else(|e| panic!("cannot run glslangValidator ({e}); `make setup` installs Debian's glslang-tools"));
    assert!(
        output.status.success(),
        "glslangValidator {arguments:?} failed:\n{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn glslang_compiles_the_shader_as_glsl_450_and_as_glsl_es_300() {
    let root = workspace_root();
    let dir = root.join("target/glsl-check");
    std::fs::create_dir_all(&dir).unwrap();
    let include = format!("-I{}", root.join("include").display());
    let desktop = root.join(DESKTOP);
    // -G: SPIR-V for OpenGL 4.5; -V: for Vulkan 1.0. Both validated by SPIRV-Tools.
    for (target, name) in [("-G", "opengl"), ("-V", "vulkan")] {
        let spirv = dir.join(format!("desktop-{name}.spv"));
        let _ = std::fs::remove_file(&spirv);
        glslang(&[
            target.as_ref(),
            "--spirv-val".as_ref(),
            include.as_ref(),
            "-S".as_ref(),
            "frag".as_ref(),
            "-o".as_ref(),
            spirv.as_os_str(),
            desktop.as_os_str(),
        ]);
        let words = std::fs::read(&spirv).expect("glslang wrote the SPIR-V module");
        assert_eq!(words.get(..4), Some(&0x0723_0203u32.to_le_bytes()[..]), "{name}: not a SPIR-V module");
    }
    let quickstart = dir.join("quickstart.frag");
    std::fs::write(&quickstart, quickstart_source()).unwrap();
    glslang(&["-S".as_ref(), "frag".as_ref(), quickstart.as_os_str()]);
}
