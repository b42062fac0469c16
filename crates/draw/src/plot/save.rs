//! Writing a figure to disk: the embedded font, and the PNG and SVG files, each written
//! atomically through [`crate::atomic`].

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{Context, Result, ensure};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::atomic;

const SIZE: (u32, u32) = (1000, 700);
/// The embedded font's name; SVG viewers without it fall back to any sans-serif.
pub(crate) const FONT: &str = "DejaVu Sans, sans-serif";

/// A plotters backend whose errors can become `anyhow` errors.
pub(super) trait Backend: DrawingBackend<ErrorType: 'static> {}

impl<DB: DrawingBackend<ErrorType: 'static>> Backend for DB {}

/// A figure that can be drawn on any backend; [`save`] draws it twice, as SVG and as PNG.
pub(super) trait Figure {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

pub(super) fn save(dir: &Path, stem: &str, figure: &impl Figure) -> Result<()> {
    register_embedded_font()?;

    let svg_path = dir.join(format!("{stem}.svg"));
    let mut svg = String::new();
    let render = |svg: &mut String| -> Result<()> {
        let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root)?;
        Ok(root.present()?)
    };
    render(&mut svg).with_context(|| format!("cannot draw {}", svg_path.display()))?;
    atomic::write_bytes_atomic(&svg_path, svg.as_bytes())?;

    // plotters encodes a PNG only into a file it opens itself, picking the format from the
    // extension; the temporary path keeps it.
    atomic::write_atomic_via_path(&dir.join(format!("{stem}.png")), |tmp| {
        let root = BitMapBackend::new(tmp, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root)?;
        root.present()?;
        Ok(())
    })
}

pub(crate) fn register_embedded_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        let bytes = include_bytes!("../../assets/DejaVuSans.ttf");
        register_font(FONT, FontStyle::Normal, bytes).is_ok()
    });
    ensure!(ok, "the embedded font DejaVuSans.ttf could not be loaded");
    Ok(())
}
