//! Output format selection, font registration and atomic file writing.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, DrawingAreaErrorKind, IntoDrawingArea};
use plotters::prelude::{BitMapBackend, DrawingBackend, SVGBackend};
use plotters::style::FontStyle;

use crate::PlotError;

/// The family name under which the embedded font is registered.
pub(crate) const FONT: &str = "sans-serif";

/// Allowed extensions, as shown in error messages.
const ALLOWED: &str = ".png, .svg";

/// Output file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    Png,
    Svg,
}

impl Format {
    fn extension(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Svg => "svg",
        }
    }
}

/// The output format for `path`, from its (case-insensitive) extension.
pub(crate) fn format_of(path: &Path) -> Result<Format, PlotError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        _ => Err(PlotError::UnsupportedFormat {
            path: path.to_path_buf(),
            allowed: ALLOWED,
        }),
    }
}

/// Registers the embedded DejaVu Sans font with plotters, once per process.
fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let fonts = [
                (FontStyle::Normal, dejavu::sans::regular()),
                (FontStyle::Bold, dejavu::sans::bold()),
                (FontStyle::Oblique, dejavu::sans::oblique()),
                (FontStyle::Italic, dejavu::sans::oblique()),
            ];
            for (style, bytes) in fonts {
                plotters::style::register_font(FONT, style, bytes).map_err(|_| {
                    format!(
                        "the embedded DejaVu Sans font ({}) is invalid",
                        style.as_str()
                    )
                })?;
            }
            Ok(())
        })
        .clone()
}

/// Converts a plotters drawing error to a message.
pub(crate) fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> String {
    e.to_string()
}

/// Something that can draw itself onto any plotters backend.
pub(crate) trait Figure {
    /// Pixel size of the canvas.
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure onto `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Draws `figure` into a temporary file next to `path` (`tempfile`, a hidden
/// `.STEM.tmp-XXXXXX.EXT`, the same naming as the simulation's outputs) and renames it over
/// `path` on success (`NamedTempFile::persist`). On failure the temporary file is dropped,
/// which removes it.
pub(crate) fn write_atomically<F: Figure>(
    path: &Path,
    format: Format,
    figure: &F,
) -> Result<(), PlotError> {
    let draw_error = |reason: String| PlotError::Draw {
        path: path.to_path_buf(),
        reason,
    };
    let io_error = |source: std::io::Error| PlotError::Io {
        path: path.to_path_buf(),
        source,
    };
    ensure_font().map_err(draw_error)?;
    let tmp = temp_file(path, format).map_err(io_error)?;
    // The backend is dropped inside `draw_to`, so nothing writes to `tmp` after it returns.
    draw_to(tmp.path(), format, figure).map_err(draw_error)?;
    tmp.persist(path).map_err(|e| io_error(e.error))?;
    Ok(())
}

fn draw_to<F: Figure>(tmp: &Path, format: Format, figure: &F) -> Result<(), String> {
    let size = figure.size();
    match format {
        Format::Png => {
            let root = BitMapBackend::new(tmp, size).into_drawing_area();
            figure.draw(&root)?;
            root.present().map_err(draw_err)
        }
        Format::Svg => {
            let root = SVGBackend::new(tmp, size).into_drawing_area();
            figure.draw(&root)?;
            root.present().map_err(draw_err)
        }
    }
}

/// A new empty `DIR/.STEM.tmp-XXXXXX.EXT` for target `DIR/STEM.EXT`.
fn temp_file(path: &Path, format: Format) -> std::io::Result<tempfile::NamedTempFile> {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let prefix = format!(".{stem}.tmp-");
    let suffix = format!(".{}", format.extension());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(&suffix).rand_bytes(6);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    builder.tempfile_in(dir)
}

/// Checks that a range is finite and increasing.
pub(crate) fn check_range(
    path: &Path,
    series: &str,
    axis: &str,
    (lo, hi): (f64, f64),
) -> Result<(), PlotError> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(invalid(
            path,
            series,
            format!("{axis} range ({lo}, {hi}) is not finite"),
        ));
    }
    if lo >= hi {
        return Err(invalid(
            path,
            series,
            format!("{axis} range ({lo}, {hi}) is empty or inverted"),
        ));
    }
    Ok(())
}

/// Builds a [`PlotError::InvalidData`].
pub(crate) fn invalid(path: &Path, series: &str, reason: String) -> PlotError {
    PlotError::InvalidData {
        path: path.to_path_buf(),
        series: series.to_owned(),
        reason,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_from_extension() {
        assert_eq!(format_of(Path::new("a/b.png")).ok(), Some(Format::Png));
        assert_eq!(format_of(Path::new("b.SVG")).ok(), Some(Format::Svg));
        assert!(format_of(Path::new("b.pdf")).is_err());
        assert!(format_of(Path::new("png")).is_err());
    }

    #[test]
    fn temp_file_is_hidden_sibling() {
        #![allow(clippy::unwrap_used)]
        let d = tempfile::tempdir().unwrap();
        let t = temp_file(&d.path().join("fig.png"), Format::Png).unwrap();
        assert_eq!(t.path().parent(), Some(d.path()));
        let name = t.path().file_name().unwrap().to_string_lossy().into_owned();
        assert!(name.starts_with(".fig.tmp-"), "{name}");
        assert!(name.ends_with(".png"), "{name}");
    }
}
