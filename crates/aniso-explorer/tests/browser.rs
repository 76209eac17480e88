//! The explorer in a real browser: headless Chromium driven through the DevTools protocol over
//! `--remote-debugging-pipe` (a small client here, no browser download). The page must load
//! without an exception or a console error, have a slider for every parameter of every model
//! with local shading or a BSDF, measure Takagi's highlight centres on the cylinder and the knob
//! at the closed form's `alpha` (section 4.2, eq. 18 and eq. 22: whatever `a` and `b`), and a
//! mouse drag on a slider must change the rendered image. The toggle to the BSDF form must
//! change it too, with Takagi's centres still at `alpha`, and the BSDF's normalizations that the page interpolates from its tables must
//! agree with the library's, computed afresh, within [`BSDF_CONSTANT_ERROR`].
//!
//! Needs Chromium (`make setup` installs it); WebGL2 runs on SwiftShader there.

use std::io::{BufRead, BufReader, Write};
use std::os::fd::AsRawFd;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

use aniso::shader::ShaderBsdf;
use aniso::{Bsdf, MODELS, Metal};
use aniso_render::{Light, description};
use base64::Engine;
use serde_json::{Value, json};

/// The largest relative error of the page's interpolated BSDF constants (Takagi's `Z` and
/// approximate-Lambda roughness, Ohira's `Z_psi`) against the library's.
const BSDF_CONSTANT_ERROR: f64 = 2e-3;

/// Longest wait for one answer of the browser.
const TIMEOUT: Duration = Duration::from_secs(60);

/// A browser under the DevTools protocol: messages are JSON, each ended by a NUL byte, written
/// to the browser's fd 3 and read from its fd 4.
struct Browser {
    child: Child,
    commands: std::io::PipeWriter,
    messages: Receiver<Value>,
    next_id: u64,
    session: Option<String>,
    /// Every event received so far.
    events: Vec<Value>,
}

impl Browser {
    fn launch(profile: &Path) -> Browser {
        let (browser_reads, commands) = std::io::pipe().expect("a pipe");
        let (replies, browser_writes) = std::io::pipe().expect("a pipe");
        let (read_fd, write_fd) = (browser_reads.as_raw_fd(), browser_writes.as_raw_fd());
        let mut command = Command::new("chromium");
        command
            .args(["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking"])
            .args([
                "--disable-component-update",
                "--disable-sync",
                "--enable-unsafe-swiftshader",
                "--remote-debugging-pipe",
            ])
            .arg(format!("--user-data-dir={}", profile.display()))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        // SAFETY: between fork and exec only async-signal-safe calls (fcntl, dup2) on fds this
        // process owns: first above 10, so that neither lands on the other's target, then onto 3
        // and 4 without close-on-exec.
        unsafe {
            command.pre_exec(move || {
                let read_high = libc::fcntl(read_fd, libc::F_DUPFD, 10);
                let write_high = libc::fcntl(write_fd, libc::F_DUPFD, 10);
                if read_high < 0 || write_high < 0 || libc::dup2(read_high, 3) < 0 || libc::dup2(write_high, 4) < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            })
        };
        let child = command.spawn().expect("chromium runs (`make setup` installs Debian's chromium)");
        drop((browser_reads, browser_writes));
        let (sender, messages) = channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(replies);
            loop {
                let mut message = Vec::new();
                match reader.read_until(0, &mut message) {
                    Ok(0) | Err(_) => return,
                    Ok(_) => {
                        message.pop();
                        let Ok(value) = serde_json::from_slice::<Value>(&message) else { continue };
                        if sender.send(value).is_err() {
                            return;
                        }
                    }
                }
            }
        });
        Browser { child, commands, messages, next_id: 0, session: None, events: Vec::new() }
    }

    /// Sends `method` (to the attached page, once there is one) and waits for its result.
    fn call(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({ "id": id, "method": method, "params": params });
        if let Some(session) = &self.session {
            message["sessionId"] = json!(session);
        }
        let mut bytes = serde_json::to_vec(&message).unwrap();
        bytes.push(0);
        self.commands.write_all(&bytes).expect("the browser reads its commands");
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.messages.recv_timeout(left) {
                Ok(reply) if reply["id"] == json!(id) => {
                    assert!(reply.get("error").is_none(), "{method}: {}", reply["error"]);
                    return reply["result"].clone();
                }
                Ok(event) => self.events.push(event),
                Err(RecvTimeoutError::Timeout) => panic!("{method}: no answer within {TIMEOUT:?}"),
                Err(RecvTimeoutError::Disconnected) => panic!("{method}: the browser quit"),
            }
        }
    }

    /// The value of a JavaScript expression in the page (promises awaited).
    fn evaluate(&mut self, expression: &str) -> Value {
        let result = self
            .call("Runtime.evaluate", json!({ "expression": expression, "returnByValue": true, "awaitPromise": true }));
        assert!(result.get("exceptionDetails").is_none(), "{expression}: {}", result["exceptionDetails"]);
        result["result"]["value"].clone()
    }

    /// The page's exceptions, console errors and error log entries so far.
    fn errors(&self) -> Vec<String> {
        self.events
            .iter()
            .filter_map(|event| {
                let params = &event["params"];
                match event["method"].as_str()? {
                    "Runtime.exceptionThrown" => Some(params["exceptionDetails"].to_string()),
                    "Runtime.consoleAPICalled" if matches!(params["type"].as_str(), Some("error" | "assert")) => {
                        Some(params["args"].to_string())
                    }
                    "Log.entryAdded" if params["entry"]["level"] == "error" => Some(params["entry"].to_string()),
                    _ => None,
                }
            })
            .collect()
    }

    fn mouse(&mut self, kind: &str, x: f64, y: f64, buttons: u32) {
        let button = if kind == "mouseMoved" && buttons == 0 { "none" } else { "left" };
        self.call(
            "Input.dispatchMouseEvent",
            json!({ "type": kind, "x": x, "y": y, "button": button, "buttons": buttons, "clickCount": 1 }),
        );
    }

    /// A PNG of the page's region `rect` (`{x, y, width, height}` in CSS pixels).
    fn screenshot(&mut self, rect: &Value) -> image::RgbaImage {
        let clip =
            json!({ "x": rect["x"], "y": rect["y"], "width": rect["width"], "height": rect["height"], "scale": 1 });
        let result = self.call("Page.captureScreenshot", json!({ "format": "png", "clip": clip }));
        let bytes = base64::engine::general_purpose::STANDARD.decode(result["data"].as_str().unwrap()).unwrap();
        image::load_from_memory(&bytes).expect("a PNG").to_rgba8()
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn out_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("explorer-check")
}

