//! Corrections for a family of tests.

use super::error::StatsError;

/// Holm's step-down adjusted p-values (Holm 1979), in the input's order: sorted ascending,
/// `p̃₍ᵢ₎ = max_{j ≤ i} min(1, (m − j + 1)·p₍ⱼ₎)`. A claim holds at family-wise level α when its
/// adjusted p-value is ≤ α; Holm controls that rate under any dependence between the tests.
pub fn holm_adjust(p_values: &[f64]) -> Result<Vec<f64>, StatsError> {
    if let Some(bad) = p_values.iter().find(|p| !(0.0..=1.0).contains(*p)) {
        return Err(StatsError::PValue(*bad));
    }
    let m = p_values.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p_values[a].total_cmp(&p_values[b]));
    let mut adjusted = vec![0.0; m];
    let mut running = 0.0_f64;
    for (j, &i) in order.iter().enumerate() {
        running = running.max(((m - j) as f64 * p_values[i]).min(1.0));
        adjusted[i] = running;
    }
    Ok(adjusted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holm_hand_computed() {
        // Sorted 0.005, 0.01, 0.03, 0.04 × 4, 3, 2, 1 = 0.02, 0.03, 0.06, 0.04 → monotone 0.06.
        let adjusted = holm_adjust(&[0.01, 0.04, 0.03, 0.005]).unwrap();
        let expected = [0.03, 0.06, 0.06, 0.02];
        for (a, e) in adjusted.iter().zip(expected) {
            assert!((a - e).abs() < 1e-15, "{adjusted:?}");
        }
        assert_eq!(holm_adjust(&[0.6, 0.9]).unwrap(), vec![1.0, 1.0]);
        assert_eq!(holm_adjust(&[]).unwrap(), Vec::<f64>::new());
        assert_eq!(holm_adjust(&[0.5, 1.5]), Err(StatsError::PValue(1.5)));
        assert!(holm_adjust(&[f64::NAN]).is_err());
    }
}
