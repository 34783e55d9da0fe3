//! Heat-map panels with colour bars.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontTransform;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::colormap::ColorScale;
use crate::output::{FONT, Figure, check_range, draw_err, format_of, invalid, write_atomically};
use crate::ticks::TickedAxis;
use crate::{Heatmap, HeatmapFigure, PlotError};

/// Canvas width per panel, px.
const PANEL_W: u32 = 600;
/// Canvas height, px.
const FIG_H: u32 = 520;
/// Width of the colour-bar strip at the right of each panel, px.
const BAR_STRIP_W: i32 = 112;
/// Width of the colour bar itself, px.
const BAR_W: i32 = 22;
/// Number of colour steps drawn in a colour bar.
const BAR_STEPS: usize = 128;

/// Draws the panels of `figure` side by side, each a heat map with labelled
/// axes, a title and a colour bar, and writes it to `path` (`.png` or
/// `.svg`).
///
/// Cells are coloured with a blue-white-red map symmetric about zero when
/// the panel's data have both signs, otherwise with a sequential map over
/// the data range. Each panel has its own colour scale. The PNG is 600 px
/// wide per panel and 520 px high.
///
/// # Errors
///
/// [`PlotError::UnsupportedFormat`] for other extensions,
/// [`PlotError::InvalidData`] for no panels, empty or ragged value grids,
/// non-finite values or bad ranges, [`PlotError::Draw`] /
/// [`PlotError::Io`] if rendering or writing fails. No file is left behind
/// on error.
pub fn heatmaps(path: &Path, figure: &HeatmapFigure) -> Result<(), PlotError> {
    let format = format_of(path)?;
    let panels = validate(path, figure)?;
    write_atomically(path, format, &HeatmapDrawing { figure, panels })
}

/// A validated panel with its colour scale.
struct Panel<'a> {
    map: &'a Heatmap,
    scale: ColorScale,
}

struct HeatmapDrawing<'a> {
    figure: &'a HeatmapFigure,
    panels: Vec<Panel<'a>>,
}

fn panel_name(i: usize, map: &Heatmap) -> String {
    if map.title.is_empty() {
        format!("panel {i}")
    } else {
        format!("panel {i} ({:?})", map.title)
    }
}

fn validate<'a>(path: &Path, figure: &'a HeatmapFigure) -> Result<Vec<Panel<'a>>, PlotError> {
    if figure.panels.is_empty() {
        return Err(invalid(path, "figure", "has no panels".to_owned()));
    }
    let mut panels = Vec::with_capacity(figure.panels.len());
    for (i, map) in figure.panels.iter().enumerate() {
        let name = panel_name(i, map);
        check_range(path, &name, "x", map.x_range)?;
        check_range(path, &name, "y", map.y_range)?;
        let cols = map.values.first().map_or(0, Vec::len);
        if cols == 0 {
            return Err(invalid(path, &name, "has no values".to_owned()));
        }
        let mut min = f64::INFINITY;
        let mut max = f64::NEG_INFINITY;
        for (r, row) in map.values.iter().enumerate() {
            if row.len() != cols {
                return Err(invalid(
                    path,
                    &name,
                    format!("row {r} has {} values, row 0 has {cols}", row.len()),
                ));
            }
            for (c, &v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(invalid(
                        path,
                        &name,
                        format!("value at row {r}, column {c} is {v}"),
                    ));
                }
                min = min.min(v);
                max = max.max(v);
            }
        }
        panels.push(Panel {
            map,
            scale: ColorScale::for_data(min, max),
        });
    }
    Ok(panels)
}