/// `alpha` of eq. 18 and eq. 22 for the default scene's distant light and eye, in degrees in
/// `[0, 360)`: `tan(alpha) = h_z / h_x`, `H = L/|L| + E/|E|` (in `f64`, here).
fn closed_form_alpha() -> f64 {
    let settings = description::default_scene().settings;
    let Light::Directional(light) = settings.light else { panic!("the default scene has a distant light") };
    let unit = |v: aniso::glam::Vec3| v.as_dvec3().normalize();
    let h = unit(light) + unit(settings.camera.direction);
    h.z.atan2(h.x).to_degrees().rem_euclid(360.0)
}

fn angle_between(a: f64, b: f64) -> f64 {
    ((a - b + 540.0).rem_euclid(360.0) - 180.0).abs()
}

/// The highlight rows of Takagi's model: top and side within `tolerance` degrees of `alpha`.
fn assert_takagi_centres_at_alpha(rows: &Value, alpha: f64, what: &str) {
    let takagi: Vec<&Value> = rows.as_array().unwrap().iter().filter(|row| row["model"] == "takagi").collect();
    assert_eq!(takagi.len(), 2, "{what}: takagi on the cylinder and the knob: {rows}");
    for row in takagi {
        let page_alpha = row["alpha"].as_f64().unwrap();
        assert!(
            angle_between(page_alpha, alpha) < 1e-3,
            "{what}: the page's alpha {page_alpha}, the closed form {alpha}"
        );
        for face in ["top", "side"] {
            let centre =
                row[face].as_f64().unwrap_or_else(|| panic!("{what}: {} has no {face} highlight", row["scene"]));
            assert!(
                angle_between(centre, alpha) <= 1.5,
                "{what}: {} {face} centre {centre:.2}°, alpha {alpha:.2}°",
                row["scene"]
            );
        }
    }
}

/// Parameter sets spread over a model's sliders (log scale), off the tables' grid: the
/// additive recurrence of the plastic number (R3), `count` points.
fn spread_parameters(model: &aniso::ModelInfo, count: usize) -> Vec<Vec<f32>> {
    const STEPS: [f64; 3] = [0.819_172_513_396_164, 0.671_043_606_703_789, 0.549_700_477_901_970];
    (0..count)
        .map(|k| {
            model
                .parameters
                .iter()
                .zip(STEPS)
                .map(|(p, step)| {
                    let (lo, hi) = (p.typical.0.min(p.default), p.typical.1.max(p.default));
                    let u = (0.5 + step * (k + 1) as f64).fract();
                    (f64::from(lo) * (f64::from(hi) / f64::from(lo)).powf(u)) as f32
                })
                .collect()
        })
        .collect()
}

