//! Colour maps for the heat maps.

use plotters::style::RGBColor;

/// Blue-white-red diverging map (ColorBrewer RdBu, reversed), low to high.
const DIVERGING: [(u8, u8, u8); 11] = [
    (5, 48, 97),
    (33, 102, 172),
    (67, 147, 195),
    (146, 197, 222),
    (209, 229, 240),
    (247, 247, 247),
    (253, 219, 199),
    (244, 165, 130),
    (214, 96, 77),
    (178, 24, 43),
    (103, 0, 31),
];

/// Sequential map (viridis samples), low to high.
const SEQUENTIAL: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 45, 123),
    (59, 82, 139),
    (44, 114, 142),
    (33, 145, 140),
    (40, 174, 128),
    (94, 201, 98),
    (173, 220, 48),
    (253, 231, 37),
];

/// Maps values to colours over a fixed domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ColorScale {
    /// Lower end of the colour domain.
    pub lo: f64,
    /// Upper end of the colour domain.
    pub hi: f64,
    /// Whether the diverging map is used.
    pub diverging: bool,
}

impl ColorScale {
    /// Chooses the map for data spanning `[min, max]` (both finite): a
    /// diverging map symmetric about zero when the data have both signs,
    /// otherwise a sequential map over the data range (widened when the
    /// data are constant).
    pub fn for_data(min: f64, max: f64) -> Self {
        if min < 0.0 && max > 0.0 {
            let m = min.abs().max(max);
            Self {
                lo: -m,
                hi: m,
                diverging: true,
            }
        } else if max > min {
            Self {
                lo: min,
                hi: max,
                diverging: false,
            }
        } else {
            let d = if min == 0.0 { 1.0 } else { 0.1 * min.abs() };
            Self {
                lo: min - d,
                hi: max + d,
                diverging: false,
            }
        }
    }

    /// The colour of value `v` (clamped to the domain).
    pub fn color(&self, v: f64) -> RGBColor {
        let t = ((v - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0);
        if self.diverging {
            interpolate(&DIVERGING, t)
        } else {
            interpolate(&SEQUENTIAL, t)
        }
    }
}

/// Piecewise-linear interpolation between equally spaced colour stops.
fn interpolate(stops: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let n = stops.len() - 1;
    let s = t * n as f64;
    let i = (s.floor() as usize).min(n - 1);
    let f = s - i as f64;
    let (a, b) = (stops[i], stops[i + 1]);
    let mix = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diverging_is_symmetric_and_white_at_zero() {
        let s = ColorScale::for_data(-1.0, 3.0);
        assert!(s.diverging);
        assert_eq!((s.lo, s.hi), (-3.0, 3.0));
        assert_eq!(s.color(0.0), RGBColor(247, 247, 247));
        assert_eq!(s.color(-3.0), RGBColor(5, 48, 97));
        assert_eq!(s.color(3.0), RGBColor(103, 0, 31));
    }

    #[test]
    fn one_signed_data_are_sequential() {
        let s = ColorScale::for_data(0.0, 2.0);
        assert!(!s.diverging);
        assert_eq!(s.color(0.0), RGBColor(68, 1, 84));
        assert_eq!(s.color(2.0), RGBColor(253, 231, 37));
        let c = ColorScale::for_data(5.0, 5.0);
        assert!(c.lo < 5.0 && c.hi > 5.0);
    }
}
