//! Line plots with measured points and error bars.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::output::{FONT, Figure, check_range, draw_err, format_of, invalid, write_atomically};
use crate::ticks::{format_tick, padded};
use crate::{LinePlot, PlotError};

/// Canvas size, px.
const SIZE: (u32, u32) = (900, 600);
/// Fraction of the data span added on each side of automatic ranges.
const MARGIN: f64 = 0.05;
/// Half side of a marker square, px.
const SQUARE: i32 = 4;
/// Half width of an error-bar cap, px.
const CAP: i32 = 5;

/// Tableau 10 colours; series beyond ten use plotters' 99-colour palette.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn series_color(i: usize) -> RGBColor {
    match PALETTE.get(i) {
        Some(c) => *c,
        None => {
            let (r, g, b) = Palette99::pick(i).rgb();
            RGBColor(r, g, b)
        }
    }
}

/// Draws `figure` as a line plot and writes it to `path` (`.png` or
/// `.svg`): each line in its own colour, each marker set as filled squares
/// with vertical error bars (the marker sets continue the colour sequence
/// after the lines), a legend of all named series in the emptiest corner,
/// labelled axes with ticks and a light grid. Missing axis ranges fit all
/// points (including error bars) with a 5 % margin; with a given range,
/// lines are clipped to it and points outside it are left out. The PNG is
/// 900 x 600 px.
///
/// # Errors
///
/// [`PlotError::UnsupportedFormat`] for other extensions,
/// [`PlotError::InvalidData`] if there is no series at all, a series has
/// no points, a value is non-finite, an error half-width is negative or a
/// given range is empty; [`PlotError::Draw`] / [`PlotError::Io`] if
/// rendering or writing fails. No file is left behind on error.
pub fn line_plot(path: &Path, figure: &LinePlot) -> Result<(), PlotError> {
    let format = format_of(path)?;
    let (x_range, y_range) = validate(path, figure)?;
    write_atomically(
        path,
        format,
        &LineDrawing {
            figure,
            x_range,
            y_range,
        },
    )
}

fn series_name(kind: &str, i: usize, name: &str) -> String {
    if name.is_empty() {
        format!("{kind} {i}")
    } else {
        format!("{kind} {i} ({name:?})")
    }
}

/// Horizontal and vertical axis ranges.
type Ranges = ((f64, f64), (f64, f64));

/// Validates the data and returns the axis ranges to use.
fn validate(path: &Path, figure: &LinePlot) -> Result<Ranges, PlotError> {
    if figure.lines.is_empty() && figure.markers.is_empty() {
        return Err(invalid(
            path,
            "figure",
            "has no lines and no markers".to_owned(),
        ));
    }
    let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
    let mut include = |x: f64, y_lo: f64, y_hi: f64| {
        xs = (xs.0.min(x), xs.1.max(x));
        ys = (ys.0.min(y_lo), ys.1.max(y_hi));
    };
    for (i, line) in figure.lines.iter().enumerate() {
        let name = series_name("line", i, &line.name);
        if line.points.is_empty() {
            return Err(invalid(path, &name, "has no points".to_owned()));
        }
        for (k, &(x, y)) in line.points.iter().enumerate() {
            if !(x.is_finite() && y.is_finite()) {
                return Err(invalid(path, &name, format!("point {k} is ({x}, {y})")));
            }
            include(x, y, y);
        }
    }
    for (i, set) in figure.markers.iter().enumerate() {
        let name = series_name("markers", i, &set.name);
        if set.points.is_empty() {
            return Err(invalid(path, &name, "has no points".to_owned()));
        }
        for (k, &(x, y, e)) in set.points.iter().enumerate() {
            if !(x.is_finite() && y.is_finite() && e.is_finite()) {
                return Err(invalid(
                    path,
                    &name,
                    format!("point {k} is ({x}, {y}) with error {e}"),
                ));
            }
            if e < 0.0 {
                return Err(invalid(
                    path,
                    &name,
                    format!("point {k} has negative error half-width {e}"),
                ));
            }
            include(x, y - e, y + e);
        }
    }
    let x_range = match figure.x_range {
        Some(r) => {
            check_range(path, "figure", "x", r)?;
            r
        }
        None => padded(xs.0, xs.1, MARGIN),
    };
    let y_range = match figure.y_range {
        Some(r) => {
            check_range(path, "figure", "y", r)?;
            r
        }
        None => padded(ys.0, ys.1, MARGIN),
    };
    // Automatic ranges of huge values may overflow to infinity.
    check_range(path, "figure", "x", x_range)?;
    check_range(path, "figure", "y", y_range)?;
    Ok((x_range, y_range))
}