/// The largest relative error, per model with tabulated constants, of the page's BSDF
/// constants against `ShaderBsdf` of the library's `Bsdf` at 16 parameter sets.
fn bsdf_constant_errors(browser: &mut Browser) -> Vec<(&'static str, f64)> {
    let relative = |page: f64, library: f32| (page - f64::from(library)).abs() / f64::from(library).abs();
    MODELS
        .iter()
        .filter(|m| m.forms.bsdf && m.kind != aniso::ModelKind::Ggx)
        .map(|model| {
            let mut largest: f64 = 0.0;
            for params in spread_parameters(model, 16) {
                let specular = model.kind.with_parameters(&params).expect("typical parameters are valid");
                let library = ShaderBsdf::new(&Bsdf::metal(specular, Metal::Aluminium));
                let page = browser.evaluate(&format!("anisoExplorer.bsdfConstants('{}', {params:?})", model.name));
                let number = |v: &Value| v.as_f64().unwrap_or_else(|| panic!("{}: {page}", model.name));
                let mut errors = vec![relative(number(&page["normalization"]), library.normalization)];
                if model.kind == aniso::ModelKind::Takagi {
                    for axis in 0..2 {
                        errors.push(relative(number(&page["lambdaAlpha"][axis]), library.lambda_alpha[axis]));
                    }
                }
                largest = errors.into_iter().fold(largest, f64::max);
            }
            (model.name, largest)
        })
        .collect()
}

/// Pixels that differ by more than 8 in a channel, and the total.
fn changed_pixels(before: &image::RgbaImage, after: &image::RgbaImage) -> (usize, usize) {
    assert_eq!(before.dimensions(), after.dimensions());
    let changed = before
        .pixels()
        .zip(after.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(&a, b)| a.abs_diff(b) > 8))
        .count();
    (changed, (before.width() * before.height()) as usize)
}