impl Figure for HeatmapDrawing<'_> {
    fn size(&self) -> (u32, u32) {
        let n = u32::try_from(self.panels.len()).unwrap_or(u32::MAX);
        (PANEL_W.saturating_mul(n), FIG_H)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(draw_err)?;
        let body = if self.figure.title.is_empty() {
            root.clone()
        } else {
            root.titled(&self.figure.title, (FONT, 24, FontStyle::Bold))
                .map_err(draw_err)?
        };
        let areas = body.split_evenly((1, self.panels.len()));
        for (area, panel) in areas.iter().zip(&self.panels) {
            draw_panel(area, panel)?;
        }
        Ok(())
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel<'_>,
) -> Result<(), String> {
    let map = panel.map;
    let (x0, x1) = map.x_range;
    let (y0, y1) = map.y_range;
    let width = i32::try_from(area.dim_in_pixel().0).unwrap_or(i32::MAX);
    let (main, strip) = area.split_horizontally(width - BAR_STRIP_W);

    let mut chart = ChartBuilder::on(&main)
        .caption(&map.title, (FONT, 18))
        .margin_top(8)
        .margin_left(10)
        .margin_right(6)
        .margin_bottom(8)
        .x_label_area_size(52)
        .y_label_area_size(62)
        .build_cartesian_2d(TickedAxis::new(x0, x1, 8), TickedAxis::new(y0, y1, 8))
        .map_err(draw_err)?;

    let ny = map.values.len();
    let nx = map.values.first().map_or(0, Vec::len);
    let dx = (x1 - x0) / nx as f64;
    let dy = (y1 - y0) / ny as f64;
    let cells = map.values.iter().enumerate().flat_map(|(r, row)| {
        row.iter().enumerate().map(move |(c, &v)| {
            let xa = x0 + dx * c as f64;
            let ya = y0 + dy * r as f64;
            // The last cell ends exactly at the range end, so rounding
            // cannot leave a gap at the edge.
            let xb = if c + 1 == nx { x1 } else { xa + dx };
            let yb = if r + 1 == ny { y1 } else { ya + dy };
            Rectangle::new([(xa, ya), (xb, yb)], panel.scale.color(v).filled())
        })
    });
    chart.draw_series(cells).map_err(draw_err)?;

    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&map.x_label)
        .y_desc(&map.y_label)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .set_all_tick_mark_size(5)
        .draw()
        .map_err(draw_err)?;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(x0, y0), (x1, y1)],
            BLACK.stroke_width(1),
        )))
        .map_err(draw_err)?;

    draw_colorbar(&strip, chart.plotting_area().get_pixel_range().1, panel)
}

/// Draws the colour bar into `strip`, vertically aligned with the panel's
/// plotting area whose absolute pixel rows are `plot_rows`.
fn draw_colorbar<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    plot_rows: std::ops::Range<i32>,
    panel: &Panel<'_>,
) -> Result<(), String> {
    let scale = panel.scale;
    let strip_rows = strip.get_pixel_range().1;
    let top = (plot_rows.start - strip_rows.start).max(0);
    let bottom = (strip_rows.end - plot_rows.end).max(0);
    let left = 6;
    let right = 2;
    let label_w = BAR_STRIP_W - left - right - BAR_W;

    let mut bar = ChartBuilder::on(strip)
        .margin_top(top)
        .margin_bottom(bottom)
        .margin_left(left)
        .margin_right(right)
        .right_y_label_area_size(label_w)
        .build_cartesian_2d(0.0..1.0, TickedAxis::new(scale.lo, scale.hi, 8))
        .map_err(draw_err)?;

    let step = (scale.hi - scale.lo) / BAR_STEPS as f64;
    let steps = (0..BAR_STEPS).map(|i| {
        let a = scale.lo + step * i as f64;
        let b = if i + 1 == BAR_STEPS {
            scale.hi
        } else {
            a + step
        };
        Rectangle::new([(0.0, a), (1.0, b)], scale.color(0.5 * (a + b)).filled())
    });
    bar.draw_series(steps).map_err(draw_err)?;

    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .set_all_tick_mark_size(4)
        .draw()
        .map_err(draw_err)?;
    bar.draw_series(std::iter::once(Rectangle::new(
        [(0.0, scale.lo), (1.0, scale.hi)],
        BLACK.stroke_width(1),
    )))
    .map_err(draw_err)?;

    // The label reads upwards like the panel's y label; drawn by hand because
    // plotters puts right-hand axis descriptions partly outside the area.
    let strip_w = i32::try_from(strip.dim_in_pixel().0).unwrap_or(i32::MAX);
    let style = TextStyle::from((FONT, 15).into_font())
        .transform(FontTransform::Rotate270)
        .pos(Pos::new(HPos::Center, VPos::Top));
    let centre = (plot_rows.start + plot_rows.end) / 2 - strip_rows.start;
    strip
        .draw_text(&panel.map.colorbar_label, &style, (strip_w - 20, centre))
        .map_err(draw_err)?;
    Ok(())
}