struct LineDrawing<'a> {
    figure: &'a LinePlot,
    x_range: (f64, f64),
    y_range: (f64, f64),
}

impl LineDrawing<'_> {
    fn contains(&self, x: f64, y: f64) -> bool {
        (self.x_range.0..=self.x_range.1).contains(&x)
            && (self.y_range.0..=self.y_range.1).contains(&y)
    }

    /// The corner whose quarter-ish box holds the fewest points.
    fn legend_position(&self) -> SeriesLabelPosition {
        let (x0, x1) = self.x_range;
        let (y0, y1) = self.y_range;
        let (wx, wy) = (0.4 * (x1 - x0), 0.3 * (y1 - y0));
        let points = self
            .figure
            .lines
            .iter()
            .flat_map(|l| l.points.iter().copied())
            .chain(
                self.figure
                    .markers
                    .iter()
                    .flat_map(|m| m.points.iter().map(|&(x, y, _)| (x, y))),
            );
        let mut counts = [0usize; 4];
        for (x, y) in points {
            let right = x >= x1 - wx && x <= x1;
            let left = x <= x0 + wx && x >= x0;
            let upper = y >= y1 - wy && y <= y1;
            let lower = y <= y0 + wy && y >= y0;
            counts[0] += usize::from(upper && right);
            counts[1] += usize::from(upper && left);
            counts[2] += usize::from(lower && right);
            counts[3] += usize::from(lower && left);
        }
        let best = (0..4).min_by_key(|&i| (counts[i], i)).unwrap_or(0);
        match best {
            0 => SeriesLabelPosition::UpperRight,
            1 => SeriesLabelPosition::UpperLeft,
            2 => SeriesLabelPosition::LowerRight,
            _ => SeriesLabelPosition::LowerLeft,
        }
    }
}