fn wait_for_ready(browser: &mut Browser) {
    let start = Instant::now();
    while browser.evaluate("document.body !== null && document.body.dataset.ready === '1'") != json!(true) {
        let errors = browser.errors();
        assert!(errors.is_empty(), "the page failed while loading: {errors:?}");
        assert!(start.elapsed() < TIMEOUT, "the page was not ready within {TIMEOUT:?}");
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Waits for two animation frames and the highlight measurement that follows a change.
fn settle(browser: &mut Browser) {
    browser.evaluate(
        "new Promise(done => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(done, 400))))",
    );
}

#[test]
fn explorer_loads_measures_the_highlights_at_alpha_and_answers_a_slider() {
    let out = out_dir();
    let _ = std::fs::remove_dir_all(&out);
    let written = aniso_explorer::write(&out).expect("the page is written");
    assert_eq!(written.files, ["index.html", "explorer.js", "data.js"]);
    let url = format!("file://{}", out.join("index.html").display());
    let started = Instant::now();
    let mut browser = Browser::launch(&out.join("profile"));
    let target = browser.call("Target.createTarget", json!({ "url": "about:blank" }));
    let attached = browser.call("Target.attachToTarget", json!({ "targetId": target["targetId"], "flatten": true }));
    browser.session = Some(attached["sessionId"].as_str().unwrap().to_owned());
    for domain in ["Runtime.enable", "Log.enable", "Page.enable"] {
        browser.call(domain, json!({}));
    }
    browser.call(
        "Emulation.setDeviceMetricsOverride",
        json!({ "width": 1560, "height": 1100, "deviceScaleFactor": 1, "mobile": false }),
    );
    browser.call("Page.navigate", json!({ "url": url }));
    wait_for_ready(&mut browser);

    // A slider for every parameter of every model with local shading or a BSDF, from the registry.
    for model in MODELS.iter().filter(|m| m.forms.local_shading || m.forms.bsdf) {
        for parameter in model.parameters {
            let id = format!("{}-{}", model.name, parameter.name);
            assert_eq!(browser.evaluate(&format!("document.getElementById('{id}') !== null")), json!(true), "{id}");
        }
    }
    let alpha = closed_form_alpha();
    let highlights = browser.evaluate("anisoExplorer.highlights");
    assert_takagi_centres_at_alpha(&highlights, alpha, "default parameters");
    // Ohira's model puts the top's centre elsewhere (section 4.2, eq. 24; figure 10a).
    let ohira_top = highlights
        .as_array()
        .unwrap()
        .iter()
        .find(|row| row["model"] == "ohira" && row["scene"] == "cylinder")
        .and_then(|row| row["top"].as_f64());
    assert!(ohira_top.is_some_and(|top| angle_between(top, alpha) > 5.0), "Ohira's top centre {ohira_top:?}");
    let milliseconds = browser.evaluate("anisoExplorer.frameMilliseconds");
    let renderer = browser.evaluate("anisoExplorer.renderer");
    println!("explorer: ms per frame at 1024 x 768 {milliseconds} on {renderer}; highlights {highlights}");
    for (model, error) in bsdf_constant_errors(&mut browser) {
        println!("explorer: {model}'s BSDF constants within {error:.2e} of the library's");
        assert!(error <= BSDF_CONSTANT_ERROR, "{model}: the page's BSDF constants are {error:.2e} off");
    }

    // Drag the thumb of Takagi's b slider to the right with the mouse.
    let renders = browser.evaluate("(r => ({x: r.x, y: r.y, width: r.width, height: r.height}))(document.getElementById('renders').getBoundingClientRect())");
    let before = browser.screenshot(&renders);
    let slider = browser.evaluate(
        "(s => { const r = s.getBoundingClientRect(); return {x: r.x, y: r.y, width: r.width, height: r.height, \
         value: Number(s.value), max: Number(s.max)}; })(document.getElementById('takagi-b'))",
    );
    let field = |name: &str| slider[name].as_f64().unwrap();
    // The thumb sits at value / max of the track (a 16 px thumb inset by half its width).
    let x = field("x") + 8.0 + (field("width") - 16.0) * field("value") / field("max");
    let y = field("y") + field("height") / 2.0;
    browser.mouse("mouseMoved", x, y, 0);
    browser.mouse("mousePressed", x, y, 1);
    for step in 1..=3 {
        browser.mouse("mouseMoved", x + 15.0 * f64::from(step), y, 1);
    }
    browser.mouse("mouseReleased", x + 45.0, y, 0);
    settle(&mut browser);
    let b = browser.evaluate("anisoExplorer.state.params.takagi[1]").as_f64().unwrap();
    assert!(b > 4.5, "the drag moved b from 4 to {b}");
    let after = browser.screenshot(&renders);
    let (changed, total) = changed_pixels(&before, &after);
    assert!(changed * 200 > total, "the image changed in {changed} of {total} pixels");
    before.save(out.join("before.png")).unwrap();
    after.save(out.join("after.png")).unwrap();
    assert_takagi_centres_at_alpha(&browser.evaluate("anisoExplorer.highlights"), alpha, &format!("b = {b:.2}"));

    // The shading control to the BSDF form: a row per model with a BSDF, each conductor lit.
    browser.evaluate(
        "(s => { s.value = 'bsdf'; s.dispatchEvent(new Event('change')); })(document.getElementById('shading'))",
    );
    settle(&mut browser);
    assert_eq!(browser.evaluate("anisoExplorer.state.shading"), json!("bsdf"));
    let bsdf = browser.screenshot(&renders);
    let (changed_by_bsdf, _) = changed_pixels(&after, &bsdf);
    assert!(changed_by_bsdf * 200 > total, "the BSDF toggle changed {changed_by_bsdf} of {total} pixels");
    bsdf.save(out.join("bsdf.png")).unwrap();
    let bsdf_highlights = browser.evaluate("anisoExplorer.highlights");
    let rows = bsdf_highlights.as_array().unwrap();
    for model in MODELS.iter().filter(|m| m.forms.bsdf) {
        for scene in ["cylinder", "knob"] {
            let row = rows.iter().find(|r| r["model"] == model.name && r["scene"] == scene);
            assert!(
                row.is_some_and(|r| r["side"].is_number()),
                "the BSDF of {} lights the side of the {scene}: {bsdf_highlights}",
                model.name
            );
        }
    }
    // D peaks where h = n, as eq. 9 does: the BSDF's centres sit at alpha too.
    assert_takagi_centres_at_alpha(&bsdf_highlights, alpha, "the BSDF");
    println!("explorer: BSDF highlights {bsdf_highlights}");

    let errors = browser.errors();
    assert!(errors.is_empty(), "console errors or exceptions: {errors:?}");
    println!(
        "explorer: b 4 -> {b:.2} changed {changed} of {total} pixels, the BSDF toggle {changed_by_bsdf}; the test took {:.1} s",
        started.elapsed().as_secs_f64()
    );
    let _ = browser.call("Browser.close", json!({}));
}
