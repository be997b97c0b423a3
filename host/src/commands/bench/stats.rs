//! Statistics across seeds: the mean and the half-width of its 95 % confidence
//! interval (Student's t, since benches run a handful of seeds).

/// The 0.975 quantiles of Student's t for 1 to 30 degrees of freedom.
const T_975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// The 0.975 quantile of the normal distribution, for more degrees of freedom.
const Z_975: f64 = 1.960;

/// The mean of `values`, if any.
pub fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The half-width of the 95 % confidence interval of the mean of `values`; `None`
/// for fewer than two.
pub fn interval_95(values: &[f64]) -> Option<f64> {
    let n = values.len();
    if n < 2 {
        return None;
    }
    let m = mean(values)?;
    let variance = values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1) as f64;
    let t = T_975.get(n - 2).copied().unwrap_or(Z_975);
    Some(t * (variance / n as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_intervals() {
        assert_eq!(mean(&[]), None);
        assert_eq!(interval_95(&[1.0]), None);
        // n = 3, sd = 1: t(2) / sqrt(3).
        let half = interval_95(&[1.0, 2.0, 3.0]).unwrap();
        assert!((half - 4.303 / 3f64.sqrt()).abs() < 1e-12);
        assert_eq!(interval_95(&[0.5, 0.5]), Some(0.0));
        // Beyond the table, the normal quantile.
        let many: Vec<f64> = (0..100).map(|i| (i % 2) as f64).collect();
        let sd = (25.0f64 / 99.0).sqrt();
        assert!((interval_95(&many).unwrap() - 1.96 * sd / 10.0).abs() < 1e-9);
    }
}
