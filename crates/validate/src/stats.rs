//! The numbers every case reports: RMS, bias and correlation of predicted against measured,
//! linear interpolation of a predicted curve at the measured abscissae, and peaks.

use crate::case::Headline;

/// `(rms, bias, correlation)` of `predicted - measured`; correlation `None` below two points
/// or when either side is constant.
pub fn compare(measured: &[f64], predicted: &[f64]) -> (f64, f64, Option<f64>) {
    let n = measured.len().min(predicted.len());
    if n == 0 {
        return (f64::NAN, f64::NAN, None);
    }
    let d: Vec<f64> = (0..n).map(|i| predicted[i] - measured[i]).collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
    let bias = d.iter().sum::<f64>() / n as f64;
    (rms, bias, pearson(&measured[..n], &predicted[..n]))
}

/// Pearson's correlation; `None` below two points or for a constant side.
pub fn pearson(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len().min(b.len());
    if n < 2 {
        return None;
    }
    let ma = a[..n].iter().sum::<f64>() / n as f64;
    let mb = b[..n].iter().sum::<f64>() / n as f64;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (x, y) = (a[i] - ma, b[i] - mb);
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    let r = sab / (saa * sbb).sqrt();
    r.is_finite().then_some(r)
}

/// A headline for measured/predicted pairs.
pub fn headline(
    quantity: &str,
    unit: &str,
    measured: &[f64],
    predicted: &[f64],
    tolerance: Option<f64>,
) -> Headline {
    let (rms, bias, correlation) = compare(measured, predicted);
    Headline {
        quantity: quantity.into(),
        unit: unit.into(),
        rms,
        bias,
        correlation,
        anchor_rms: None,
        tolerance,
        n: measured.len().min(predicted.len()),
    }
}

/// `y(x)` on the polyline `points` (x increasing), `None` outside its range.
pub fn interpolate(points: &[[f64; 2]], x: f64) -> Option<f64> {
    let first = points.first()?;
    let last = points.last()?;
    if !(x >= first[0] && x <= last[0]) {
        return None;
    }
    let k = points.partition_point(|p| p[0] < x);
    if k == 0 {
        return Some(first[1]);
    }
    let (a, b) = (points[k - 1], points[k]);
    if b[0] == a[0] {
        return Some(b[1]);
    }
    Some(a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]))
}

/// The largest `y` of `points` and its `x` (`None` when empty).
pub fn peak(points: &[[f64; 2]]) -> Option<[f64; 2]> {
    points
        .iter()
        .copied()
        .filter(|p| p[1].is_finite())
        .fold(None, |m: Option<[f64; 2]>, p| match m {
            Some(q) if q[1] >= p[1] => Some(q),
            _ => Some(p),
        })
}

/// The largest `y` of `points` with `x` in `[lo, hi]`.
pub fn peak_in(points: &[[f64; 2]], lo: f64, hi: f64) -> Option<[f64; 2]> {
    let inside: Vec<[f64; 2]> = points
        .iter()
        .copied()
        .filter(|p| p[0] >= lo && p[0] <= hi)
        .collect();
    peak(&inside)
}

/// Whether a headline keeps its tolerance (no tolerance: kept; a non-finite RMS: broken).
pub fn within(h: &Headline) -> bool {
    match h.tolerance {
        None => true,
        Some(t) => h.rms.is_finite() && h.rms <= t,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compare_closed_forms() {
        // predicted = measured + 1 everywhere: rms = bias = 1, correlation 1.
        let m = [1.0, 2.0, 4.0];
        let p = [2.0, 3.0, 5.0];
        let (rms, bias, r) = compare(&m, &p);
        assert!((rms - 1.0).abs() < 1e-15 && (bias - 1.0).abs() < 1e-15);
        assert!((r.unwrap() - 1.0).abs() < 1e-12);
        // anti-correlated.
        let q = [4.0, 2.0, 1.0];
        assert!(pearson(&m, &q).unwrap() < -0.9);
        assert_eq!(pearson(&[1.0], &[2.0]), None);
        assert_eq!(pearson(&[1.0, 1.0], &[2.0, 3.0]), None);
    }

    #[test]
    fn interpolation_and_peaks() {
        let pts = [[0.0, 0.0], [1.0, 2.0], [3.0, 0.0]];
        assert_eq!(interpolate(&pts, 0.5), Some(1.0));
        assert_eq!(interpolate(&pts, 2.0), Some(1.0));
        assert_eq!(interpolate(&pts, 3.5), None);
        assert_eq!(peak(&pts), Some([1.0, 2.0]));
        assert_eq!(peak_in(&pts, 1.5, 3.0), Some([3.0, 0.0]));
    }
}
