//! `index.html`: one static page, no external resources, that opens from disk.

use std::fmt::Write;
use std::path::Path;

use crate::{EXPLORER, Figure, FigureError, file_path};

/// The explorer's screenshot beside the index.
pub const EXPLORER_SCREENSHOT: &str = "explorer.png";

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Renders the page.
pub fn page(figures: &[Figure]) -> String {
    let mut body = String::new();
    for figure in figures {
        let id = format!("fig{}", figure.number.replace([',', ' '], ""));
        let _ = write!(
            body,
            "<figure id=\"{id}\">\n<h2>Figure {}: {}</h2>\n",
            escape(&figure.number),
            escape(&figure.title)
        );
        for file in &figure.files {
            let _ = writeln!(
                body,
                "<a href=\"{0}\"><img src=\"{0}\" width=\"{1}\" height=\"{2}\" data-width=\"{1}\" data-height=\"{2}\" alt=\"Figure {3}\"></a>",
                escape(&file.path),
                file.width,
                file.height,
                escape(&figure.number)
            );
        }
        let _ = write!(body, "<figcaption>{}</figcaption>\n</figure>\n", escape(&figure.caption));
    }
    let (explorer, screenshot) = (EXPLORER, EXPLORER_SCREENSHOT);
    // The PNG's header is enough for its size; the bytes are the crate's own.
    let (width, height) =
        image::ImageReader::with_format(std::io::Cursor::new(aniso_explorer::SCREENSHOT), image::ImageFormat::Png)
            .into_dimensions()
            .unwrap_or((0, 0));
    format!(
        "<!DOCTYPE html>
<html lang=\"en\">
<head>
<meta charset=\"utf-8\">
<title>aniso: the figures of \"A study on anisotropic reflection models\"</title>
<style>
body {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }}
figure {{ margin: 2.5em 0; }}
img {{ max-width: 100%; height: auto; margin: 0.3em 0.3em 0 0; border: 1px solid #ccc; }}
figcaption {{ font-size: 0.92em; line-height: 1.4; }}
</style>
</head>
<body>
<h1>The figures of Takagi et al., <i>A study on anisotropic reflection models</i>, regenerated</h1>
<p>Every figure made again by <code>aniso figures</code> with the paper's parameters. The paper's own pictures do not survive;
their captions do. Angles theta are in the paper's coordinates: origin at the cylinder's top centre, y the axis, theta from x towards z.</p>
<p><a id=\"explorer\" href=\"{explorer}/index.html\">The explorer</a>: the cylinder and the knob under each model in the browser
(WebGL2, shaded by <code>aniso.glsl</code>), with a slider per parameter, the light and the eye as drags, the lobe and the highlight centres.<br>
<a href=\"{explorer}/index.html\"><img src=\"{screenshot}\" width=\"{width}\" height=\"{height}\" alt=\"The explorer\"></a></p>
{body}<script>
// For automated checks: how many images decoded (naturalWidth > 0).
window.addEventListener('load', function () {{
  var images = Array.prototype.slice.call(document.images);
  var loaded = images.filter(function (i) {{ return i.complete && i.naturalWidth > 0; }}).length;
  document.body.setAttribute('data-images-loaded', loaded + '/' + images.length);
}});
</script>
</body>
</html>
"
    )
}

/// Writes `index.html` into `out`.
pub fn write(out: &Path, figures: &[Figure]) -> Result<(), FigureError> {
    let path = file_path(out, "index.html");
    std::fs::write(&path, page(figures)).map_err(|source| FigureError::Io { path: path.display().to_string(), source })
}
