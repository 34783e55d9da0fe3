//! Tick placement and formatting, and axis-range helpers.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;

/// A linear `f64` axis with ticks exactly at [`nice_ticks`] positions and
/// no minor grid points.
#[derive(Clone)]
pub(crate) struct TickedAxis {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl TickedAxis {
    /// Axis over `lo..hi` with at most `max_ticks` ticks.
    pub fn new(lo: f64, hi: f64, max_ticks: usize) -> Self {
        Self {
            inner: (lo..hi).into(),
            ticks: nice_ticks(lo, hi, max_ticks),
        }
    }
}

impl Ranged for TickedAxis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }
}

impl ValueFormatter<f64> for TickedAxis {
    fn format_ext(&self, value: &f64) -> String {
        let r = self.inner.range();
        format_tick(*value, r.end - r.start)
    }
}

/// Formats a tick value compactly: no trailing zeros, `0` for values that
/// are zero up to rounding relative to the axis `span`, scientific notation
/// for very large or very small magnitudes.
pub(crate) fn format_tick(v: f64, span: f64) -> String {
    if v.abs() <= span.abs() * 1e-9 {
        return "0".to_owned();
    }
    let a = v.abs();
    if !(1e-4..1e6).contains(&a) {
        let s = format!("{v:.3e}");
        return match s.split_once('e') {
            Some((mant, exp)) => format!("{}e{exp}", trim_zeros(mant)),
            None => s,
        };
    }
    // Enough decimals to resolve ticks a thousandth of the span apart.
    let decimals = (3.0 - span.abs().log10().floor()).clamp(0.0, 12.0) as usize;
    trim_zeros(&format!("{v:.decimals$}")).to_owned()
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// Tick positions for the axis `lo..=hi` (`lo < hi`, both finite): at most
/// `max` (and, when possible, at least 3) multiples of a round step
/// `m * 10^k` with `m` in {1, 2, 2.5, 3, 5}. Steps whose ticks land on both
/// ends of the axis win (so [-90, 90] gets ticks every 30), then steps with
/// `m` in {1, 2, 5}, then tick counts near `max * 3 / 4`.
pub(crate) fn nice_ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    let span = hi - lo;
    let max = max.max(2);
    let target = (max * 3).div_ceil(4) as f64;
    let base = (span / max as f64).log10().floor() as i32;
    let on_grid = |v: f64, step: f64| {
        let q = v / step;
        (q - q.round()).abs() < 1e-9 * q.abs().max(1.0)
    };
    let mut best: Option<((bool, bool, bool, u64), f64)> = None;
    for k in base - 1..=base + 2 {
        for (m, plain) in [
            (1.0, true),
            (2.0, true),
            (2.5, false),
            (3.0, false),
            (5.0, true),
        ] {
            let step = m * 10f64.powi(k);
            let first = (lo / step - 1e-9).ceil();
            let last = (hi / step + 1e-9).floor();
            let count = last - first + 1.0;
            if count < 2.0 || count > max as f64 {
                continue;
            }
            let covers = on_grid(lo, step) && on_grid(hi, step);
            // Fewer than 3 ticks only as a last resort.
            let key = (
                count < 3.0,
                !covers,
                !plain,
                ((count - target).abs() * 10.0) as u64,
            );
            if best.is_none_or(|(b, _)| key < b) {
                best = Some((key, step));
            }
        }
    }
    let Some((_, step)) = best else {
        return vec![lo, hi];
    };
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|i| {
            let v = i as f64 * step;
            if i == 0 { 0.0 } else { v.clamp(lo, hi) }
        })
        .collect()
}

/// Range of `lo..=hi` widened by `frac` of its span on both sides; a
/// degenerate range is widened to a unit (or 10 %) interval.
pub(crate) fn padded(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 {
        (lo - frac * span, hi + frac * span)
    } else {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - d, hi + d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_compact() {
        assert_eq!(format_tick(-90.0, 180.0), "-90");
        assert_eq!(format_tick(0.30000000000000004, 1.0), "0.3");
        assert_eq!(format_tick(1.3e-17, 1.0), "0");
        assert_eq!(format_tick(-0.0, 1.0), "0");
        assert_eq!(format_tick(0.025, 0.1), "0.025");
        assert_eq!(format_tick(2.0e6, 1.0e7), "2e6");
        assert_eq!(format_tick(1.5e-5, 1.0e-4), "1.5e-5");
    }

    #[test]
    fn nice_tick_steps() {
        let t = nice_ticks(-90.0, 90.0, 8);
        assert_eq!(t, [-90.0, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0]);
        let t = nice_ticks(0.0, 1.0, 8);
        assert_eq!(t.len(), 6);
        assert_eq!(format_tick(t[3], 1.0), "0.6");
        let t = nice_ticks(-0.22, 0.22, 8);
        assert_eq!(t.len(), 5);
        assert!(t.iter().all(|v| (-0.22..=0.22).contains(v)));
        let t = nice_ticks(0.0, 171.0, 8);
        assert_eq!(t, [0.0, 50.0, 100.0, 150.0]);
        let t = nice_ticks(1.0, 1.000001, 8);
        assert!(t.len() >= 3 && t.len() <= 8, "{t:?}");
    }

    #[test]
    fn padding() {
        assert_eq!(padded(0.0, 10.0, 0.05), (-0.5, 10.5));
        assert_eq!(padded(0.0, 0.0, 0.05), (-1.0, 1.0));
        let (a, b) = padded(2.0, 2.0, 0.05);
        assert!((a - 1.8).abs() < 1e-12 && (b - 2.2).abs() < 1e-12);
    }
}