impl Figure for LineDrawing<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let fig = self.figure;
        let (x0, x1) = self.x_range;
        let (y0, y1) = self.y_range;
        root.fill(&WHITE).map_err(draw_err)?;

        let mut chart = ChartBuilder::on(root)
            .caption(&fig.title, (FONT, 22, FontStyle::Bold))
            .margin(14)
            .x_label_area_size(56)
            .y_label_area_size(72)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;

        let fmt_x = |v: &f64| format_tick(*v, x1 - x0);
        let fmt_y = |v: &f64| format_tick(*v, y1 - y0);
        chart
            .configure_mesh()
            .x_desc(&fig.x_label)
            .y_desc(&fig.y_label)
            .x_labels(10)
            .y_labels(8)
            .x_label_formatter(&fmt_x)
            .y_label_formatter(&fmt_y)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .bold_line_style(BLACK.mix(0.15))
            .light_line_style(BLACK.mix(0.04))
            .set_all_tick_mark_size(5)
            .draw()
            .map_err(draw_err)?;

        let mut named = false;
        for (i, line) in fig.lines.iter().enumerate() {
            let color = series_color(i);
            let style = color.stroke_width(2);
            let pieces = clip_polyline(&line.points, self.x_range, self.y_range);
            let anno = chart
                .draw_series(pieces.into_iter().map(|p| PathElement::new(p, style)))
                .map_err(draw_err)?;
            if !line.name.is_empty() {
                named = true;
                anno.label(&line.name).legend(move |(x, y)| {
                    PathElement::new(vec![(x - 2, y), (x + 18, y)], color.stroke_width(2))
                });
            }
            if let [(x, y)] = line.points[..]
                && self.contains(x, y)
            {
                chart
                    .draw_series(std::iter::once(Circle::new((x, y), 3, color.filled())))
                    .map_err(draw_err)?;
            }
        }

        for (k, set) in fig.markers.iter().enumerate() {
            let color = series_color(fig.lines.len() + k);
            let bar_style = color.stroke_width(1);
            let visible: Vec<_> = set
                .points
                .iter()
                .copied()
                .filter(|&(x, y, _)| self.contains(x, y))
                .collect();
            // Error bars, clipped to the vertical range; caps only where the
            // bar end is inside.
            let bars = visible.iter().filter(|p| p.2 > 0.0).map(|&(x, y, e)| {
                PathElement::new(vec![(x, (y - e).max(y0)), (x, (y + e).min(y1))], bar_style)
            });
            chart.draw_series(bars).map_err(draw_err)?;
            let caps = visible
                .iter()
                .filter(|p| p.2 > 0.0)
                .flat_map(|&(x, y, e)| [(x, y - e), (x, y + e)])
                .filter(|&(_, y)| (y0..=y1).contains(&y))
                .map(|pos| {
                    EmptyElement::at(pos) + PathElement::new(vec![(-CAP, 0), (CAP, 0)], bar_style)
                });
            chart.draw_series(caps).map_err(draw_err)?;
            let squares = visible.iter().map(|&(x, y, _)| {
                EmptyElement::at((x, y))
                    + Rectangle::new([(-SQUARE, -SQUARE), (SQUARE, SQUARE)], color.filled())
                    + Rectangle::new(
                        [(-SQUARE, -SQUARE), (SQUARE, SQUARE)],
                        BLACK.stroke_width(1),
                    )
            });
            let anno = chart.draw_series(squares).map_err(draw_err)?;
            if !set.name.is_empty() {
                named = true;
                anno.label(&set.name).legend(move |(x, y)| {
                    EmptyElement::at((x + 8, y))
                        + PathElement::new(vec![(0, -7), (0, 7)], color.stroke_width(1))
                        + Rectangle::new([(-SQUARE, -SQUARE), (SQUARE, SQUARE)], color.filled())
                        + Rectangle::new(
                            [(-SQUARE, -SQUARE), (SQUARE, SQUARE)],
                            BLACK.stroke_width(1),
                        )
                });
            }
        }

        if named {
            chart
                .configure_series_labels()
                .position(self.legend_position())
                .margin(12)
                .label_font((FONT, 15))
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK.mix(0.4))
                .draw()
                .map_err(draw_err)?;
        }
        Ok(())
    }
}

/// Splits a polyline into the pieces that lie inside the box
/// `x_range` x `y_range` (Liang-Barsky clipping of each segment).
fn clip_polyline(
    points: &[(f64, f64)],
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for seg in points.windows(2) {
        let (a, b) = (seg[0], seg[1]);
        match clip_segment(a, b, x_range, y_range) {
            Some((p, q)) => {
                if current.last() != Some(&p) {
                    if current.len() > 1 {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current.clear();
                    current.push(p);
                }
                current.push(q);
                if q != b {
                    // The segment leaves the box: the piece ends here.
                    pieces.push(std::mem::take(&mut current));
                }
            }
            None => {
                if current.len() > 1 {
                    pieces.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() > 1 {
        pieces.push(current);
    }
    pieces
}

fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0 = 0.0_f64;
    let mut t1 = 1.0_f64;
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_inside_and_splits_at_exits() {
        let pts = [(0.0, 0.0), (1.0, 0.5), (2.0, 3.0), (3.0, 0.5), (4.0, 0.5)];
        let pieces = clip_polyline(&pts, (0.0, 4.0), (0.0, 1.0));
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0][0], (0.0, 0.0));
        assert_eq!(pieces[0][1], (1.0, 0.5));
        assert!((pieces[0][2].1 - 1.0).abs() < 1e-12);
        assert!((pieces[1][0].1 - 1.0).abs() < 1e-12);
        assert_eq!(pieces[1].last(), Some(&(4.0, 0.5)));
        let inside = clip_polyline(&pts[..2], (0.0, 4.0), (0.0, 1.0));
        assert_eq!(inside, vec![vec![(0.0, 0.0), (1.0, 0.5)]]);
        assert!(clip_polyline(&[(5.0, 5.0), (6.0, 6.0)], (0.0, 1.0), (0.0, 1.0)).is_empty());
    }
}
