//! The `scene_file` harness.

/// The scene-file parser on arbitrary text.
pub fn scene_file(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(file) = aniso_render::description::parse(&text) {
        assert!(file.settings.width >= 1 && file.settings.height >= 1);
    }
}
