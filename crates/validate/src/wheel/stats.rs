//! Errors of predicted against measured values: RMS, bias, Pearson correlation.

/// `(rms, bias, correlation)` of `pred - meas`; the correlation is `None` for fewer than two
/// points or a constant series.
pub fn errors(meas: &[f64], pred: &[f64]) -> (f64, f64, Option<f64>) {
    let n = meas.len().min(pred.len());
    if n == 0 {
        return (f64::NAN, f64::NAN, None);
    }
    let nf = n as f64;
    let d: Vec<f64> = (0..n).map(|i| pred[i] - meas[i]).collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / nf).sqrt();
    let bias = d.iter().sum::<f64>() / nf;
    let mm = meas[..n].iter().sum::<f64>() / nf;
    let mp = pred[..n].iter().sum::<f64>() / nf;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (x, y) = (meas[i] - mm, pred[i] - mp);
        sxy += x * y;
        sxx += x * x;
        syy += y * y;
    }
    let corr = (n >= 2 && sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt());
    (rms, bias, corr)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_of_a_shifted_and_a_reversed_series() {
        let m = [1.0, 2.0, 3.0, 4.0];
        let (rms, bias, c) = errors(&m, &[2.0, 3.0, 4.0, 5.0]);
        assert!((rms - 1.0).abs() < 1e-15 && (bias - 1.0).abs() < 1e-15);
        assert!(c.is_some_and(|c| (c - 1.0).abs() < 1e-15));
        let (_, bias, c) = errors(&m, &[4.0, 3.0, 2.0, 1.0]);
        assert!(bias.abs() < 1e-15);
        assert!(c.is_some_and(|c| (c + 1.0).abs() < 1e-15));
        assert!(errors(&m, &[1.0; 4]).2.is_none());
    }
}
