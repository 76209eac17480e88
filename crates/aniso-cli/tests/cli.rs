//! `aniso render` as a user runs it: the highlight line, the files, and clear errors.

use std::process::Command;

fn aniso(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_aniso")).args(args).output().expect("the binary runs")
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("aniso-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Parses `highlight <model>: top=<deg> side=<deg> alpha=<deg>`.
fn highlight(stdout: &str, model: &str) -> (f32, f32, f32) {
    let line = stdout.lines().find(|l| l.starts_with(&format!("highlight {model}: "))).expect("highlight line");
    let value = |key: &str| -> f32 {
        let rest = &line[line.find(&format!("{key}=")).expect("key") + key.len() + 1..];
        rest.split_whitespace().next().unwrap().parse().expect("degrees")
    };
    let degrees = line.split_whitespace().filter(|w| w.contains('=')).all(|w| {
        let v = w.split('=').nth(1).unwrap();
        v.split('.').nth(1).is_some_and(|d| d.len() == 1)
    });
    assert!(degrees, "degrees have one decimal: {line}");
    (value("top"), value("side"), value("alpha"))
}

#[test]
fn default_render_reproduces_section_4_2() {
    let out = temp_dir("default");
    let result = aniso(&["render", "--width", "256", "--height", "256", "--out", out.to_str().unwrap()]);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let stdout = String::from_utf8(result.stdout).unwrap();
    let (top, side, alpha) = highlight(&stdout, "microfacet");
    assert!((top - side).abs() <= 2.0 && (top - alpha).abs() <= 2.0 && (side - alpha).abs() <= 2.0, "{stdout}");
    let (top, side, _) = highlight(&stdout, "ohira");
    assert!((top - side).abs() > 5.0, "Ohira's centres should part: {stdout}");
    assert_eq!(stdout.lines().filter(|l| l.starts_with("rendered 256x256 in ") && l.ends_with(" Mrays/s)")).count(), 2);
    for name in ["cylinder_microfacet.png", "cylinder_ohira.png", "cylinder_compare.png"] {
        let image = image::open(out.join(name)).expect("a PNG");
        let expected_width = if name.ends_with("compare.png") { 512 } else { 256 };
        assert_eq!((image.width(), image.height()), (expected_width, 256), "{name}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn exr_and_other_scenes() {
    let out = temp_dir("exr");
    for scene in ["record", "knob", "plate"] {
        let result = aniso(&[
            "render",
            "--scene",
            scene,
            "--model",
            "microfacet",
            "--width",
            "48",
            "--height",
            "32",
            "--exr",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
        let exr = image::open(out.join(format!("{scene}_microfacet.exr"))).expect("an EXR").to_rgb32f();
        assert_eq!(exr.dimensions(), (48, 32));
        assert!(exr.pixels().all(|p| p.0.iter().all(|v| v.is_finite() && *v >= 0.0)));
        assert_eq!(image::open(out.join(format!("{scene}_microfacet.png"))).unwrap().width(), 48);
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_input_is_a_clear_error_with_exit_code_2() {
    let blocker = temp_dir("blocker");
    std::fs::write(&blocker, b"a file, not a folder").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["render", "--scene", "teapot"], "invalid value"),
        (vec!["render", "--a", "0"], "must be finite and > 0"),
        (vec!["render", "--c", "nan"], "must be finite and > 0"),
        (vec!["render", "--r", "-1"], "must be finite and > 0"),
        (vec!["render", "--width", "0"], "image size"),
        (vec!["render", "--light", "0,0,0"], "not all zero"),
        (vec!["render", "--eye", "1,2"], "three finite numbers"),
        (vec!["render", "--fov", "200"], "--fov"),
        (vec!["render", "--threads", "0"], "--threads"),
        (vec!["render", "--out", blocker.to_str().unwrap()], "cannot create output folder"),
        (vec!["frobnicate"], "unrecognized subcommand"),
    ];
    for (args, message) in cases {
        let result = aniso(&args);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: expected `{message}` in: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    let _ = std::fs::remove_file(&blocker);
}

#[test]
fn a_bad_simd_variable_is_one_clear_error() {
    let foreign = if cfg!(target_arch = "x86_64") { "neon" } else { "avx2" };
    for value in ["bogus", foreign] {
        let result = Command::new(env!("CARGO_BIN_EXE_aniso"))
            .args(["render", "--width", "16", "--height", "16", "--out", temp_dir("simd").to_str().unwrap()])
            .env("ANISO_SIMD", value)
            .output()
            .expect("the binary runs");
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{value}: {stderr}");
        assert!(stderr.contains(&format!("ANISO_SIMD=\"{value}\"")), "{value}: {stderr}");
        assert!(stderr.contains("accepted here: auto, scalar"), "{value}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{value}: one message: {stderr}");
        assert!(!stderr.contains("panicked"), "{value}: {stderr}");
    }
}

#[test]
fn help_shows_examples() {
    let result = aniso(&["render", "--help"]);
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(result.status.success() && stdout.contains("Examples:") && stdout.contains("--scene"));
}

#[test]
fn compare_passes_equal_images_and_fails_different_ones() {
    let dir = temp_dir("compare");
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b, c) = (dir.join("a.png"), dir.join("b.png"), dir.join("c.png"));
    image::RgbImage::from_pixel(8, 8, image::Rgb([10, 20, 30])).save(&a).unwrap();
    image::RgbImage::from_fn(8, 8, |x, _| if x == 0 { image::Rgb([200, 20, 30]) } else { image::Rgb([10, 20, 30]) })
        .save(&b)
        .unwrap();
    image::RgbImage::new(4, 4).save(&c).unwrap();
    assert_eq!(aniso(&["compare", a.to_str().unwrap(), a.to_str().unwrap()]).status.code(), Some(0));
    let differ = aniso(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(differ.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&differ.stdout).contains("12.500% of pixels off"));
    // One pixel off by 190/255: within a 100% share, but beyond the largest difference.
    let lenient = ["--max-share", "1", "--max-mean", "255"];
    let one_pixel = aniso(&[&["compare", a.to_str().unwrap(), b.to_str().unwrap()][..], &lenient].concat());
    assert_eq!(one_pixel.status.code(), Some(1));
    let allowed =
        aniso(&[&["compare", a.to_str().unwrap(), b.to_str().unwrap(), "--max-diff", "190"][..], &lenient].concat());
    assert_eq!(allowed.status.code(), Some(0));
    let sizes = aniso(&["compare", a.to_str().unwrap(), c.to_str().unwrap()]);
    assert_eq!(sizes.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&sizes.stderr).contains("sizes differ"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn figures_writes_an_index_and_stays_quiet_off_a_terminal() {
    let out = temp_dir("figures");
    let result = aniso(&["figures", "--out", out.to_str().unwrap(), "--size", "32", "--path-spp", "2"]);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    // The progress bar draws only on a terminal: with stderr piped, nothing is drawn.
    assert!(result.stderr.is_empty(), "unexpected output: {}", String::from_utf8_lossy(&result.stderr));
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(stdout.starts_with("wrote 20 figures") && stdout.contains("index.html"), "{stdout}");
    assert!(out.join("index.html").exists() && out.join("explorer/index.html").exists());
    let _ = std::fs::remove_dir_all(&out);
    assert_eq!(aniso(&["figures", "--size", "4"]).status.code(), Some(2));
}

#[test]
fn explorer_writes_a_self_contained_page() {
    let out = temp_dir("explorer");
    let result = aniso(&["explorer", "--out", out.to_str().unwrap()]);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(stdout.starts_with("wrote ") && stdout.contains("3 files"), "{stdout}");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("src=\"data.js\"") && html.contains("src=\"explorer.js\""), "the page loads its scripts");
    let data = std::fs::read_to_string(out.join("data.js")).unwrap();
    // The shader and the registry travel with the page; nothing is fetched.
    assert!(data.contains("aniso_takagi_phi") && data.contains("\"takagi\"") && data.contains("\"ohira\""));
    for text in [&html, &data, &std::fs::read_to_string(out.join("explorer.js")).unwrap()] {
        assert!(!text.contains("http://") && !text.contains("https://"), "no network");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn export_prints_the_shader_uniforms_and_writes_the_smith_table() {
    let out = temp_dir("export");
    std::fs::create_dir_all(&out).unwrap();
    let exr = out.join("smith.exr");
    let args =
        ["export", "--a", "1", "--b", "4", "--c", "40", "--metal", "gold", "--smith-table", exr.to_str().unwrap()];
    let result = aniso(&args);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let json: serde_json::Value = serde_json::from_slice(&result.stdout).expect("standard output is the JSON");
    assert_eq!(json["model"], "ANISO_MODEL_TAKAGI");
    assert_eq!(json["params"], serde_json::json!([1.0, 4.0, 40.0]));
    // Z of PAPER.md, "Towards a BSDF", to its five digits.
    assert!((json["normalization"].as_f64().unwrap() - 3.1225).abs() < 1e-4, "{json}");
    let gold = aniso::Metal::Gold.conductor();
    assert_eq!(json["fresnel"]["kind"], "ANISO_FRESNEL_CONDUCTOR");
    for (field, colour) in [("first", gold.eta()), ("second", gold.k())] {
        let got: Vec<f32> =
            json["fresnel"][field].as_array().unwrap().iter().map(|v| v.as_f64().unwrap() as f32).collect();
        assert_eq!(got, colour.to_array(), "{field}");
    }
    assert_eq!((json["smith_table"]["width"].as_u64(), json["smith_table"]["height"].as_u64()), (Some(65), Some(112)));

    // The texture holds T = mu Lambda at the layout `SmithTexture` documents: row i at
    // mu = cot(theta) with float bits first_octave + i / octave_steps, column 0 along x and
    // the last along y.
    let image = image::open(&exr).expect("an EXR").to_rgb32f();
    assert_eq!(image.dimensions(), (65, 112));
    let ndf = aniso::microfacet::TakagiNdf::new(&aniso::Microfacet::new(1.0, 4.0, 40.0).unwrap());
    let table = ndf.smith_table();
    let texture = table.texture();
    for row in [0, 37, 111] {
        let log2_mu = f64::from(texture.first_octave) + row as f64 / texture.octave_steps as f64;
        let (exponent, fraction) = (log2_mu.floor(), log2_mu - log2_mu.floor());
        let mu = 2f64.powf(exponent) * (1.0 + fraction);
        let (sin, cos) = (1.0 / (1.0 + mu * mu).sqrt(), mu / (1.0 + mu * mu).sqrt());
        for (column, (x, y)) in [(0, (1.0, 0.0)), (64, (0.0, 1.0))] {
            let texel = image.get_pixel(column, row);
            let want = mu * table.lambda(aniso::glam::DVec3::new(sin * x, sin * y, cos));
            assert!(
                ((f64::from(texel[0]) - want) / want).abs() < 1e-6,
                "texel ({column}, {row}): {texel:?} against {want}"
            );
            assert!(texel[0] == texel[1] && texel[1] == texel[2]);
        }
    }

    let result = aniso(&["export", "--model", "ggx", "--alpha-u", "0.1", "--alpha-v", "0.3", "--f0", "0.9,0.8,0.7"]);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let json: serde_json::Value = serde_json::from_slice(&result.stdout).unwrap();
    assert_eq!(
        (json["model"].as_str(), json["fresnel"]["kind"].as_str()),
        (Some("ANISO_MODEL_GGX"), Some("ANISO_FRESNEL_SCHLICK"))
    );
    assert!(json.get("smith_table").is_none());
    for bad in [
        &["export", "--model", "ggx", "--smith-table", "x.exr"][..],
        &["export", "--model", "both"],
        &["export", "--a", "-1"],
    ] {
        let result = aniso(bad);
        assert_eq!(result.status.code(), Some(2), "{bad:?}");
        assert!(String::from_utf8_lossy(&result.stderr).starts_with("aniso: error: "), "{bad:?}");
    }
    assert!(!std::path::Path::new("x.exr").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn render_path_writes_tone_mapped_png_and_linear_exr_and_refuses_bad_options() {
    let out = temp_dir("path");
    let dir = out.to_str().unwrap();
    let args =
        ["render", "--integrator", "path", "--width", "24", "--height", "24", "--spp", "2", "--exr", "--out", dir];
    let result = aniso(&args);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let stdout = String::from_utf8_lossy(&result.stdout);
    let line = stdout.lines().next().unwrap_or_default();
    assert!(
        line.starts_with("rendered 24x24, 2 spp in ")
            && line.contains("Mrays/s, ")
            && line.ends_with("% of the time in Embree)"),
        "{stdout}"
    );
    for file in ["cylinder_microfacet_path.png", "cylinder_ohira_path.exr", "cylinder_path_compare.png"] {
        assert!(out.join(file).exists(), "{file} missing");
    }
    // The EXR is linear and an environment file works: render lit by the EXR just written
    // (with Takagi's paper-exact D cos sampler).
    let env = out.join("cylinder_ohira_path.exr");
    let lit = aniso(&[
        "render",
        "--integrator",
        "path",
        "--model",
        "microfacet",
        "--width",
        "16",
        "--height",
        "16",
        "--spp",
        "1",
        "--env",
        env.to_str().unwrap(),
        "--metal",
        "gold",
        "--ground",
        "off",
        "--facet-sampling",
        "distribution",
        "--energy-compensation",
        "--out",
        dir,
    ]);
    assert!(lit.status.success(), "{}", String::from_utf8_lossy(&lit.stderr));
    for bad in [
        vec!["--spp", "0"],
        vec!["--max-depth", "0"],
        vec!["--env", "/nonexistent.hdr"],
        vec!["--f0", "1.5,0.5,0.5"],
        vec!["--light-intensity", "-1"],
    ] {
        let mut args = vec!["render", "--integrator", "path", "--width", "8", "--height", "8", "--out", dir];
        args.extend(bad.iter().copied());
        let result = aniso(&args);
        assert_eq!(result.status.code(), Some(2), "{bad:?}: {}", String::from_utf8_lossy(&result.stderr));
        assert!(String::from_utf8_lossy(&result.stderr).starts_with("aniso: error: "), "{bad:?}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn fit_prints_the_fitted_parameters_the_convention_and_the_residual() {
    let output = aniso(&["fit", "--from", "ggx", "--alpha-u", "0.1", "--alpha-v", "0.3", "--to", "takagi"]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}");
    let line = stdout.lines().find(|l| l.starts_with("takagi ")).expect("the fitted model's line");
    assert!(line.contains("c=40.0000") && line.contains("c=40 fixed") && line.contains(" converged "), "{line}");
    let value = |key: &str| -> f64 {
        let rest = &line[line.find(&format!(" {key}=")).expect("key") + key.len() + 2..];
        rest.split_whitespace().next().unwrap().parse().expect("a number")
    };
    // The widths lie between the half-width match's and a third of it; the residual in (0, 1).
    let (a, b, residual) = (value("a"), value("b"), value("residual"));
    assert!(a > 0.5 && a < 2.6 && b > 1.5 && b < 7.8 && residual > 0.0 && residual < 1.0, "{line}");
    // Both other models by default, from an OpenPBR source.
    let output = aniso(&["fit", "--roughness", "0.3", "--anisotropy", "0.6"]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        stdout.lines().any(|l| l.starts_with("takagi ")) && stdout.lines().any(|l| l.starts_with("ohira ")),
        "{stdout}"
    );
    for bad in [&["fit", "--roughness", "1.5"][..], &["fit", "--from", "takagi", "--alpha-u", "0.1"][..]] {
        let output = aniso(bad);
        assert_eq!(output.status.code(), Some(2), "{bad:?}");
        assert!(String::from_utf8_lossy(&output.stderr).starts_with("aniso: error: "), "{bad:?}");
    }
}
